#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "study/config.h"
#include "study/run_log.h"

namespace mfstudy::study {

/// How a run ended: `ok` (every tick solved), `degraded` (some ticks had a
/// non-converged, infeasible or non-finite solve, counted in `solver`), or
/// `failed` (the simulation could not go on; the log ends there).
struct RunOutcome {
  std::string status{"ok"};
  std::string message;
  RunLog log;
  nlohmann::json
      solver;  ///< tick counts per solver status, KKT residual max, iterations
  double wall_s{};
};

/// Progress callback: (simulated time, duration) in seconds.
using ProgressFn = std::function<void(double, double)>;

/// Simulates one run: Simbody plant + RNN controller at the control rate.
RunOutcome ExecuteRun(const RunConfig& config, const ProgressFn& progress = {});

/// The metrics of issue A from a run's log (documented in docs/outputs.md).
nlohmann::json CalcRunMetrics(const RunConfig& config,
                              const RunOutcome& outcome);

}  // namespace mfstudy::study
