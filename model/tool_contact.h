#pragma once

// The penalty contact on the tool point, as every engine applies it: the
// surface's closest point and normal, the depth, and the law's force. One
// function, so the engines differ only in what they integrate.

#include <Eigen/Core>
#include <cmath>

#include "model/contact_law.h"
#include "surfaces/surface.h"

namespace mfstudy::model {

/// The contact at the tool point at one instant.
struct ToolContact {
  Eigen::Vector3d force_W{Eigen::Vector3d::Zero()};  ///< on the tool [N]
  Eigen::Vector3d n_W{Eigen::Vector3d::UnitZ()};     ///< outward normal
  double depth_m{};             ///< penetration δ (> 0 in contact)
  double depth_rate_m_per_s{};  ///< δ̇ (0 out of contact)
  double stiffness_N_per_m{};   ///< the material's, 0 out of contact
};

/// The contact of the tool point p_W at time t_s; `velocity_W()` gives the
/// point's velocity and is called only in contact (it costs an engine a
/// kinematics pass).
template <typename VelocityFn>
ToolContact CalcToolContact(const ContactParams& params,
                            const surfaces::Surface& surface, double t_s,
                            const Eigen::Vector3d& p_W,
                            const VelocityFn& velocity_W) {
  ToolContact c;
  const surfaces::SurfaceProjection proj = surface.Project(p_W);
  c.n_W = proj.n_W;
  c.depth_m = -proj.signed_distance_m;
  if (c.depth_m <= 0) return c;
  const Eigen::Vector3d v = velocity_W();
  c.depth_rate_m_per_s = -c.n_W.dot(v);
  c.stiffness_N_per_m = CalcStiffness(params, t_s, p_W);
  const double fn = CalcNormalForce(params, c.stiffness_N_per_m, c.depth_m,
                                    c.depth_rate_m_per_s);
  c.force_W = fn * c.n_W;
  if (params.friction_coefficient > 0) {
    const Eigen::Vector3d v_t = v - v.dot(c.n_W) * c.n_W;
    const double eps = params.friction_regularization_m_per_s;
    c.force_W -= params.friction_coefficient * fn /
                 std::sqrt(v_t.squaredNorm() + eps * eps) * v_t;
  }
  return c;
}

}  // namespace mfstudy::model
