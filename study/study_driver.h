#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "study/config.h"

namespace mfstudy::study {

struct StudyOptions {
  std::string out_dir;  ///< replaced atomically when the study completes
  int jobs{1};          ///< runs simulated in parallel
  bool quiet{false};    ///< no progress on stderr
};

/// Runs every run of the study and publishes out_dir/{results.json, runs/,
/// config/, figures/}. Everything is written into a temporary sibling folder
/// first and renamed into place, so an interrupted study never leaves a
/// half-written out_dir. Returns results.json's content.
nlohmann::json RunStudy(const StudyConfig& study, const StudyOptions& options);

/// The CLI (`mfstudy run ...`); the program's only catch site.
int Main(int argc, char** argv);

}  // namespace mfstudy::study
