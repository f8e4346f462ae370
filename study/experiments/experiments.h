#pragma once

#include <nlohmann/json.hpp>

#include "study/config/config.h"
#include "study/config/experiment_spec.h"
#include "study/identify/identify.h"
#include "study/run/runner.h"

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
nlohmann::json RunExperiment(const RunConfig& base, const ExperimentSpec& spec);

}  // namespace mfstudy::study
