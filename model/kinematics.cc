#include "model/kinematics.h"

#include <stdexcept>
#include <string>

namespace mfstudy::model {
namespace {

void CheckSize(const RobotModel& model, Eigen::Index size, const char* what) {
  if (size != model.num_dofs()) {
    throw std::invalid_argument(std::string(what) + " has size " +
                                std::to_string(size) + "; the robot has " +
                                std::to_string(model.num_dofs()) + " joints");
  }
}

}  // namespace

ChainPose CalcChainPose(const RobotModel& model,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  CheckSize(model, q.size(), "q");
  ChainPose pose;
  const int n = model.num_dofs();
  pose.p_WJ.resize(n);
  pose.axis_W.resize(n);
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n; ++i) {
    const Joint& j = model.joints()[i];
    const Eigen::Isometry3d X_WJ = X_WP * j.X_PJ;
    pose.p_WJ[i] = X_WJ.translation();
    pose.axis_W[i] = X_WJ.linear() * j.axis_J;
    X_WP = X_WJ * Eigen::AngleAxisd(q[i], j.axis_J);
  }
  pose.X_WT = X_WP * model.X_NT();
  return pose;
}

std::vector<Eigen::Isometry3d> CalcBodyPoses(
    const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  CheckSize(model, q.size(), "q");
  std::vector<Eigen::Isometry3d> X_WB(model.num_dofs());
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  for (int i = 0; i < model.num_dofs(); ++i) {
    const Joint& j = model.joints()[i];
    X_WP = X_WP * j.X_PJ * Eigen::AngleAxisd(q[i], j.axis_J);
    X_WB[i] = X_WP;
  }
  return X_WB;
}

Eigen::Vector3d TaskToWorld(const RobotModel& model,
                            const Eigen::Ref<const Eigen::VectorXd>& v) {
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  w.head(model.task_dim()) = v;
  return w;
}

Eigen::VectorXd WorldToTask(const RobotModel& model,
                            const Eigen::Vector3d& v_W) {
  return v_W.head(model.task_dim());
}

Eigen::VectorXd CalcToolPosition(const RobotModel& model,
                                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  return WorldToTask(model, CalcChainPose(model, q).X_WT.translation());
}

Eigen::MatrixXd CalcToolJacobian3(const ChainPose& pose) {
  const int n = static_cast<int>(pose.p_WJ.size());
  Eigen::MatrixXd J(3, n);
  const Eigen::Vector3d p_WT = pose.X_WT.translation();
  for (int i = 0; i < n; ++i)
    J.col(i) = pose.axis_W[i].cross(p_WT - pose.p_WJ[i]);
  return J;
}

Eigen::MatrixXd CalcToolAngularJacobian(const ChainPose& pose) {
  const int n = static_cast<int>(pose.axis_W.size());
  Eigen::MatrixXd Jw(3, n);
  for (int i = 0; i < n; ++i) Jw.col(i) = pose.axis_W[i];
  return Jw;
}

Eigen::MatrixXd CalcToolJacobian(const RobotModel& model,
                                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  return CalcToolJacobian3(CalcChainPose(model, q)).topRows(model.task_dim());
}

Eigen::MatrixXd CalcTorqueHessian(const RobotModel& model,
                                  const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& F) {
  return CalcTorqueHessian(model, CalcChainPose(model, q), F);
}

Eigen::MatrixXd CalcTorqueHessian(const RobotModel& model,
                                  const ChainPose& pose,
                                  const Eigen::Ref<const Eigen::VectorXd>& F) {
  if (F.size() != model.task_dim()) {
    throw std::invalid_argument("F has size " + std::to_string(F.size()) +
                                "; the task space has " +
                                std::to_string(model.task_dim()));
  }
  const Eigen::Vector3d F_W = TaskToWorld(model, F);
  const Eigen::Vector3d p_WT = pose.X_WT.translation();
  const int n = model.num_dofs();
  Eigen::MatrixXd H(n, n);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d& a_k = pose.axis_W[k];
    const Eigen::Vector3d d_k = p_WT - pose.p_WJ[k];
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& a_i = pose.axis_W[i];
      if (i <= k) {
        H(k, i) = F_W.dot(a_i.cross(a_k.cross(d_k)));
      } else {
        H(k, i) = F_W.dot(a_k.cross(a_i.cross(p_WT - pose.p_WJ[i])));
      }
    }
  }
  return H;
}

}  // namespace mfstudy::model
