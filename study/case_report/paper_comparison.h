#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "study/config/paper_spec.h"
#include "study/run/run_outcome.h"

namespace mfstudy::study {

/// How a paper figure compares with ours.
enum class Verdict { kReproduced, kDeviates, kNotComparable };

std::string_view ToString(Verdict verdict);
std::optional<Verdict> ParseVerdict(std::string_view name);

/// One entry of a case's `paper` block against the case's runs.
struct ComparisonRow {
  std::string figure, source;
  /// The paper's value and ours: numbers, yes/no, or statuses ("ok", ...);
  /// ours is null where the runs have no value of the paper's kind.
  nlohmann::json paper, ours;
  /// (ours − paper)/|paper| for numbers; "none", "opposite", "other status"
  /// or "also <kinds>" otherwise; null when not comparable.
  nlohmann::json deviation;
  /// The tolerance, for numbers.
  std::optional<double> band;
  Verdict verdict{Verdict::kNotComparable};
  std::optional<std::string> note;
  /// A status(RUN) entry: the run, its reason kinds (each once, in order)
  /// and the paper's (when the entry lists them).
  std::optional<std::string> run;
  std::vector<std::string> ours_reasons;
  std::optional<std::vector<std::string>> paper_reasons;
};

/// Evaluates a case's `paper` block (config/paper_spec.h) against the case's
/// runs. Numbers are reproduced when |ours − paper| ≤ tolerance·|paper|;
/// booleans when equal; statuses when equal and no reason is one the entry
/// does not list. One row per entry, in the block's order.
std::vector<ComparisonRow> ComparePaper(const PaperSpec& spec,
                                        const CaseResults& case_runs);

/// results.json's `comparison` of a case: [{figure, source, paper, ours,
/// deviation, band (null for yes/no figures), verdict, note (if any), and
/// for a status entry run, ours_reasons, paper_reasons (if listed)}].
nlohmann::json ToJson(const std::vector<ComparisonRow>& rows);
/// @throws std::runtime_error on a malformed row.
std::vector<ComparisonRow> ComparisonRowsFromJson(const nlohmann::json& j);

/// A case as SummarizeComparisons reads it.
struct CaseComparison {
  std::string name;
  /// The case's runs in the study file's order, with their results.
  std::vector<std::string> run_order;
  const CaseResults* runs{nullptr};
  std::vector<ComparisonRow> rows;
};

/// Counts of each verdict over the cases' rows, in case order, and which
/// figures deviate or are not comparable ("case: figure"); and each run not
/// ok of a case with a comparison, `not_ok_as_the_paper_shows` ({run
/// "case/run", figure, source}: a status(RUN) figure of its case reproduced)
/// or `not_ok_unexpected` ("case/run").
nlohmann::json SummarizeComparisons(const std::vector<CaseComparison>& cases);

}  // namespace mfstudy::study
