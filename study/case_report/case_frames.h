#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "model/robot_model.h"
#include "report/osmesa_renderer.h"
#include "study/config/config.h"
#include "study/run/runner.h"

namespace mfstudy::study {

/// What every frame of a run shares, built once per run: the surface's
/// triangles, the desired tool path over the whole run, and a camera that
/// frames the arm over the whole run.
struct RunSceneParts {
  report::Scene::Mesh surface;
  report::Scene::Polyline desired_path;
  report::Scene::Camera camera;
};
RunSceneParts MakeRunSceneParts(const RunConfig& config,
                                const RunOutcome& outcome);

/// The arm on its surface at one tick: links and joints, the surface, the
/// desired path, the tool path so far and the force the tool applies
/// (Figs. 8 and 10 style).
report::Scene MakeRunScene(const RunConfig& config, const RunOutcome& outcome,
                           size_t tick);

/// The same with the run's shared parts already built.
report::Scene MakeRunScene(const RunConfig& config, const RunSceneParts& parts,
                           const RunOutcome& outcome, size_t tick);

/// A still of a run: the instant asked for and the tick nearest it.
struct Still {
  double t_s;
  size_t tick;
};
/// The stills a run's frames show: the case's `frames_s`, or six instants
/// spread over the run.
std::vector<Still> CalcStills(const RunConfig& config,
                              const RunOutcome& outcome);

/// 3-D frames of each run of a case at the case's `frames_s` (or six instants
/// spread over the run), frames/<case>_<run>_<i>.png, and an animated GIF per
/// run, frames/<case>_<run>.gif. Returns paths relative to the output folder.
std::vector<std::string> WriteCaseFrames(
    const std::string& case_name, const std::vector<const RunConfig*>& configs,
    const std::vector<const RunOutcome*>& outcomes,
    const std::filesystem::path& frames_dir);

}  // namespace mfstudy::study
