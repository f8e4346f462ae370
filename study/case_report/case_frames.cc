#include "study/case_report/case_frames.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "model/kinematics.h"
#include "study/config/surface_config.h"
#include "study/run/reference.h"
#include "surfaces/surface.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using report::Rgb;
using report::Scene;

constexpr Rgb kLink{0.95f, 0.55f, 0.15f}, kJoint{0.25f, 0.25f, 0.28f},
    kSurface{0.72f, 0.74f, 0.78f};
constexpr Rgb kPath{0.12f, 0.35f, 0.85f}, kForce{0.85f, 0.1f, 0.1f},
    kDesired{0.1f, 0.6f, 0.2f};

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

RunSceneParts MakeRunSceneParts(const RunConfig& cfg, const RunOutcome& out) {
  const model::RobotModel& robot = cfg.robot_model();
  const bool planar = cfg.robot.task_space == model::TaskSpace::kXY;
  RunSceneParts parts;
  parts.surface = MakeSurfaceMesh(cfg, out.log.ticks.front().p_W);
  // The desired path: x_d(t) of the reference, at up to 400 instants.
  const std::shared_ptr<const surfaces::Surface> surface =
      MakeSurface(cfg.surface);
  parts.desired_path.color = kDesired;
  const size_t n = out.log.ticks.size(), stride = std::max<size_t>(1, n / 400);
  // The camera looks at the middle of everything the arm and the tool reach
  // during the run, from far enough to see all of it.
  Eigen::AlignedBox3d box(Eigen::Vector3d::Zero());
  for (size_t k = 0; k < n; k += stride) {
    const TickRecord& r = out.log.ticks[k];
    const control::TaskReference ref =
        CalcReference(cfg.reference, cfg.orientation, robot, *surface, r.t_s);
    parts.desired_path.points.push_back(model::TaskToWorld(robot, ref.x_d));
    const model::ChainPose pose = model::CalcChainPose(robot, r.q);
    for (const Eigen::Vector3d& p : pose.p_WJ) box.extend(p);
    box.extend(pose.X_WT.translation());
  }
  const Eigen::Vector3d centre = box.center();
  const double radius = std::max(0.5 * box.diagonal().norm(), 0.05);
  Scene::Camera& cam = parts.camera;
  cam.fov_deg = planar ? 38 : 34;
  const double distance =
      1.25 * radius / std::sin(0.5 * cam.fov_deg * M_PI / 180.0);
  if (planar) {
    cam.target = centre;
    cam.eye = centre + Eigen::Vector3d(0, 0, distance);
    cam.up = Eigen::Vector3d::UnitY();
  } else {
    cam.target = centre;
    cam.eye = centre + distance * Eigen::Vector3d(1.4, -1.45, 0.8).normalized();
    cam.up = Eigen::Vector3d::UnitZ();
  }
  return parts;
}

Scene MakeRunScene(const RunConfig& cfg, const RunOutcome& out, size_t tick) {
  return MakeRunScene(cfg, MakeRunSceneParts(cfg, out), out, tick);
}

Scene MakeRunScene(const RunConfig& cfg, const RunSceneParts& parts,
                   const RunOutcome& out, size_t tick) {
  const model::RobotModel& robot = cfg.robot_model();
  const bool planar = cfg.robot.task_space == model::TaskSpace::kXY;
  const TickRecord& r = out.log.ticks.at(tick);
  Scene s;
  s.camera = parts.camera;
  s.meshes.push_back(parts.surface);
  s.lines.push_back(parts.desired_path);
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
    // Built once per run: the surface's triangles, the desired path, the
    // camera.
    const RunSceneParts parts = MakeRunSceneParts(cfg, out);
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
          big.Render(MakeRunScene(cfg, parts, out, tick_at(times[k]))),
          (dir / stem).string());
      paths.push_back(std::string("frames/") + stem);
    }
    if (!cfg.report.animation) continue;
    std::vector<report::Image> anim;
    const int frames = 30;
    for (int k = 0; k < frames; ++k)
      anim.push_back(small.Render(
          MakeRunScene(cfg, parts, out, last * k / (frames - 1))));
    const std::string gif = name + "_" + cfg.run_name + ".gif";
    report::WriteGif(anim, 15, (dir / gif).string());
    paths.push_back("frames/" + gif);
  }
  return paths;
}

}  // namespace mfstudy::study
