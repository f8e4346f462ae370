// The circular cylinder, in closed form.
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {
namespace {

class CylinderSurface final : public Surface {
 public:
  explicit CylinderSurface(const CylinderSpec& spec)
      : c_(spec.center_W), a_(CalcUnitVector(spec.axis_W)), r_(spec.radius_m) {
    if (a_.isZero())
      throw std::invalid_argument(
          "surface.axis must be a finite non-zero vector");
    if (!(spec.radius_m > 0) || !std::isfinite(spec.radius_m))
      throw std::invalid_argument("surface.radius_m must be > 0");
  }

  SurfaceProjection Project(const Eigen::Vector3d& p_WQ) const override {
    const Eigen::Vector3d d = p_WQ - c_;
    const Eigen::Vector3d axial = d.dot(a_) * a_;
    Eigen::Vector3d radial = d - axial;
    const double rho = radial.norm();
    // On the axis every direction is closest: pick one perpendicular to it.
    const Eigen::Vector3d n =
        rho > 1e-15 ? Eigen::Vector3d(radial / rho) : a_.unitOrthogonal();
    SurfaceProjection out;
    out.n_W = n;
    out.p_WC = c_ + axial + r_ * n;
    out.signed_distance_m = rho - r_;
    return out;
  }

  // The material's cross-section in the plane of motion (a disc below z = 0).
  DisplayMesh MakeDisplayMesh(const Eigen::AlignedBox3d&, bool) const override {
    DisplayMesh m;
    m.mesh.vertices.push_back(Eigen::Vector3d(c_.x(), c_.y(), -0.01));
    for (int i = 0; i <= kSegments; ++i) {
      const double a = 2 * M_PI * i / kSegments;
      m.mesh.vertices.push_back(Eigen::Vector3d(
          c_.x() + r_ * std::cos(a), c_.y() + r_ * std::sin(a), -0.01));
    }
    m.normals.assign(m.mesh.vertices.size(), Eigen::Vector3d::UnitZ());
    for (int i = 1; i <= kSegments; ++i) m.mesh.faces.push_back({0, i, i + 1});
    return m;
  }

  std::optional<SurfacePrimitive> GetPrimitive() const override {
    return SurfacePrimitive{SurfacePrimitive::Kind::kCylinder, c_, a_, r_};
  }

  std::vector<Eigen::Vector3d> MakePlanarTrace() const override {
    std::vector<Eigen::Vector3d> trace;
    for (int i = 0; i <= kSegments; ++i) {
      const double a = 2 * M_PI * i / kSegments;
      trace.emplace_back(c_.x() + r_ * std::cos(a), c_.y() + r_ * std::sin(a),
                         0.0);
    }
    return trace;
  }

 private:
  static constexpr int kSegments = 90;
  Eigen::Vector3d c_, a_;
  double r_;
};

}  // namespace

std::unique_ptr<Surface> MakeCylinderSurface(const CylinderSpec& spec) {
  return std::make_unique<CylinderSurface>(spec);
}

}  // namespace mfstudy::surfaces
