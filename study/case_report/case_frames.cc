#include "study/case_report/case_frames.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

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
    kSurface{0.5f, 0.56f, 0.64f}, kText{0.1f, 0.1f, 0.12f};
constexpr Rgb kPath{0.12f, 0.35f, 0.85f}, kForce{0.85f, 0.1f, 0.1f},
    kDesired{0.1f, 0.6f, 0.2f};

Scene::Mesh MakeSurfaceMesh(const surfaces::Surface& surface, bool planar,
                            const Eigen::AlignedBox3d& region_W) {
  const surfaces::DisplayMesh d = surface.MakeDisplayMesh(region_W, planar);
  Scene::Mesh m;
  m.vertices = d.mesh.vertices;
  m.normals = d.normals;
  m.faces = d.mesh.faces;
  m.color = kSurface;
  return m;
}

// Both frame sizes (800 × 600 stills, 400 × 300 animation) are 4:3.
constexpr double kAspect = 4.0 / 3.0;

// Aims `cam` along −`from` (unit, target to eye) at the middle of `points`
// and backs it off until every point projects inside the central 90 % of the
// width and 80 % of the height (the title above, the triad and key below).
void FitCamera(const std::vector<Eigen::Vector3d>& points,
               const Eigen::Vector3d& from, Scene::Camera& cam) {
  const Eigen::Vector3d forward = -from,
                        right = forward.cross(cam.up).normalized(),
                        up = right.cross(forward);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  const Eigen::Vector3d c = box.center();
  Eigen::AlignedBox2d flat;
  for (const Eigen::Vector3d& p : points)
    flat.extend(Eigen::Vector2d((p - c).dot(right), (p - c).dot(up)));
  const Eigen::Vector2d mid = flat.center();
  const double tan_v = std::tan(0.5 * cam.fov_deg * M_PI / 180.0);
  const double half_w = 0.9 * kAspect * tan_v, half_h = 0.8 * tan_v;
  // A point at depth c_p towards the camera and lateral offset (a, b) from
  // the axis is in view iff |a| ≤ half_w (D − c_p) and |b| ≤ half_h (D − c_p).
  double distance = 0.05;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - c;
    const double a = d.dot(right) - mid.x(), b = d.dot(up) - mid.y();
    distance = std::max(distance, d.dot(from) + std::max(std::abs(a) / half_w,
                                                         std::abs(b) / half_h));
  }
  cam.target = c + mid.x() * right + mid.y() * up;
  cam.eye = cam.target + distance * from;
}

}  // namespace

