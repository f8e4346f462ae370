// The plane, answered with CGAL's kernel (CGAL types stay in this file).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>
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
    const Eigen::Vector3d u = CalcUnitVector(spec.normal_W);
    if (u.isZero()) {
      throw std::invalid_argument(
          "surface.normal must be a finite non-zero vector");
    }
    if (!spec.point_W.allFinite())
      throw std::invalid_argument("surface.point must be finite");
    plane_ = K::Plane_3(ToCgal(spec.point_W), K::Vector_3(u.x(), u.y(), u.z()));
    n_W_ = u;
    point_W_ = spec.point_W;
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

  DisplayMesh MakeDisplayMesh(const Eigen::AlignedBox3d& region_W,
                              bool planar) const override {
    const Eigen::Vector3d c = point_W_;
    // The region's corners in the plane's coordinates about its point,
    // bounded, then grown by 15 % of their spread and 2 cm on every side.
    const Eigen::Vector3d t(-n_W_.y(), n_W_.x(), 0);
    const Eigen::Vector3d u = planar ? t.normalized() : n_W_.unitOrthogonal(),
                          v = n_W_.cross(u);
    Eigen::AlignedBox2d footprint;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d d =
          region_W.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)) - c;
      footprint.extend(Eigen::Vector2d(d.dot(u), d.dot(v)));
    }
    const Eigen::Vector2d grow = (0.15 * footprint.sizes()).array() + 0.02;
    const Eigen::Vector2d lo = footprint.min() - grow,
                          hi = footprint.max() + grow;
    if (planar) {
      // The material below the line in the plane of motion: a strip 5 cm
      // deep, just under the arm's plane.
      const Eigen::Vector3d corner =
          c + lo.x() * u - 0.05 * n_W_ + Eigen::Vector3d(0, 0, -0.01);
      return Quad(corner, (hi.x() - lo.x()) * u, 0.05 * n_W_);
    }
    return Quad(c + lo.x() * u + lo.y() * v, (hi.x() - lo.x()) * u,
                (hi.y() - lo.y()) * v);
  }

  std::optional<SurfacePrimitive> GetPrimitive() const override {
    return SurfacePrimitive{SurfacePrimitive::Kind::kPlane, point_W_, n_W_,
                            0.0};
  }

  std::vector<Eigen::Vector3d> MakePlanarTrace() const override {
    const Eigen::Vector3d t(-n_W_.y(), n_W_.x(), 0);
    return {point_W_ - 0.5 * t, point_W_ + 0.5 * t};
  }

 private:
  // A flat region as two triangles: corner c, edges u and v.
  static DisplayMesh Quad(const Eigen::Vector3d& c, const Eigen::Vector3d& u,
                          const Eigen::Vector3d& v) {
    DisplayMesh m;
    m.mesh.vertices = {c, c + u, c + u + v, c + v};
    m.mesh.faces = {{0, 1, 2}, {0, 2, 3}};
    m.normals.assign(4, u.cross(v).normalized());
    return m;
  }

  K::Plane_3 plane_;
  Eigen::Vector3d n_W_, point_W_;
};

}  // namespace

std::unique_ptr<Surface> MakePlaneSurface(const PlaneSpec& spec) {
  return std::make_unique<PlaneSurface>(spec);
}

}  // namespace mfstudy::surfaces
