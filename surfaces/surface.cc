#include "surfaces/surface.h"

#include <Eigen/Geometry>

namespace mfstudy::surfaces {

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

}  // namespace mfstudy::surfaces
