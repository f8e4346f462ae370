#include "surfaces/surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace mfstudy::surfaces {

double CalcCapsuleDepth(const Surface& surface, const Eigen::Vector3d& a_W,
                        const Eigen::Vector3d& b_W, double radius_m,
                        double resolution_m, int max_queries) {
  const double length = (b_W - a_W).norm();
  auto depth_at = [&](double u) {
    return radius_m - surface.Project(a_W + u * (b_W - a_W)).signed_distance_m;
  };
  double best = std::max(depth_at(0), depth_at(1));
  int queries = 2;
  // depth(u) ≤ depth(mid) + |u − mid|·length: a piece whose bound cannot beat
  // the best (or 0: only depths into the material count) by more than the
  // resolution is dropped.
  std::vector<std::pair<double, double>> pieces = {{0.0, 1.0}};
  while (!pieces.empty() && queries < max_queries) {
    const auto [u0, u1] = pieces.back();
    pieces.pop_back();
    const double mid = 0.5 * (u0 + u1), half = 0.5 * (u1 - u0) * length;
    const double d = depth_at(mid);
    ++queries;
    best = std::max(best, d);
    if (d + half <= std::max(best, 0.0) + resolution_m) continue;
    pieces.push_back({u0, mid});
    pieces.push_back({mid, u1});
  }
  return best;
}

Eigen::Matrix3d Surface::CalcToolFrame(const Eigen::Vector3d& p_WQ,
                                       const Eigen::Vector3d& x_hint_W) const {
  const Eigen::Vector3d z = Project(p_WQ).n_W;
  Eigen::Vector3d x = x_hint_W - x_hint_W.dot(z) * z;
  // A hint along the normal leaves no tangent direction: fall back to another
  // axis.
  if (x.norm() < 1e-9) {
    const Eigen::Vector3d alt = std::abs(z.x()) < 0.9
                                    ? Eigen::Vector3d::UnitX()
                                    : Eigen::Vector3d::UnitY();
    x = alt - alt.dot(z) * z;
  }
  x.normalize();
  Eigen::Matrix3d S;
  S.row(0) = x.transpose();
  S.row(1) = z.cross(x).transpose();
  S.row(2) = z.transpose();
  return S;
}

Eigen::Vector3d CalcUnitVector(const Eigen::Vector3d& v) {
  const double scale = v.cwiseAbs().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale)) return Eigen::Vector3d::Zero();
  // Far from over- and underflow the plain quotient (bit for bit what it
  // always was); else scaled first.
  if (scale > 1e-100 && scale < 1e100) return v.normalized();
  return (v / scale).normalized();
}

}  // namespace mfstudy::surfaces
