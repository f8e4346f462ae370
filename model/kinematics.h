#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "model/robot_model.h"

namespace mfstudy::model {

/// World-frame geometry of the chain at one configuration θ.
struct ChainPose {
  std::vector<Eigen::Vector3d> p_WJ;    ///< joint origins, size n
  std::vector<Eigen::Vector3d> axis_W;  ///< joint axes (unit), size n
  Eigen::Isometry3d X_WT{Eigen::Isometry3d::Identity()};  ///< tool frame
};

/// @param q joint angles [rad], size model.num_dofs().
/// @throws std::invalid_argument on size.
ChainPose CalcChainPose(const RobotModel& model,
                        const Eigen::Ref<const Eigen::VectorXd>& q);

/// The frame of each moving body (its joint's child frame turned by θ_i), size n.
std::vector<Eigen::Isometry3d> CalcBodyPoses(
    const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Eq. (1): f(θ), the tool position p_WT in the task components (m = task_dim).
Eigen::VectorXd CalcToolPosition(const RobotModel& model,
                                 const Eigen::Ref<const Eigen::VectorXd>& q);

/// Eq. (2): J(θ) = ∂f/∂θ, m × n; column i is axis_i × (p_WT − p_WJi).
Eigen::MatrixXd CalcToolJacobian(const RobotModel& model,
                                 const Eigen::Ref<const Eigen::VectorXd>& q);

/// Full 3 × n translational Jacobian, whatever the task space.
Eigen::MatrixXd CalcToolJacobian3(const ChainPose& pose);

/// 3 × n angular-velocity Jacobian of the tool frame (column i = axis_i).
Eigen::MatrixXd CalcToolAngularJacobian(const ChainPose& pose);

/// Eq. (12): H(θ, F) with H(k, i) = ∂(Jᵀ F)_k / ∂θ_i, n × n, F in task
/// components. Analytic for revolute chains: with d_k = p_WT − p_WJk and a_k
/// the axes,
///   H(k, i) = F · (a_i × (a_k × d_k))   for i ≤ k (joint i moves joint k),
///   H(k, i) = F · (a_k × (a_i × d_i))   for i > k (joint i moves only the tool).
Eigen::MatrixXd CalcTorqueHessian(const RobotModel& model,
                                  const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& F);

/// The same at a pose already computed (the control loop has it).
Eigen::MatrixXd CalcTorqueHessian(const RobotModel& model,
                                  const ChainPose& pose,
                                  const Eigen::Ref<const Eigen::VectorXd>& F);

/// Expands task components (m) into a world 3-vector (zeros elsewhere).
Eigen::Vector3d TaskToWorld(const RobotModel& model,
                            const Eigen::Ref<const Eigen::VectorXd>& v);
/// Takes the task components (m) of a world 3-vector.
Eigen::VectorXd WorldToTask(const RobotModel& model,
                            const Eigen::Vector3d& v_W);

}  // namespace mfstudy::model
