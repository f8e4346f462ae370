#pragma once

// `mfstudy merge DIR... --out DIR`: the outputs of a study's shards as one
// output, as if the study had run whole (docs/studies.md, "Merging shards").

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/config/config.h"

namespace mfstudy::study {

struct MergeCommandOptions {
  std::vector<std::string> dirs;
  std::string out_dir;
  int jobs{2};
  bool status_line{false};
};

/// What every shard must agree on, read from its results.json: a shard is
/// untrusted input (ReadShardHeader checks each field's type).
struct ShardHeader {
  std::filesystem::path dir;
  std::string study, source, version, study_hash;
  nlohmann::json selection;
  /// What `mfstudy run` set over the study file (results.json `overrides`).
  StudyOverrides overrides;
  /// Shard k of n; {0, 0} for a whole study (merged or unsharded).
  int k{0}, n{0};
};

/// The header of the output in `dir`.
/// @throws std::invalid_argument naming the output and what is wrong.
ShardHeader ReadShardHeader(const std::filesystem::path& dir);

/// Checks that the outputs are the shards of one study (the same study hash,
/// the same --only selection, made by this program's version, shards K/N each
/// once and none missing), reads the study file again (it must still give the
/// shards' study hash), and publishes its output with every run taken from
/// the shards' run caches; the report, the experiments and the paper
/// comparisons are made anew over the whole study. Returns results.json's
/// content.
/// @throws std::invalid_argument (exit code 2) naming the output and the rule
///         it breaks, before anything is written.
nlohmann::json RunMerge(const MergeCommandOptions& options);

}  // namespace mfstudy::study
