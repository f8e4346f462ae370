#pragma once

// A whole log replayed through the run's analysis (RunAnalysis), as the
// tests judge a run they simulated with its log kept.

#include <nlohmann/json.hpp>
#include <vector>

#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/run_outcome.h"

namespace mfstudy::study {

inline RunAnalysis ReplayLog(const RunConfig& cfg,
                             const std::vector<TickRecord>& ticks) {
  RunAnalysis a(cfg);
  for (const TickRecord& r : ticks) a.Add(r);
  return a;
}

/// RunAnalysis::physical_reasons of a log.
inline std::vector<RunReason> FindPhysicalReasons(
    const RunConfig& cfg, const std::vector<TickRecord>& ticks) {
  return ReplayLog(cfg, ticks).physical_reasons();
}

/// RunAnalysis::metrics of a run's log, solver statistics and wall time.
inline RunMetrics CalcRunMetrics(const RunConfig& cfg, const RunOutcome& out) {
  return ReplayLog(cfg, out.log.ticks).metrics(out.solver, out.wall_s);
}

/// RunAnalysis::limit_events of a run's log.
inline std::vector<LimitEvent> CalcLimitEvents(const RunConfig& cfg,
                                               const RunOutcome& out) {
  return ReplayLog(cfg, out.log.ticks).limit_events();
}

}  // namespace mfstudy::study
