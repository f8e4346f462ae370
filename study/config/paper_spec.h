#pragma once

// A case's `paper` block, parsed once when the study is read.
//
// clang-format off
// Each entry names a figure, the paper's value and an expression for ours:
//   "RUN.METRIC"                  a scalar metric (metric_names.h; e.g. "rnn.J_tau_Nms")
//   "reduction(A, B)"             (A − B)/A of two such metrics
//   "exceeds(RUN, JOINT, BOUND)"  whether joint JOINT (1-based) went beyond BOUND
//                                 (q_min, q_max, dq_min, dq_max, tau_min, tau_max)
//   "reaches(RUN, JOINT, BOUND)"  whether it reached (within 1e-6) or went beyond BOUND
//   "keeps_bounds(RUN)"           whether RUN had no limit violation at all
//   "status(RUN)"                 RUN's status ("ok", "degraded", "failed"); the
//                                 entry's "reasons" lists the reason kinds the
//                                 paper shows it with (none: any)
// clang-format on

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "study/run/metric_names.h"
#include "study/run/run_status.h"

namespace mfstudy::study {

struct PaperExpression {
  enum class Kind {
    kMetric,
    kReduction,
    kExceeds,
    kReaches,
    kKeepsBounds,
    kStatus
  };
  Kind kind{Kind::kMetric};
  /// kMetric, kReduction: "RUN.METRIC" paths; the others: RUN[, JOINT, BOUND].
  std::vector<std::string> args;
  /// The runs the expression reads.
  std::vector<std::string> Runs() const;
};

struct PaperEntry {
  std::string figure;
  /// The paper's value: a number or true/false; for status(RUN), a status.
  nlohmann::json paper;
  PaperExpression ours;
  /// Numbers are reproduced when |ours − paper| ≤ tolerance·|paper|.
  double tolerance{0.2};
  /// Where the paper states it (e.g. "Fig. 4, Sec. V-B"); empty if not given.
  std::string source;
  std::optional<std::string> note;
  /// status(RUN): the reasons the paper shows the run with; a run of the
  /// paper's status with any other reason deviates (empty: any reason).
  std::vector<ReasonKind> reasons;
};

using PaperSpec = std::vector<PaperEntry>;

/// Parses and checks a `paper` block (syntax, run names, joint numbers,
/// bounds); `where` is the key path of its case.
/// @throws ConfigError naming the file, the entry, the value and the rule.
PaperSpec ReadPaperSpec(const nlohmann::json& spec,
                        const std::vector<std::string>& run_names,
                        const std::string& file, const std::string& where);

}  // namespace mfstudy::study
