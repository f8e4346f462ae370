#pragma once

// The study's HTML pages: index.html of an output and the page of
// `mfstudy compare`. Self-contained (relative links only, inline style, no
// scripts, works from file://).

#include <nlohmann/json.hpp>
#include <string>

namespace mfstudy::study {

/// Writes index.html for a study's results.json content: the front (the
/// study at a glance, the runs not ok by reason, against the paper), per
/// case the paper-vs-ours table, the runs' metrics and solver statistics
/// with links to their CSV and resolved config, the sweep's and the online
/// estimators' sections and the figures; machine and library versions at
/// the end. Each run is read as a RunResult (run_outcome.h).
/// @throws std::runtime_error if a run's entry is malformed or the file
/// cannot be written.
void WriteIndexHtml(const nlohmann::json& results, const std::string& path);

/// Writes the one page of `mfstudy compare` (the content of compare.json):
/// the summary, the runs whose status changed (with their reasons), the paper
/// figures whose verdict changed, the runs found in one output only, and per
/// matched run the metrics that differ (A, B, B − A, relative).
void WriteCompareHtml(const nlohmann::json& comparison,
                      const std::string& path);

}  // namespace mfstudy::study
