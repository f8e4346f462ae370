#include "study/case_report/case_frames.h"

#include <cmath>
#include <cstdio>

#include "model/kinematics.h"
#include "study/config/surface_config.h"
#include "surfaces/surface.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using report::Rgb;
using report::Scene;

constexpr Rgb kLink{0.95f, 0.55f, 0.15f}, kJoint{0.25f, 0.25f, 0.28f},
    kSurface{0.72f, 0.74f, 0.78f};
constexpr Rgb kPath{0.12f, 0.35f, 0.85f}, kForce{0.85f, 0.1f, 0.1f};

Scene::Mesh MakeSurfaceMesh(const RunConfig& cfg, const Eigen::Vector3d& p0) {
  const surfaces::DisplayMesh d =
      MakeSurface(cfg.surface)
          ->MakeDisplayMesh(p0, cfg.robot.task_space == model::TaskSpace::kXY);
  Scene::Mesh m;
  m.vertices = d.mesh.vertices;
  m.normals = d.normals;
  m.faces = d.mesh.faces;
  m.color = kSurface;
  return m;
}

}  // namespace

Scene MakeRunScene(const RunConfig& cfg, const RunOutcome& out, size_t tick) {
  return MakeRunScene(cfg, MakeSurfaceMesh(cfg, out.log.ticks.front().p_W), out,
                      tick);
}

Scene MakeRunScene(const RunConfig& cfg, const Scene::Mesh& surface,
                   const RunOutcome& out, size_t tick) {
  const model::RobotModel& robot = cfg.robot_model();
  const bool planar = cfg.robot.task_space == model::TaskSpace::kXY;
  const TickRecord& r = out.log.ticks.at(tick);
  Scene s;
  if (planar) {
    s.camera = {Eigen::Vector3d(0.17, 0.12, 0.95),
                Eigen::Vector3d(0.17, 0.12, 0), Eigen::Vector3d::UnitY(), 38};
  } else {
    s.camera = {Eigen::Vector3d(1.75, -1.55, 1.15),
                Eigen::Vector3d(0.35, -0.1, 0.35), Eigen::Vector3d::UnitZ(),
                34};
  }
  s.meshes.push_back(surface);
  const model::ChainPose pose = model::CalcChainPose(robot, r.q);
  // From the robot's root (the world origin) through every joint to the tool.
  std::vector<Eigen::Vector3d> points = {Eigen::Vector3d::Zero()};
  points.insert(points.end(), pose.p_WJ.begin(), pose.p_WJ.end());
  points.push_back(pose.X_WT.translation());
  const double radius = planar ? 0.006 : 0.035;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    if ((points[i + 1] - points[i]).norm() > 1e-9)
      s.capsules.push_back({points[i], points[i + 1], radius, kLink});
  }
  for (const Eigen::Vector3d& p : pose.p_WJ)
    s.spheres.push_back({p, 1.35 * radius, kJoint});
  Scene::Polyline path;
  path.color = kPath;
  for (size_t k = 0; k <= tick; k += std::max<size_t>(1, tick / 400 + 1))
    path.points.push_back(out.log.ticks[k].p_W);
  path.points.push_back(r.p_W);
  s.lines.push_back(path);
  // The force of the tool on the surface (−f on the tool), 5 mm/N planar, 20
  // mm/N iiwa, drawn outside the material with its head at the tool: an arrow
  // from the tool into the surface would be hidden by it.
  const double scale = planar ? 0.005 : 0.02;
  s.arrows.push_back({r.p_W + scale * r.f_W, -scale * r.f_W,
                      planar ? 0.0025 : 0.006, kForce});
  return s;
}

std::vector<std::string> WriteCaseFrames(
    const std::string& name, const std::vector<const RunConfig*>& cfgs,
    const std::vector<const RunOutcome*>& outs, const fs::path& dir) {
  std::vector<std::string> paths;
  report::OsMesaRenderer big(800, 600), small(400, 300);
  for (size_t i = 0; i < cfgs.size(); ++i) {
    const RunConfig& cfg = *cfgs[i];
    const RunOutcome& out = *outs[i];
    if (out.log.ticks.empty()) continue;
    const size_t last = out.log.ticks.size() - 1;
    // Built once per run: the surface's triangles.
    const Scene::Mesh surface = MakeSurfaceMesh(cfg, out.log.ticks.front().p_W);
    auto tick_at = [&](double t) {
      return std::min(
          last, static_cast<size_t>(std::lround(t * cfg.control_rate_hz)));
    };
    std::vector<double> times;
    if (cfg.frame_times_s) {
      times = *cfg.frame_times_s;
    } else {
      for (int k = 0; k < 6; ++k)
        times.push_back(out.log.ticks[last].t_s * k / 5);
    }
    for (size_t k = 0; k < times.size(); ++k) {
      char stem[256];
      std::snprintf(stem, sizeof stem, "%s_%s_%zu_t%.1fs.png", name.c_str(),
                    cfg.run_name.c_str(), k, times[k]);
      report::WritePng(
          big.Render(MakeRunScene(cfg, surface, out, tick_at(times[k]))),
          (dir / stem).string());
      paths.push_back(std::string("frames/") + stem);
    }
    if (!cfg.report.animation) continue;
    std::vector<report::Image> anim;
    const int frames = 30;
    for (int k = 0; k < frames; ++k)
      anim.push_back(small.Render(
          MakeRunScene(cfg, surface, out, last * k / (frames - 1))));
    const std::string gif = name + "_" + cfg.run_name + ".gif";
    report::WriteGif(anim, 15, (dir / gif).string());
    paths.push_back("frames/" + gif);
  }
  return paths;
}

}  // namespace mfstudy::study
