#include "study/run/task_state.h"

namespace mfstudy::study {

control::TaskState MakeTaskState(const model::RobotModel& robot,
                                 const Eigen::VectorXd& q,
                                 const model::ChainPose& pose,
                                 const Eigen::VectorXd& F_d,
                                 const Eigen::VectorXd& F,
                                 const Eigen::MatrixXd& S_t, bool orientation) {
  control::TaskState task;
  task.q = q;
  task.x = model::WorldToTask(robot, pose.X_WT.translation());
  task.J = model::CalcToolJacobian3(pose).topRows(robot.task_dim());
  task.H = model::CalcTorqueHessian(robot, pose, F_d);
  task.F = F;
  task.S_t = S_t;
  if (orientation) {
    task.J_w = model::CalcToolAngularJacobian(pose);
    task.z_tool = pose.X_WT.linear().col(2);
  }
  return task;
}

void UseMidpointJacobians(const model::RobotModel& robot,
                          const Eigen::VectorXd& omega_prev, double dt_s,
                          control::TaskState* task) {
  const model::ChainPose mid =
      model::CalcChainPose(robot, task->q + 0.5 * dt_s * omega_prev);
  task->J = model::CalcToolJacobian3(mid).topRows(robot.task_dim());
  if (task->J_w.size() > 0) task->J_w = model::CalcToolAngularJacobian(mid);
}

Eigen::MatrixXd CalcTaskToolFrame(const model::RobotModel& robot,
                                  const surfaces::Surface& surface,
                                  const Eigen::Vector3d& p_W) {
  if (robot.task_space() == model::TaskSpace::kXYZ)
    return surface.CalcToolFrame(p_W);
  const Eigen::Vector2d n = surface.Project(p_W).n_W.head<2>().normalized();
  Eigen::MatrixXd S(2, 2);
  S << n.y(), -n.x(), n.x(), n.y();
  return S;
}

}  // namespace mfstudy::study
