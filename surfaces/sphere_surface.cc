// The sphere, in closed form: the worked example of docs/architecture.md for
// adding a surface (this file plus its cases in study/config/surface_config).
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {
namespace {

class SphereSurface final : public Surface {
 public:
  explicit SphereSurface(const SphereSpec& spec)
      : c_(spec.center_W), r_(spec.radius_m) {
    if (!c_.allFinite())
      throw std::invalid_argument("surface.center must be finite");
    if (!(r_ > 0) || !std::isfinite(r_))
      throw std::invalid_argument("surface.radius_m must be > 0");
  }

  SurfaceProjection Project(const Eigen::Vector3d& p_WQ) const override {
    const Eigen::Vector3d d = p_WQ - c_;
    const double rho = d.norm();
    // At the centre every direction is closest: pick one.
    const Eigen::Vector3d n =
        rho > 1e-15 ? Eigen::Vector3d(d / rho) : Eigen::Vector3d::UnitZ();
    SurfaceProjection out;
    out.n_W = n;
    out.p_WC = c_ + r_ * n;
    out.signed_distance_m = rho - r_;
    return out;
  }

  // Planar arms: the section by z = 0 as a disc below the plane of motion;
  // otherwise a latitude-longitude sphere.
  DisplayMesh MakeDisplayMesh(const Eigen::AlignedBox3d&,
                              bool planar) const override {
    DisplayMesh m;
    if (planar) {
      const std::vector<Eigen::Vector3d> rim = MakePlanarTrace();
      m.mesh.vertices.push_back(Eigen::Vector3d(c_.x(), c_.y(), -0.01));
      for (const Eigen::Vector3d& p : rim)
        m.mesh.vertices.push_back(Eigen::Vector3d(p.x(), p.y(), -0.01));
      m.normals.assign(m.mesh.vertices.size(), Eigen::Vector3d::UnitZ());
      for (int i = 1; i + 1 < static_cast<int>(m.mesh.vertices.size()); ++i)
        m.mesh.faces.push_back({0, i, i + 1});
      return m;
    }
    constexpr int kLat = 16, kLon = 32;
    for (int i = 0; i <= kLat; ++i) {
      const double theta = M_PI * i / kLat;
      for (int j = 0; j < kLon; ++j) {
        const double phi = 2 * M_PI * j / kLon;
        const Eigen::Vector3d n(std::sin(theta) * std::cos(phi),
                                std::sin(theta) * std::sin(phi),
                                std::cos(theta));
        m.mesh.vertices.push_back(c_ + r_ * n);
        m.normals.push_back(n);
      }
    }
    for (int i = 0; i < kLat; ++i) {
      for (int j = 0; j < kLon; ++j) {
        const int a = i * kLon + j, b = i * kLon + (j + 1) % kLon;
        m.mesh.faces.push_back({a, a + kLon, b + kLon});
        m.mesh.faces.push_back({a, b + kLon, b});
      }
    }
    return m;
  }

  std::optional<SurfacePrimitive> GetPrimitive() const override {
    return SurfacePrimitive{SurfacePrimitive::Kind::kSphere, c_,
                            Eigen::Vector3d::UnitZ(), r_};
  }

  std::vector<Eigen::Vector3d> MakePlanarTrace() const override {
    const double h = c_.z(), r2 = r_ * r_ - h * h;
    if (r2 <= 0) return {};  // the plane z = 0 misses the sphere
    const double r = std::sqrt(r2);
    std::vector<Eigen::Vector3d> trace;
    for (int i = 0; i <= 90; ++i) {
      const double a = 2 * M_PI * i / 90;
      trace.emplace_back(c_.x() + r * std::cos(a), c_.y() + r * std::sin(a),
                         0.0);
    }
    return trace;
  }

 private:
  Eigen::Vector3d c_;
  double r_;
};

}  // namespace

std::unique_ptr<Surface> MakeSphereSurface(const SphereSpec& spec) {
  return std::make_unique<SphereSurface>(spec);
}

}  // namespace mfstudy::surfaces
