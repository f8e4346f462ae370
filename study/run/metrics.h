#pragma once

#include <nlohmann/json.hpp>

#include "study/config/config.h"
#include "study/run/runner.h"

namespace mfstudy::study {

/// The metrics of a run from its log (documented in docs/outputs.md).
nlohmann::json CalcRunMetrics(const RunConfig& config,
                              const RunOutcome& outcome);

/// When each joint reached (within 1e-6) or exceeded (by more than 1e-9) each
/// of its bounds: [{joint (1-based), bound, kind, t_start_s, t_end_s,
/// extreme}], at most 200 events.
nlohmann::json CalcLimitEvents(const RunConfig& config,
                               const RunOutcome& outcome);

}  // namespace mfstudy::study
