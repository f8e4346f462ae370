#pragma once

#include <Eigen/Core>

#include "control/motion_force_qp.h"
#include "model/kinematics.h"
#include "model/robot_model.h"
#include "surfaces/surface.h"

namespace mfstudy::study {

/// The task state of one tick at joint angles q and their pose: x = f(θ), J, H evaluated
/// with F_d, the force F of the tool on the environment and the tool frame
/// S_t (task components); with `orientation`, the tool axis and its angular
/// Jacobian. Shared by the run loop, the benchmarks and the certificate tests.
control::TaskState MakeTaskState(const model::RobotModel& robot,
                                 const Eigen::VectorXd& q,
                                 const model::ChainPose& pose,
                                 const Eigen::VectorXd& F_d,
                                 const Eigen::VectorXd& F,
                                 const Eigen::MatrixXd& S_t, bool orientation);

/// S_t of the surface at the tool point p_W, in task components: rows are the
/// tangents, then the outward normal.
Eigen::MatrixXd CalcTaskToolFrame(const model::RobotModel& robot,
                                  const surfaces::Surface& surface,
                                  const Eigen::Vector3d& p_W);

}  // namespace mfstudy::study
