#pragma once

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

namespace mfstudy::model {

/// Limits of one joint, SI units; a continuous joint's position limits are
/// −∞ and +∞.
struct JointLimits {
  double q_min_rad{};
  double q_max_rad{};
  double dq_max_rad_per_s{};  ///< symmetric speed limit
  double tau_max_Nm{};        ///< symmetric effort limit
};

/// One revolute (or continuous) joint of a serial chain. X_PJ places the joint frame J in the
/// frame of the previous moving link P (or of the ground for the first joint);
/// the joint rotates about axis_J, a unit vector in J.
struct Joint {
  std::string name;
  Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d axis_J{Eigen::Vector3d::UnitZ()};
  JointLimits limits;
};

/// Mass properties of the body moved by one joint, fixed descendants merged,
/// expressed in the joint's child frame.
struct BodyInertia {
  double mass_kg{};
  Eigen::Vector3d p_com{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d I_com{Eigen::Matrix3d::Zero()};  ///< about the centre of mass
};

/// Which Cartesian components the task uses: the planar arm works in x-y.
enum class TaskSpace { kXY, kXYZ };
/// "xy", "xyz": the study key `robot.task_space`.
std::string_view ToString(TaskSpace task);

/// Immutable description of a serial revolute chain from base to tool, read
/// from URDF. Structure only: configurations are passed to the functions in
/// kinematics.h.
class RobotModel {
 public:
  /// Reads `urdf_path` with urdfdom and extracts the chain from the root link
  /// to `tool_link`. @throws std::invalid_argument naming the file and the
  /// broken rule (unreadable file, unknown link, unsupported joint type,
  /// missing limits, non-unit axis).
  static RobotModel LoadUrdf(const std::string& urdf_path,
                             const std::string& tool_link, TaskSpace task);

  int num_dofs() const { return static_cast<int>(joints_.size()); }
  int task_dim() const { return task_ == TaskSpace::kXY ? 2 : 3; }
  TaskSpace task_space() const { return task_; }
  const std::string& name() const { return name_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<BodyInertia>& bodies() const { return bodies_; }
  /// Tool point T in the child frame of the last joint.
  const Eigen::Isometry3d& X_NT() const { return X_NT_; }

 private:
  std::string name_;
  TaskSpace task_{TaskSpace::kXYZ};
  std::vector<Joint> joints_;
  std::vector<BodyInertia> bodies_;
  Eigen::Isometry3d X_NT_{Eigen::Isometry3d::Identity()};
};

}  // namespace mfstudy::model
