// The plane, answered with CGAL's kernel (CGAL types stay in this file).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <stdexcept>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

K::Point_3 ToCgal(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d ToEigen(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

class PlaneSurface final : public Surface {
 public:
  explicit PlaneSurface(const PlaneSpec& spec) {
    const Eigen::Vector3d n = spec.normal_W;
    if (!n.allFinite() || n.norm() < 1e-12) {
      throw std::invalid_argument(
          "surface.normal must be a finite non-zero vector");
    }
    if (!spec.point_W.allFinite())
      throw std::invalid_argument("surface.point must be finite");
    const Eigen::Vector3d u = n.normalized();
    plane_ = K::Plane_3(ToCgal(spec.point_W), K::Vector_3(u.x(), u.y(), u.z()));
    n_W_ = u;
  }

  SurfaceProjection Project(const Eigen::Vector3d& p_WQ) const override {
    const K::Point_3 q = ToCgal(p_WQ);
    SurfaceProjection out;
    out.p_WC = ToEigen(plane_.projection(q));
    out.n_W = n_W_;
    const double d = std::sqrt(CGAL::squared_distance(plane_, q));
    out.signed_distance_m =
        plane_.oriented_side(q) == CGAL::ON_NEGATIVE_SIDE ? -d : d;
    return out;
  }

  double FindCurvature(const Eigen::Vector3d&) const override { return 0.0; }
  std::string kind() const override { return "plane"; }

 private:
  K::Plane_3 plane_;
  Eigen::Vector3d n_W_;
};

}  // namespace

std::unique_ptr<Surface> MakePlaneSurface(const PlaneSpec& spec) {
  return std::make_unique<PlaneSurface>(spec);
}

}  // namespace mfstudy::surfaces
