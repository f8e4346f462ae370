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
      : c_(spec.center_W), a_(spec.axis_W.normalized()), r_(spec.radius_m) {
    if (!spec.axis_W.allFinite() || spec.axis_W.norm() < 1e-12)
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

  double FindCurvature(const Eigen::Vector3d&) const override {
    return 0.5 / r_;
  }
  std::string kind() const override { return "cylinder"; }

 private:
  Eigen::Vector3d c_, a_;
  double r_;
};

}  // namespace

std::unique_ptr<Surface> MakeCylinderSurface(const CylinderSpec& spec) {
  return std::make_unique<CylinderSurface>(spec);
}

}  // namespace mfstudy::surfaces
