#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "study/config/config.h"
#include "study/run/run_outcome.h"

namespace mfstudy::study {

/// A swept case with more runs than this in the study file is a large
/// sweep: shown by its metrics (the summary and figures below), not by a
/// curve per run.
inline constexpr int kMaxOverlaidRuns = 12;

/// One run of a stability map: its k_f / k̂_f (k̂_f at its start), the
/// loop's delay (command and measurement ticks), its verdict and the loop
/// model's critical ratio for its row (nullopt: not modelled).
struct StabilityCell {
  double ratio{0};
  int delay_ticks{0};
  StabilityVerdict verdict{StabilityVerdict::kConverging};
  std::optional<double> critical_ratio;
};

/// A row of a stability map (one delay): the model's boundary and the
/// simulated one, bracketed by the largest ratio that converged below the
/// smallest that did not.
struct StabilityRow {
  int delay_ticks{0};
  long runs{0}, converging{0}, limit_cycle{0}, diverging{0};
  std::optional<double> predicted_critical_ratio, last_converging_ratio,
      first_not_converging_ratio;
};

/// The runs of a case that have a verdict (metrics.force_stability).
std::vector<StabilityCell> CollectStabilityCells(
    const std::vector<const RunConfig*>& configs, const CaseResults& runs);

/// The map's rows, by delay; empty unless the cells span two ratios or more.
std::vector<StabilityRow> CalcStabilityRows(
    const std::vector<StabilityCell>& cells);

/// Whether a case is swept (any of its runs carries swept values).
bool IsSwept(const std::vector<const RunConfig*>& configs);

/// Whether the run belongs to a large sweep (above).
bool InLargeSweep(const RunConfig& config);

/// Whether the report reads the run's log: every run but a large sweep's,
/// whose runs are read only if they ask for their own figures, frames or
/// animation. The run cache keeps the log of these runs only.
bool ReportReadsLog(const RunConfig& config);

/// Why a run left a joint bound, by the first rule that holds (docs/report.md,
/// "Sweeps"): {"run", "explanation" (infeasible, encoder_error, force_model or
/// unexplained), "detail"}.
nlohmann::json ExplainLimitException(const RunConfig& config,
                                     const RunResult& run);

/// A swept case as a whole, from its runs' results entries alone
/// (results.json `cases.C.sweep_summary`; the rules: docs/report.md,
/// "Sweeps"):
///   `runs`, `status_counts`, `keys` (the swept key paths);
///   `groups`: per run of the study file (its generated runs together):
///     `runs`, `ok`, `failed`, `within_limits` (no tick past a joint's
///     position, speed or torque bound), `force_within_band` and
///     `position_within_band` (largest normal force and position error after
///     settle_s within the run's `report.force_band_N` and
///     `report.position_band_m`), `kept_contact` (touched and never lost it),
///     `limit_exceptions` (the runs that broke a limit);
///   `torque_reduction`: 1 − J_τ(with the τ term)/J_τ(without) over pairs of
///     RNN runs with and without it that share their swept values: `pairs`,
///     `min`, `median`, `max`, `by_run` (keyed by the run with the term);
///   `failing`: every run not ok, with its status, reasons and config;
///   `stability` (a case whose runs span two k_f / k̂_f or more and have a
///     verdict): `rows` of CalcStabilityRows.
nlohmann::json SummarizeSweep(const std::vector<const RunConfig*>& configs,
                              const CaseResults& runs);

/// The sweep's figures, drawn by one gnuplot: for each group the
/// distribution (empirical CDF) of the force and position errors and of the
/// torque reduction, and each of them against each numeric swept key, dots
/// coloured by status; a stability map where the summary has `stability`.
/// Returns [{"src": "figures/…png", "caption": …}].
/// @throws std::runtime_error if a figure cannot be drawn.
nlohmann::json WriteSweepFigures(const std::string& case_name,
                                 const std::vector<const RunConfig*>& configs,
                                 const CaseResults& runs,
                                 const nlohmann::json& summary,
                                 const std::filesystem::path& figures_dir);

}  // namespace mfstudy::study
