#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mfstudy::report {

/// Writes a self-contained index.html (relative links only, inline style, no
/// scripts, works from file://) for a study's results.json content: per case
/// the paper-vs-ours table, the runs' metrics and solver statistics with
/// links to their CSV and resolved config, and the figures; machine, library
/// versions and wall times at the end.
void WriteIndexHtml(const nlohmann::json& results, const std::string& path);

/// Writes the one page of `mfstudy compare` (the content of compare.json):
/// the summary, the runs whose status changed (with their reasons), the paper
/// figures whose verdict changed, the runs found in one output only, and per
/// matched run the metrics that differ (A, B, B − A, relative).
void WriteCompareHtml(const nlohmann::json& comparison,
                      const std::string& path);

}  // namespace mfstudy::report
