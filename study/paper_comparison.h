#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/config.h"
#include "study/runner.h"

namespace mfstudy::study {

/// When each joint reached (within 1e-6) or exceeded (by more than 1e-9) each
/// of its bounds: [{joint (1-based), bound, kind, t_start_s, t_end_s,
/// extreme}].
nlohmann::json CalcLimitEvents(const RunConfig& config,
                               const RunOutcome& outcome);

/// Evaluates a case's `paper` block against its runs. Each entry names a
/// figure, the paper's value and an expression for ours:
///   "RUN.METRIC"                 a metric of results.json (e.g.
///   "rnn.J_tau_Nms") "reduction(A, B)"            (A − B)/A of two such
///   metrics "exceeds(RUN, JOINT, BOUND)" whether joint JOINT (1-based) went
///   beyond BOUND
///                                (q_min, q_max, dq_min, dq_max, tau_min,
///                                tau_max)
///   "reaches(RUN, JOINT, BOUND)" whether it reached (within 1e-6) or went
///   beyond BOUND "keeps_bounds(RUN)"          whether RUN had no limit
///   violation at all
/// Numbers are reproduced when |ours − paper| ≤ tolerance·|paper| (tolerance
/// from the entry, default 0.2); booleans when equal. Returns
/// {paper: {...}, ours: {...}, deviation: {...}, verdict: {...}, notes: {...}}.
nlohmann::json ComparePaper(const nlohmann::json& spec,
                            const nlohmann::json& case_runs);

/// Checks a `paper` block's syntax and run names at load time; `where` is the
/// key path of its case. @throws ConfigError naming the file, the entry, the
/// value and the rule.
void ValidatePaperSpec(const nlohmann::json& spec,
                       const std::vector<std::string>& run_names,
                       const std::string& file, const std::string& where);

}  // namespace mfstudy::study
