#pragma once

// A start pose from a request: the joint angles that put the tool on a
// point (and its axis along a direction), inside the joint limits, solved
// with Ceres from a seed.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "model/robot_model.h"

namespace mfstudy::model {

struct ToolPoseRequest {
  /// The tool point's target, world frame [m]; only its task components count.
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};
  /// The tool axis's (z of the tool frame) target, unit; none: free.
  std::optional<Eigen::Vector3d> axis_W;
};

struct InverseKinematicsOptions {
  /// The starting guess [rad], size n; the solution is usually the one nearest it.
  Eigen::VectorXd seed;
  /// Joint limits the solution keeps [rad], size n (±∞ allowed).
  Eigen::VectorXd q_min, q_max;
  double position_tolerance_m{1e-9};
  double axis_tolerance_rad{1e-9};
  int max_iterations{200};
  /// Starts tried, in order, after `seed` when it does not solve (a seed at
  /// a singular pose, the straight arm, gets nowhere): CalcRestartSeeds.
  int max_restarts{16};
};

struct InverseKinematicsSummary {
  enum class Status {
    /// Both errors within their tolerances.
    kSolved,
    /// The best pose within the limits misses the target.
    kUnreachable,
  };
  Status status{Status::kUnreachable};
  std::string message;
  Eigen::VectorXd q;
  double position_error_m{};
  double axis_error_rad{};
};

/// The starts tried after a seed that did not solve, deterministic: the
/// middle of each joint's range (0 without limits) nudged by 0.3 rad off it,
/// then points of a Halton sequence spread over the ranges (over [−π, π]
/// where a joint has no limits), `count` in all, inside the limits.
std::vector<Eigen::VectorXd> CalcRestartSeeds(const Eigen::VectorXd& q_min,
                                              const Eigen::VectorXd& q_max,
                                              int count);

/// The joint angles nearest `options.seed` (a local least-squares solve) that
/// put the tool at `request`, within the joint limits; where the seed does
/// not solve, the first of the restart seeds that does (the message says
/// which), else the best pose found.
/// @throws std::invalid_argument on sizes or a seed outside the limits.
InverseKinematicsSummary SolveToolPose(const RobotModel& model,
                                       const ToolPoseRequest& request,
                                       const InverseKinematicsOptions& options);

}  // namespace mfstudy::model
