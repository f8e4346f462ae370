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

/// Re-evaluates the task's Jacobians (J, and J_w with the orientation task)
/// at θ_mid = θ + ½ Δt ω_prev. A command held for a tick moves the tool by
/// ∫ J(θ(t)) ω dt, which J(θ_mid) ω Δt gives to second order in Δt: with the
/// Jacobian of the tick's start the held command drifts off the constraint
/// by ½ Δt² J̇ ω each tick (docs/controller.md).
void UseMidpointJacobians(const model::RobotModel& robot,
                          const Eigen::VectorXd& omega_prev, double dt_s,
                          control::TaskState* task);

/// S_t of the surface at the tool point p_W, in task components: rows are the
/// tangents, then the outward normal.
Eigen::MatrixXd CalcTaskToolFrame(const model::RobotModel& robot,
                                  const surfaces::Surface& surface,
                                  const Eigen::Vector3d& p_W);

}  // namespace mfstudy::study
