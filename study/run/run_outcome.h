#pragma once

// How one run went, as the loop (runner.h) makes it and the analysis
// (metrics.h), the run cache and the report read it.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/run/run_log.h"
#include "study/run/run_status.h"

namespace mfstudy::study {

/// How one run went. The default is a run that was never simulated.
struct RunOutcome {
  RunStatus status{RunStatus::kFailed};
  /// The first tick that did not converge, or why the run failed (empty: ok).
  std::string message{"not simulated"};
  /// Why the run is not ok, one line each (empty: ok).
  std::vector<std::string> reasons;
  /// The rule each line of `reasons` states, in the same order.
  std::vector<ReasonTag> reason_kinds;
  RunLog log;
  /// Tick counts per solver status, KKT residual max, iterations, certificate.
  nlohmann::json solver;
  double wall_s{};
  /// The run's metrics and limit events (metrics.h), computed as it went.
  nlohmann::json metrics, limit_events;
};

/// results.json's `reason_kinds` of a run: [{kind, worst (null where it has
/// no amount), unit}], one for each of its `reasons`.
nlohmann::json ReasonKindsToJson(const std::vector<ReasonTag>& tags);
/// @throws std::runtime_error on an unknown kind or a malformed entry.
std::vector<ReasonTag> ReasonKindsFromJson(const nlohmann::json& j);

}  // namespace mfstudy::study
