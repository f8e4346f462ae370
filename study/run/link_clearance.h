#pragma once

// The whole arm against the surface: how deep any link's collision capsule
// reaches into the material at one configuration (docs/studies.md, "The
// whole arm").

#include <Eigen/Core>

#include "model/kinematics.h"
#include "model/robot_model.h"
#include "surfaces/surface.h"

namespace mfstudy::study {

/// How far each capsule of RobotModel::link_capsules() reaches into the
/// material [m], 0 where it is clear. `pose` is the chain at `q`;
/// `link_radius_m` is the radius of the capsules not taken from the URDF.
Eigen::VectorXd CalcLinkDepths(const model::RobotModel& robot,
                               const Eigen::VectorXd& q,
                               const model::ChainPose& pose,
                               const surfaces::Surface& surface,
                               double link_radius_m);

}  // namespace mfstudy::study
