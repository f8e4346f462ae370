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

}  // namespace mfstudy::report
