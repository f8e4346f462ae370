#pragma once

#include <optional>
#include <string_view>

namespace mfstudy::study {

/// How a run ended (docs/outputs.md):
///   kOk:       every tick solved, the tool touched the surface, did not start
///              inside it, never lost contact after touching it, and kept
///              every joint bound;
///   kDegraded: the run went to its end but one of those did not hold; the
///              run's `reasons` name each (solves counted in results.json's
///              `solver.status_counts`);
///   kFailed:   the run could not start or the simulation could not go on (the
///              log ends there); also the state of a run not simulated yet.
enum class RunStatus { kOk, kDegraded, kFailed };

std::string_view ToString(RunStatus status);

/// The status ToString names, or nullopt.
std::optional<RunStatus> ParseRunStatus(std::string_view name);

}  // namespace mfstudy::study
