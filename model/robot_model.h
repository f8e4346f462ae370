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

/// A joint's friction as its URDF `<dynamics>` gives it (0 where absent).
struct JointDynamics {
  double damping_Nms_per_rad{};  ///< viscous
  double friction_Nm{};          ///< Coulomb
};

/// One revolute (or continuous) joint of a serial chain. X_PJ places the joint frame J in the
/// frame of the previous moving link P (or of the ground for the first joint);
/// the joint rotates about axis_J, a unit vector in J.
struct Joint {
  std::string name;
  /// The URDF link it moves.
  std::string child_link;
  Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};
  Eigen::Vector3d axis_J{Eigen::Vector3d::UnitZ()};
  JointLimits limits;
  JointDynamics dynamics;
};

/// Mass properties of the body moved by one joint, fixed descendants merged,
/// expressed in the joint's child frame.
struct BodyInertia {
  double mass_kg{};
  Eigen::Vector3d p_com{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d I_com{Eigen::Matrix3d::Zero()};  ///< about the centre of mass
};

/// A capsule on one moving body: the segment a–b swept by a ball of radius r,
/// in the body's frame (its joint's child frame, turned by the joint angle).
struct LinkCapsule {
  /// The URDF link it comes from.
  std::string link;
  /// The index of the joint that moves it.
  int body{};
  Eigen::Vector3d a_B{Eigen::Vector3d::Zero()}, b_B{Eigen::Vector3d::Zero()};
  double radius_m{};
  /// From the link's URDF collision geometry; false: the segment from its
  /// joint to the next joint, radius 0 (the study may widen it).
  bool from_urdf{false};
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
  /// The arm's collision capsules, checked against the surface every tick:
  /// each moving body's URDF collision shapes as capsules that contain them
  /// (spheres, cylinders, boxes; meshes are not read), or where a body has
  /// none, the segment to the next joint. The fixed base and the last body
  /// (it carries the tool, whose contact is the plant's) are not checked.
  const std::vector<LinkCapsule>& link_capsules() const { return capsules_; }

 private:
  std::string name_;
  TaskSpace task_{TaskSpace::kXYZ};
  std::vector<Joint> joints_;
  std::vector<BodyInertia> bodies_;
  Eigen::Isometry3d X_NT_{Eigen::Isometry3d::Identity()};
  std::vector<LinkCapsule> capsules_;
};

}  // namespace mfstudy::model
