#pragma once

// Small instances of the QP (20) solved by hand, shared by the control and
// certificate tests.

#include <Eigen/Core>
#include <limits>

#include "control/motion_force_qp.h"

namespace mfstudy::testing {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// min ½‖ω‖² + ω₁ + ½‖Eω − b‖²  s.t.  ω₁ + ω₂ = 1, no bound, no active row.
// KKT by hand: ω = Eᵀλ − c, so ω = (λ − 1, λ) and 2λ − 1 = 1:
// ω* = (0, 1), λ₁* = 1.
inline control::VelocityQp EqualityOnlyQp() {
  control::VelocityQp qp;
  qp.c = Eigen::Vector2d(1.0, 0.0);
  qp.E = Eigen::RowVector2d(1.0, 1.0);
  qp.b = Eigen::VectorXd::Constant(1, 1.0);
  qp.rho = 1.0;
  qp.w_min = Eigen::Vector2d(-kInf, -kInf);
  qp.w_max = Eigen::Vector2d(kInf, kInf);
  qp.G = Eigen::MatrixXd::Zero(4, 2);
  qp.h = Eigen::VectorXd::Ones(4);
  return qp;
}

// The same with the box bound ω₂ ≤ 0.5 active: ω* = (0.5, 0.5); stationarity
// of the free ω₁, 0.5 + 1 − λ₁ = 0, gives λ₁* = 1.5, and of ω₂ the bound's
// dual μ = 1.
inline control::VelocityQp OneBoundActiveQp() {
  control::VelocityQp qp = EqualityOnlyQp();
  qp.w_max[1] = 0.5;
  return qp;
}

}  // namespace mfstudy::testing
