#pragma once

#include "control/motion_force_qp.h"
#include "model/robot_model.h"
#include "study/config/config.h"
#include "surfaces/surface.h"

namespace mfstudy::study {

/// x_d(t), ẋ_d(t), F_d(t), Ḟ_d(t) of the run's reference (the types in
/// config.h) and the desired tool axis z_d: the surface's inward normal on a
/// surface path, the orientation task's axis otherwise.
control::TaskReference CalcReference(const ReferenceConfig& reference,
                                     const OrientationConfig& orientation,
                                     const model::RobotModel& robot,
                                     const surfaces::Surface& surface,
                                     double t_s);

}  // namespace mfstudy::study
