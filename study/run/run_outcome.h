#pragma once

// How one run went, as the loop (runner.h) makes it and the analysis
// (metrics.h), the run cache, the study driver and the report read it.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/run/run_log.h"
#include "study/run/run_metrics.h"
#include "study/run/run_status.h"

namespace mfstudy::study {

/// What results.json and a cache entry hold of a run: its status and why,
/// and what it measured. The default is a run that was never simulated.
struct RunResult {
  RunStatus status{RunStatus::kFailed};
  /// The first tick that did not converge, or why the run failed (empty: ok).
  std::string message{"not simulated"};
  /// Why the run is not ok, one line each (empty: ok).
  std::vector<std::string> reasons;
  /// The rule each line of `reasons` states, in the same order.
  std::vector<ReasonTag> reason_kinds;
  SolverSummary solver;
  RunMetrics metrics;
  std::vector<LimitEvent> limit_events;
};

/// A case's runs by name.
using CaseResults = std::map<std::string, RunResult>;

/// A run's result with its log and its wall time.
struct RunOutcome : RunResult {
  RunLog log;
  double wall_s{};
};

/// results.json's `reason_kinds` of a run: [{kind, worst (null where it has
/// no amount), unit}], one for each of its `reasons`.
nlohmann::json ReasonKindsToJson(const std::vector<ReasonTag>& tags);
/// @throws std::runtime_error on an unknown kind or a malformed entry.
std::vector<ReasonTag> ReasonKindsFromJson(const nlohmann::json& j);

/// The keys of a run's entry in results.json and in the cache: status,
/// message, reasons, reason_kinds, solver, metrics, limit_events.
nlohmann::json ToJson(const RunResult& r);
/// Reads those keys of `j` (others are left to the caller).
/// @throws std::runtime_error naming what is missing or malformed.
RunResult RunResultFromJson(const nlohmann::json& j);

}  // namespace mfstudy::study
