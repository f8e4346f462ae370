#pragma once

// The runs that are not ok, grouped by what went wrong: what a study's front
// page and a large sweep's section open with.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/config/config.h"
#include "study/run/run_outcome.h"

namespace mfstudy::study {

/// The runs of a case (or of a study) that are not ok, each in one group: that
/// of its first reason in the order of kReasonKinds (a run that failed is
/// `failed` whatever else it broke), a joint position past its bound within
/// the encoders' error (ExplainLimitException's `encoder_error`) a group of
/// its own after the others. Groups in that order, empty ones left out:
/// [{kind, label, runs (how many), worst (the largest amount of the group's
/// kind over its runs, null where the kind has none), unit, names (every
/// run, "case/run")}]. `configs[i]` and `runs[i]` are one run.
nlohmann::json GroupNotOkRuns(const std::vector<const RunConfig*>& configs,
                              const std::vector<const RunResult*>& runs);

}  // namespace mfstudy::study
