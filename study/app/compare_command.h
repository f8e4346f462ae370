#pragma once

// `mfstudy compare A B --out DIR`: two study outputs side by side, runs
// matched by case and run name (docs/outputs.md, "Comparing two outputs").

#include <nlohmann/json.hpp>
#include <string>

namespace mfstudy::study {

struct CompareCommandOptions {
  std::string a_dir, b_dir, out_dir{"out/compare"};
};

/// The comparison of two results.json contents: per matched run its status
/// in each and every numeric metric in each with B − A; the runs found in one
/// only; the paper figures whose verdict differs; counts in `summary`.
nlohmann::json CompareResults(const nlohmann::json& a, const nlohmann::json& b);

/// Reads A/results.json and B/results.json, writes compare.json and
/// index.html into out_dir atomically. Returns compare.json's content.
/// @throws std::invalid_argument (exit code 2) for a folder without a
///         readable results.json, or an out_dir that is A or B.
nlohmann::json RunCompare(const CompareCommandOptions& options);

}  // namespace mfstudy::study
