#pragma once

#include <nlohmann/json.hpp>

#include "study/config.h"
#include "study/identify.h"
#include "study/runner.h"

namespace mfstudy::study {

/// The contact log of a run, for `FitContactLaw`: depth, the force sensor's
/// normal reading, depth rate and time of every tick.
ContactLog MakeContactLog(const RunOutcome& outcome, const std::string& source);

/// Runs a case's `experiment` on its first run's config (docs/identify.md):
///  `identify_then_control`: the controller's k̂_f set to factor·k_f for each
///    factor, k_f identified from that run's log, the run repeated with the
///    identified value; force RMS error and settling time before and after,
///    against the run with the true k_f.
///  `identification_accuracy`: for each force-noise level and excitation
///    (constant or sinusoidal F_d), `trials` seeded runs identified one by one:
///    bias and spread of k̂ and the coverage of its ±2σ interval.
/// @throws ConfigError for an unknown experiment or bad keys.
nlohmann::json RunExperiment(const RunConfig& base, const nlohmann::json& spec);

/// Checks an `experiment` block at load time; `where` is the key path of its
/// case. @throws ConfigError naming the file, the key, the value and the rule.
void ValidateExperiment(const nlohmann::json& spec, const std::string& file,
                        const std::string& where);

}  // namespace mfstudy::study
