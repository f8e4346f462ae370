#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "study/config/config.h"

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
};

/// Runs every run of the study and publishes out_dir/{results.json, runs/,
/// config/, figures/, frames/, index.html}. Everything is written into a
/// temporary sibling folder first and put in place atomically, so an
/// interrupted study never leaves a half-written out_dir. Returns
/// results.json's content.
/// @throws std::invalid_argument before anything runs if out_dir exists and
///         is neither empty nor an earlier mfstudy output (publish.h).
nlohmann::json RunStudy(const StudyConfig& study, const StudyOptions& options);

}  // namespace mfstudy::study
