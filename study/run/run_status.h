#pragma once

// How a run ended and why: the vocabulary of results.json's `status` and
// `reason_kinds`, which a study's paper block names too.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace mfstudy::study {

/// How a run ended (docs/outputs.md):
///   kOk:       every tick solved, the tool touched the surface, did not start
///              inside it, never lost contact after touching it, and kept
///              every joint bound;
///   kDegraded: the run went to its end (or was stopped because its force
///              loop diverged) but one of those did not hold, or its force
///              loop did not converge; the run's `reasons` name each (solves
///              counted in results.json's `solver.status_counts`);
///   kFailed:   the run could not start or the simulation could not go on (the
///              log ends there); also the state of a run not simulated yet.
enum class RunStatus { kOk, kDegraded, kFailed };

/// The rule a run that is not ok broke, one for each line of its `reasons`
/// (docs/outputs.md, `reason_kinds`).
enum class ReasonKind {
  /// The run could not start or go on.
  kFailed,
  /// The force loop kept oscillating or diverged (metrics.force_stability).
  kForceStability,
  /// Ticks the controller's QP had no feasible point on.
  kInfeasibleTicks,
  /// Ticks whose solve spent its iteration budget.
  kMaxIterationsTicks,
  /// Ticks with non-finite QP data.
  kNonFiniteTicks,
  kNeverTouched,
  /// Started inside the surface pressing far more than asked.
  kStartsInside,
  /// Lost contact after the first tick in contact.
  kLostContact,
  /// A link of the arm (not the tool's body) went more than 1 mm in.
  kLinkInSurface,
  kJointPosition,
  kJointVelocity,
  kJointTorque,
  /// A servo update clamped a motor to its torque limit.
  kServoSaturated,
  /// After settle_s a joint's speed over a tick missed its command by more
  /// than the bound.
  kServoTracking,
};
inline constexpr std::array<ReasonKind, 14> kReasonKinds = {
    ReasonKind::kFailed,          ReasonKind::kForceStability,
    ReasonKind::kInfeasibleTicks, ReasonKind::kMaxIterationsTicks,
    ReasonKind::kNonFiniteTicks,  ReasonKind::kNeverTouched,
    ReasonKind::kStartsInside,    ReasonKind::kLostContact,
    ReasonKind::kLinkInSurface,   ReasonKind::kJointPosition,
    ReasonKind::kJointVelocity,   ReasonKind::kJointTorque,
    ReasonKind::kServoSaturated,  ReasonKind::kServoTracking};

// The names are the file format (results.json, a study's paper block):
// header-only, so the study reader checks them without the run's library.
inline std::string_view ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kDegraded:
      return "degraded";
    case RunStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

inline std::optional<RunStatus> ParseRunStatus(std::string_view name) {
  for (RunStatus s : {RunStatus::kOk, RunStatus::kDegraded, RunStatus::kFailed})
    if (ToString(s) == name) return s;
  return std::nullopt;
}

inline std::string_view ToString(ReasonKind kind) {
  switch (kind) {
    case ReasonKind::kFailed:
      return "failed";
    case ReasonKind::kForceStability:
      return "force_stability";
    case ReasonKind::kInfeasibleTicks:
      return "infeasible_ticks";
    case ReasonKind::kMaxIterationsTicks:
      return "max_iterations_ticks";
    case ReasonKind::kNonFiniteTicks:
      return "non_finite_ticks";
    case ReasonKind::kNeverTouched:
      return "never_touched";
    case ReasonKind::kStartsInside:
      return "starts_inside";
    case ReasonKind::kLostContact:
      return "lost_contact";
    case ReasonKind::kLinkInSurface:
      return "link_in_surface";
    case ReasonKind::kJointPosition:
      return "joint_position";
    case ReasonKind::kJointVelocity:
      return "joint_velocity";
    case ReasonKind::kJointTorque:
      return "joint_torque";
    case ReasonKind::kServoSaturated:
      return "servo_saturated";
    case ReasonKind::kServoTracking:
      return "servo_tracking";
  }
  return "unknown";
}

inline std::optional<ReasonKind> ParseReasonKind(std::string_view name) {
  for (ReasonKind k : kReasonKinds)
    if (ToString(k) == name) return k;
  return std::nullopt;
}

/// A rule broken and by how much at worst: ticks, seconds out of contact,
/// metres into the surface, the largest excess over a joint bound; NaN where
/// the rule has no amount (a run that failed, one that never touched).
struct ReasonTag {
  ReasonKind kind{ReasonKind::kFailed};
  double worst{};
  std::string unit;
};

/// One line of a run's `reasons` with its tag.
struct RunReason {
  std::string text;
  ReasonTag tag;
};

}  // namespace mfstudy::study
