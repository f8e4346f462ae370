#pragma once

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "study/config/config.h"
#include "study/run/run_status.h"

namespace mfstudy::study {

struct StudyOptions {
  /// Replaced atomically when the study completes.
  std::string out_dir;
  /// Runs simulated in parallel.
  int jobs{1};
  /// On stderr, one status line rewritten in place (for a terminal);
  /// otherwise one plain line per finished run.
  bool status_line{false};
  /// The shard this output holds, {k, n} (results.json `shard`); {0, 0}:
  /// the whole study.
  std::array<int, 2> shard{0, 0};
  /// Rerun every run, also those the run cache holds.
  bool force{false};
  /// false: every run must come from a cache (merge); none is simulated.
  bool simulate{true};
  /// Outputs whose run caches are read besides out_dir's own (merge: the
  /// shards).
  std::vector<std::string> cache_sources;
  /// Who the study is (SetStudyIdentity): results.json `study_hash` and
  /// `selection`, and the hashes of every run of the study file, whose cache
  /// entries out_dir keeps when --only or --shard left them out.
  std::string study_hash;
  std::vector<std::string> selection;
  std::set<std::string> keep;
  /// Called on the worker's thread after each run simulated and stored in
  /// the run cache: its CASE/RUN, status, and the runs simulated so far of
  /// how many. An exception it throws stops the study as an interruption
  /// does: no run is started after it, the runs stored stay in the cache,
  /// nothing is published, and RunStudy rethrows it.
  std::function<void(const std::string& run, RunStatus status, size_t done,
                     size_t total)>
      on_run_simulated;
};

/// Fills options' study_hash, selection and keep from the whole study file
/// (before --only and --shard) and the --only patterns.
void SetStudyIdentity(const StudyConfig& full,
                      const std::vector<std::string>& selection,
                      StudyOptions* options);

/// Runs every run of the study and publishes out_dir/{results.json, runs/,
/// config/, figures/, frames/, index.html, .cache/}. Each finished run is
/// kept at once in out_dir/.cache (run_cache.h), and a run found there is not
/// simulated again (unless `force`): a study interrupted at any point resumes
/// where it stopped. The rest is written into a temporary sibling folder
/// first and put in place atomically, so out_dir never holds a half-written
/// report. Returns results.json's content.
/// @throws std::invalid_argument before anything runs if out_dir exists and
///         is neither empty nor an earlier mfstudy output (publish.h).
nlohmann::json RunStudy(const StudyConfig& study, const StudyOptions& options);

/// `mfstudy run` of a whole study file: `full` narrowed to the runs `only`
/// selects (none: all) and to shard {k, n} ({0, 0}: whole), its identity set
/// from `full`, run by RunStudy. @throws ConfigError as the selection does.
nlohmann::json RunSelection(const StudyConfig& full,
                            const std::vector<std::string>& only,
                            const std::array<int, 2>& shard,
                            StudyOptions options);

/// Runs that failed, plus cases whose report could not be drawn: what makes
/// `mfstudy run` exit with 1.
int CountFailed(const nlohmann::json& results);

}  // namespace mfstudy::study
