#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "study/config/config.h"
#include "study/run/runner.h"

namespace mfstudy::study {

/// The figures of one case in the style of the paper's Figs. 4–7 and 9 (all
/// runs of the case together where they share axes): ‖τ‖(t), normal force vs
/// F_d, position error, and per run joint angles and speeds with their limit
/// lines; for the planar arm the tool path with arm poses. Each PNG comes with
/// its data and gnuplot script. Returns paths relative to the output folder.
/// `overlays` false: the per-run figures alone (a large sweep's few runs
/// shown in detail).
std::vector<std::string> WriteCaseFigures(
    const std::string& case_name, const std::vector<const RunConfig*>& configs,
    const std::vector<const RunOutcome*>& outcomes,
    const std::filesystem::path& figures_dir, bool overlays = true);

}  // namespace mfstudy::study
