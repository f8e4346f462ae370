#pragma once

#include <nlohmann/json.hpp>

#include "study/config/paper_spec.h"

namespace mfstudy::study {

/// Evaluates a case's `paper` block (config/paper_spec.h) against the case's
/// runs as results.json has them (`metrics`, `limit_events`). Numbers are
/// reproduced when |ours − paper| ≤ tolerance·|paper|; booleans when equal.
/// Returns one row per entry, in the block's order: {figure, source, paper,
/// ours, deviation, band (the tolerance; null for yes/no figures), verdict
/// (`reproduced`, `deviates`, or `not_comparable` when ours has no value of
/// the paper's kind), note (if any)}.
nlohmann::json ComparePaper(const PaperSpec& spec,
                            const nlohmann::json& case_runs);

/// Counts of each verdict over every case's `comparison`, in case order, and
/// which figures deviate or are not comparable ("case: figure"); and each run
/// not ok of a case with a comparison, `not_ok_as_the_paper_shows` ({run
/// "case/run", figure, source}: a status(RUN) figure of its case reproduced)
/// or `not_ok_unexpected` ("case/run").
nlohmann::json SummarizeComparisons(const nlohmann::json& results,
                                    const std::vector<std::string>& case_order);

}  // namespace mfstudy::study
