#include "study/case_frames.h"

#include <cmath>
#include <cstdio>

#include "model/kinematics.h"
#include "surfaces/surface.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using report::Rgb;
using report::Scene;

constexpr Rgb kLink{0.95f, 0.55f, 0.15f}, kJoint{0.25f, 0.25f, 0.28f},
    kSurface{0.72f, 0.74f, 0.78f};
constexpr Rgb kPath{0.12f, 0.35f, 0.85f}, kForce{0.85f, 0.1f, 0.1f};

// A flat region as two triangles: corner c, edges u and v, normal n.
Scene::Mesh Quad(const Eigen::Vector3d& c, const Eigen::Vector3d& u,
                 const Eigen::Vector3d& v) {
  Scene::Mesh m;
  m.vertices = {c, c + u, c + u + v, c + v};
  const Eigen::Vector3d n = u.cross(v).normalized();
  m.normals = {n, n, n, n};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  m.color = kSurface;
  return m;
}

Scene::Mesh SurfaceMesh(const RunConfig& cfg, const Eigen::Vector3d& p0) {
  const bool planar = cfg.robot.task_space == model::TaskSpace::kXY;
  if (cfg.surface.type == "mesh") {
    const surfaces::TriangleMesh tm =
        surfaces::LoadTriangleMesh(cfg.surface.mesh_path);
    Scene::Mesh m;
    m.vertices = tm.vertices;
    m.normals = surfaces::CalcVertexNormals(tm);
    m.faces = tm.faces;
    m.color = kSurface;
    return m;
  }
  if (cfg.surface.type == "cylinder") {
    // The material's cross-section in the plane of motion (a disc below z = 0).
    Scene::Mesh m;
    const Eigen::Vector3d c = cfg.surface.cylinder.center_W;
    const double r = cfg.surface.cylinder.radius_m;
    m.vertices.push_back(Eigen::Vector3d(c.x(), c.y(), -0.01));
    for (int i = 0; i <= 90; ++i) {
      const double a = 2 * M_PI * i / 90;
      m.vertices.push_back(Eigen::Vector3d(c.x() + r * std::cos(a),
                                           c.y() + r * std::sin(a), -0.01));
    }
    m.normals.assign(m.vertices.size(), Eigen::Vector3d::UnitZ());
    for (int i = 1; i <= 90; ++i) m.faces.push_back({0, i, i + 1});
    m.color = kSurface;
    return m;
  }
  const Eigen::Vector3d n = cfg.surface.plane.normal_W.normalized();
  const Eigen::Vector3d c = cfg.surface.plane.point_W;
  if (planar) {
    // The material below the line in the plane of motion: a strip 5 cm deep.
    const Eigen::Vector3d t(-n.y(), n.x(), 0);
    const Eigen::Vector3d corner =
        c - 0.5 * t - 0.05 * n + Eigen::Vector3d(0, 0, -0.01);
    return Quad(corner, 1.0 * t, 0.05 * n);
  }
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  const Eigen::Vector3d foot = p0 - (p0 - c).dot(n) * n;
  return Quad(foot - 0.4 * u - 0.4 * v, 0.8 * u, 0.8 * v);
}

}  // namespace

Scene MakeRunScene(const RunConfig& cfg, const RunOutcome& out, size_t tick) {
  const model::RobotModel robot = model::RobotModel::LoadUrdf(
      cfg.robot.urdf_path, cfg.robot.tool_link, cfg.robot.task_space);
  return MakeRunScene(cfg, robot, SurfaceMesh(cfg, out.log.ticks.front().p_W),
                      out, tick);
}

Scene MakeRunScene(const RunConfig& cfg, const model::RobotModel& robot,
                   const Scene::Mesh& surface, const RunOutcome& out,
                   size_t tick) {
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
  // mm/N iiwa.
  const double scale = planar ? 0.005 : 0.02;
  s.arrows.push_back({r.p_W, -scale * r.f_W, planar ? 0.0025 : 0.006, kForce});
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
    // Built once per run: the URDF and the surface (a mesh file is read once).
    const model::RobotModel robot = model::RobotModel::LoadUrdf(
        cfg.robot.urdf_path, cfg.robot.tool_link, cfg.robot.task_space);
    const Scene::Mesh surface = SurfaceMesh(cfg, out.log.ticks.front().p_W);
    auto tick_at = [&](double t) {
      return std::min(
          last, static_cast<size_t>(std::lround(t * cfg.control_rate_hz)));
    };
    std::vector<double> times = cfg.frame_times_s;
    if (times.empty())
      for (int k = 0; k < 6; ++k)
        times.push_back(out.log.ticks[last].t_s * k / 5);
    for (size_t k = 0; k < times.size(); ++k) {
      char stem[256];
      std::snprintf(stem, sizeof stem, "%s_%s_%zu_t%.1fs.png", name.c_str(),
                    cfg.run_name.c_str(), k, times[k]);
      report::WritePng(
          big.Render(MakeRunScene(cfg, robot, surface, out, tick_at(times[k]))),
          (dir / stem).string());
      paths.push_back(std::string("frames/") + stem);
    }
    std::vector<report::Image> anim;
    const int frames = 30;
    for (int k = 0; k < frames; ++k)
      anim.push_back(small.Render(
          MakeRunScene(cfg, robot, surface, out, last * k / (frames - 1))));
    const std::string gif = name + "_" + cfg.run_name + ".gif";
    report::WriteGif(anim, 15, (dir / gif).string());
    paths.push_back("frames/" + gif);
  }
  return paths;
}

}  // namespace mfstudy::study
