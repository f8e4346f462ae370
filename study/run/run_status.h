#pragma once

#include <string_view>

namespace mfstudy::study {

/// How a run ended (docs/outputs.md):
///   kOk:       every tick solved (`converged`);
///   kDegraded: some ticks had a non-converged, infeasible or non-finite solve,
///              counted in results.json's `solver.status_counts`;
///   kFailed:   the run could not start or the simulation could not go on (the
///              log ends there); also the state of a run not simulated yet.
enum class RunStatus { kOk, kDegraded, kFailed };

std::string_view ToString(RunStatus status);

}  // namespace mfstudy::study
