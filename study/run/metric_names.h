#pragma once

// The names of results.json that a study's paper block may write: its scalar
// metrics ("RUN.METRIC") and the joint bounds of a limit event. Header-only,
// like run_status.h, so that the study reader checks a paper block by them
// without the run's library.

#include <array>
#include <optional>
#include <string_view>
#include <utility>

namespace mfstudy::study {

/// The scalar members of RunMetrics (run_metrics.h) a paper entry may read.
enum class ScalarMetric {
  kSteadyTauNorm,
  kMeanTauNorm,
  kJTau,
  kMaxPositionError,
  kMaxForceError,
  kMaxNormalForceError,
  kMaxOrientationError,
  kMaxPositionErrorSinceContact,
  kMaxForceErrorSinceContact,
  kMaxNormalForceErrorSinceContact,
  kMaxOrientationErrorSinceContact,
  kFirstContact,
  kRnnGapMax,
  kRnnGapBoundMax,
  kKktResidualMax,
  kSimulated,
  kWall,
};

/// Each scalar metric with its key in results.json's `metrics`.
inline constexpr std::array<std::pair<ScalarMetric, std::string_view>, 17>
    kScalarMetrics = {{
        {ScalarMetric::kSteadyTauNorm, "steady_tau_norm_Nm"},
        {ScalarMetric::kMeanTauNorm, "mean_tau_norm_Nm"},
        {ScalarMetric::kJTau, "J_tau_Nms"},
        {ScalarMetric::kMaxPositionError, "max_position_error_m"},
        {ScalarMetric::kMaxForceError, "max_force_error_N"},
        {ScalarMetric::kMaxNormalForceError, "max_normal_force_error_N"},
        {ScalarMetric::kMaxOrientationError, "max_orientation_error_rad"},
        {ScalarMetric::kMaxPositionErrorSinceContact,
         "max_position_error_since_contact_m"},
        {ScalarMetric::kMaxForceErrorSinceContact,
         "max_force_error_since_contact_N"},
        {ScalarMetric::kMaxNormalForceErrorSinceContact,
         "max_normal_force_error_since_contact_N"},
        {ScalarMetric::kMaxOrientationErrorSinceContact,
         "max_orientation_error_since_contact_rad"},
        {ScalarMetric::kFirstContact, "first_contact_s"},
        {ScalarMetric::kRnnGapMax, "rnn_gap_max"},
        {ScalarMetric::kRnnGapBoundMax, "rnn_gap_bound_max"},
        {ScalarMetric::kKktResidualMax, "kkt_residual_max"},
        {ScalarMetric::kSimulated, "simulated_s"},
        {ScalarMetric::kWall, "wall_s"},
    }};

inline std::string_view ToString(ScalarMetric m) {
  for (const auto& [metric, name] : kScalarMetrics)
    if (metric == m) return name;
  return "unknown";
}

inline std::optional<ScalarMetric> ParseScalarMetric(std::string_view name) {
  for (const auto& [metric, key] : kScalarMetrics)
    if (key == name) return metric;
  return std::nullopt;
}

/// One side of one kind of joint bound (config.h's JointBounds).
enum class JointBound { kQMin, kQMax, kDqMin, kDqMax, kTauMin, kTauMax };

inline constexpr std::array<JointBound, 6> kJointBounds = {
    JointBound::kQMin,  JointBound::kQMax,   JointBound::kDqMin,
    JointBound::kDqMax, JointBound::kTauMin, JointBound::kTauMax};

inline std::string_view ToString(JointBound b) {
  switch (b) {
    case JointBound::kQMin:
      return "q_min";
    case JointBound::kQMax:
      return "q_max";
    case JointBound::kDqMin:
      return "dq_min";
    case JointBound::kDqMax:
      return "dq_max";
    case JointBound::kTauMin:
      return "tau_min";
    case JointBound::kTauMax:
      return "tau_max";
  }
  return "unknown";
}

inline std::optional<JointBound> ParseJointBound(std::string_view name) {
  for (JointBound b : kJointBounds)
    if (ToString(b) == name) return b;
  return std::nullopt;
}

}  // namespace mfstudy::study
