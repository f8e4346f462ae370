#pragma once

#include <nlohmann/json.hpp>

#include "study/config/paper_spec.h"

namespace mfstudy::study {

/// Evaluates a case's `paper` block (config/paper_spec.h) against the case's
/// runs as results.json has them (`metrics`, `limit_events`). Numbers are
/// reproduced when |ours − paper| ≤ tolerance·|paper|; booleans when equal.
/// Returns {paper: {...}, ours: {...}, deviation: {...}, verdict: {...},
/// notes: {...}}, each keyed by figure.
nlohmann::json ComparePaper(const PaperSpec& spec,
                            const nlohmann::json& case_runs);

}  // namespace mfstudy::study