RunSceneParts MakeRunSceneParts(const RunConfig& cfg, const RunOutcome& out) {
  const model::RobotModel& robot = cfg.robot_model();
  const bool planar = cfg.robot.task_space == model::TaskSpace::kXY;
  RunSceneParts parts;
  // The desired path: x_d(t) of the reference, at up to 400 instants.
  const std::shared_ptr<const surfaces::Surface> surface =
      MakeSurface(cfg.surface);
  parts.desired_path.color = kDesired;
  parts.desired_path.width_px = 3.5;  // seen around the tool's path on it
  const size_t n = out.log.ticks.size(), stride = std::max<size_t>(1, n / 400);
  std::vector<Eigen::Vector3d> seen = {Eigen::Vector3d::Zero()};
  for (size_t k = 0; k < n; k += stride) {
    const TickRecord& r = out.log.ticks[k];
    const control::TaskReference ref =
        CalcReference(cfg.reference, cfg.orientation, robot, *surface, r.t_s);
    parts.desired_path.points.push_back(model::TaskToWorld(robot, ref.x_d));
    const model::ChainPose pose = model::CalcChainPose(robot, r.q);
    seen.insert(seen.end(), pose.p_WJ.begin(), pose.p_WJ.end());
    seen.push_back(pose.X_WT.translation());
  }
  seen.insert(seen.end(), parts.desired_path.points.begin(),
              parts.desired_path.points.end());
  // The surface as drawn, whole, unless it is far larger than the arm's
  // motion (more than 4 times its box's diagonal): then only its vertices in
  // that box grown by its diagonal, so a big mesh is cut off rather than the
  // arm shrunk to a dot.
  Eigen::AlignedBox3d reach, drawn;
  for (const Eigen::Vector3d& p : seen) reach.extend(p);
  parts.surface = MakeSurfaceMesh(*surface, planar, reach);
  for (const Eigen::Vector3d& v : parts.surface.vertices) drawn.extend(v);
  const double size = std::max(reach.diagonal().norm(), 0.1);
  const bool whole = drawn.isEmpty() || drawn.diagonal().norm() <= 4 * size;
  reach.extend(reach.min() - Eigen::Vector3d::Constant(size));
  reach.extend(reach.max() + Eigen::Vector3d::Constant(size));
  for (const Eigen::Vector3d& v : parts.surface.vertices)
    if (whole || reach.contains(v)) seen.push_back(v);
  Scene::Camera& cam = parts.camera;
  cam.fov_deg = planar ? 38 : 34;
  cam.up = planar ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  FitCamera(seen,
            planar ? Eigen::Vector3d::UnitZ()
                   : Eigen::Vector3d(1.4, -1.45, 0.8).normalized(),
            cam);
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
  s.arrows.push_back(
      {r.p_W + scale * r.f_W, -scale * r.f_W, planar ? 0.0025 : 0.006, kForce});
  // What the frame shows, in words: run and time top left, the force's
  // size at the arrow's tail, a key for the colours and the arrow's scale.
  auto put = [&s](std::string text, Eigen::Vector2d corner, Rgb color,
                  double size) {
    Scene::Text t;
    t.text = std::move(text);
    t.corner = corner;
    t.color = color;
    t.size = size;
    s.texts.push_back(std::move(t));
  };
  char line[160];
  put(cfg.case_name + " / " + cfg.run_name, {0.012, 0.012}, kText, 0.036);
  std::snprintf(line, sizeof line, "t = %.2f s", r.t_s);
  put(line, {0.012, 0.065}, kText, 0.036);
  const double force_N = r.f_W.norm();
  if (force_N >= 0.05) {
    std::snprintf(line, sizeof line, "%.1f N", force_N);
    put(line, {0, 0}, kForce, 0.033);
    s.texts.back().anchor_W = r.p_W + scale * r.f_W;  // the tail
    s.texts.back().away_from_W = r.p_W;               // the head
  }
  std::snprintf(line, sizeof line, "force on the surface, %.0f mm per N",
                1e3 * scale);
  put(line, {-0.012, -0.012}, kForce, 0.03);
  put("tool path", {-0.012, -0.058}, kPath, 0.03);
  put("desired path", {-0.012, -0.104}, kDesired, 0.03);
  s.axes_triad = true;
  return s;
}

std::vector<Still> CalcStills(const RunConfig& cfg, const RunOutcome& out) {
  std::vector<Still> stills;
  if (out.log.ticks.empty()) return stills;
  const size_t last = out.log.ticks.size() - 1;
  std::vector<double> times;
  if (cfg.frame_times_s) {
    times = *cfg.frame_times_s;
  } else {
    for (int k = 0; k < 6; ++k)
      times.push_back(out.log.ticks[last].t_s * k / 5);
  }
  for (double t : times)
    stills.push_back({t, std::min(last, static_cast<size_t>(std::lround(
                                            t * cfg.control_rate_hz)))});
  return stills;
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
    const std::vector<Still> stills = CalcStills(cfg, out);
    for (size_t k = 0; k < stills.size(); ++k) {
      char stem[256];
      std::snprintf(stem, sizeof stem, "%s_%s_%zu_t%.1fs.png", name.c_str(),
                    cfg.run_name.c_str(), k, stills[k].t_s);
      report::WritePng(
          big.Render(MakeRunScene(cfg, parts, out, stills[k].tick)),
          (dir / stem).string());
      paths.push_back(std::string("frames/") + stem);
    }
    if (!cfg.report.animation) continue;
    std::vector<report::Image> anim;
    const int frames = 30;
    for (int k = 0; k < frames; ++k)
      anim.push_back(
          small.Render(MakeRunScene(cfg, parts, out, last * k / (frames - 1))));
    const std::string gif = name + "_" + cfg.run_name + ".gif";
    report::WriteGif(anim, 15, (dir / gif).string());
    paths.push_back("frames/" + gif);
  }
  return paths;
}

}  // namespace mfstudy::study
