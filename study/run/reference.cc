#include "study/run/reference.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "model/kinematics.h"

namespace mfstudy::study {
namespace {

// The polyline through the waypoints at arc length s (clamped to its ends).
Eigen::VectorXd WalkPolyline(const std::vector<Eigen::VectorXd>& pts,
                             double s) {
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double len = (pts[i + 1] - pts[i]).norm();
    if (s <= len || i + 2 == pts.size()) {
      const double u = len > 0 ? std::clamp(s / len, 0.0, 1.0) : 0.0;
      return pts[i] + u * (pts[i + 1] - pts[i]);
    }
    s -= len;
  }
  return pts.back();
}

// The path point at time t projected onto the surface, with the normal there.
std::pair<Eigen::VectorXd, Eigen::Vector3d> CalcSurfacePathPoint(
    const ReferenceConfig& ref, const model::RobotModel& robot,
    const surfaces::Surface& surface, double t) {
  const double s = ref.speed_m_per_s * std::max(0.0, t - ref.start_s);
  const Eigen::Vector3d p =
      model::TaskToWorld(robot, WalkPolyline(ref.waypoints, s));
  const surfaces::SurfaceProjection proj = surface.Project(p);
  return {model::WorldToTask(robot, proj.p_WC), proj.n_W};
}

// The finite-difference step of a surface path's rates [s]: the projected path
// has no closed form on a mesh.
constexpr double kPathRateStep_s = 5e-4;

control::TaskReference CalcSurfacePath(const ReferenceConfig& ref,
                                       const model::RobotModel& robot,
                                       const surfaces::Surface& surface,
                                       double t) {
  const double h = kPathRateStep_s;
  const auto [x, n] = CalcSurfacePathPoint(ref, robot, surface, t);
  const auto [xp, np] = CalcSurfacePathPoint(ref, robot, surface, t + h);
  const auto [xm, nm] =
      CalcSurfacePathPoint(ref, robot, surface, std::max(0.0, t - h));
  const double span = t + h - std::max(0.0, t - h);
  control::TaskReference r;
  r.x_d = x;
  r.xdot_d = (xp - xm) / span;
  r.F_d = -ref.force_N * model::WorldToTask(robot, n);
  r.Fdot_d = -ref.force_N *
             model::WorldToTask(robot, Eigen::Vector3d((np - nm) / span));
  r.z_d = -n;
  return r;
}

// The tool's force on the surface when it presses with force_N along the
// inward normal at the point of the surface closest to x (task components;
// + 0.0 turns the −0 of a zero component into 0).
Eigen::VectorXd CalcPressingForce(double force_N,
                                  const model::RobotModel& robot,
                                  const surfaces::Surface& surface,
                                  const Eigen::VectorXd& x) {
  const Eigen::Vector3d n = surface.Project(model::TaskToWorld(robot, x)).n_W;
  return (-force_N * model::WorldToTask(robot, n)).array() + 0.0;
}

control::TaskReference CalcFixedPoint(const ReferenceConfig& ref,
                                      const model::RobotModel& robot,
                                      const surfaces::Surface& surface,
                                      double t) {
  const Eigen::Index m = ref.x_d.size();
  const double a = ref.force_amplitude, w = ref.force_omega_rad_per_s;
  const Eigen::VectorXd F =
      CalcPressingForce(ref.force_N, robot, surface, ref.x_d);
  control::TaskReference r;
  r.x_d = ref.x_d;
  r.xdot_d = Eigen::VectorXd::Zero(m);
  r.F_d = F * (1 + a * std::sin(w * t));
  r.Fdot_d = F * (a * w * std::cos(w * t));
  return r;
}

Eigen::VectorXd CalcTrajectoryPoint(const ReferenceConfig& ref, double t) {
  const double w = ref.omega_rad_per_s;
  return ref.center + ref.cos_amplitude * std::cos(w * t) +
         ref.sin_amplitude * std::sin(w * t);
}

// The normal is the surface's at x_d(t): its rate by the surface path's
// finite difference (0 on a plane).
control::TaskReference CalcTrajectory(const ReferenceConfig& ref,
                                      const model::RobotModel& robot,
                                      const surfaces::Surface& surface,
                                      double t) {
  const double w = ref.omega_rad_per_s, h = kPathRateStep_s;
  control::TaskReference r;
  r.x_d = CalcTrajectoryPoint(ref, t);
  r.xdot_d = w * (-ref.cos_amplitude * std::sin(w * t) +
                  ref.sin_amplitude * std::cos(w * t));
  r.F_d = CalcPressingForce(ref.force_N, robot, surface, r.x_d);
  const double t_minus = std::max(0.0, t - h);
  r.Fdot_d = (CalcPressingForce(ref.force_N, robot, surface,
                                CalcTrajectoryPoint(ref, t + h)) -
              CalcPressingForce(ref.force_N, robot, surface,
                                CalcTrajectoryPoint(ref, t_minus))) /
             (t + h - t_minus);
  // The force's own oscillation, 1 + a sin(ω_F t), on top of the path's.
  const double a = ref.force_amplitude, w_f = ref.force_omega_rad_per_s;
  const double g = 1 + a * std::sin(w_f * t),
               g_dot = a * w_f * std::cos(w_f * t);
  r.Fdot_d = r.Fdot_d * g + r.F_d * g_dot;
  r.F_d *= g;
  return r;
}

control::TaskReference CalcArc(const ReferenceConfig& ref, double t) {
  const double T = ref.move_s, u = std::min(t, T);
  const double dphi = ref.phi_end_rad - ref.phi_start_rad;
  const double phi =
      ref.phi_start_rad + dphi * 0.5 * (1 - std::cos(M_PI * u / T));
  const double phidot =
      t < T ? dphi * 0.5 * M_PI / T * std::sin(M_PI * u / T) : 0.0;
  const Eigen::Index m = ref.center.size();
  Eigen::VectorXd radial = Eigen::VectorXd::Zero(m),
                  tangent = Eigen::VectorXd::Zero(m);
  radial.head(2) << std::cos(phi), std::sin(phi);
  tangent.head(2) << -std::sin(phi), std::cos(phi);
  control::TaskReference r;
  r.x_d = ref.center + ref.radius_m * radial;
  r.xdot_d = ref.radius_m * phidot * tangent;
  r.F_d = -ref.force_N * radial;
  r.Fdot_d = -ref.force_N * phidot * tangent;
  return r;
}

}  // namespace

control::TaskReference CalcReference(const ReferenceConfig& ref,
                                     const OrientationConfig& orientation,
                                     const model::RobotModel& robot,
                                     const surfaces::Surface& surface,
                                     double t) {
  control::TaskReference r;
  switch (ref.type) {
    case ReferenceType::kSurfacePath:
      return CalcSurfacePath(ref, robot, surface, t);
    case ReferenceType::kFixedPoint:
      r = CalcFixedPoint(ref, robot, surface, t);
      break;
    case ReferenceType::kTrajectory:
      r = CalcTrajectory(ref, robot, surface, t);
      break;
    case ReferenceType::kArc:
      r = CalcArc(ref, t);
      break;
  }
  r.z_d = orientation.z_d;
  return r;
}

}  // namespace mfstudy::study
