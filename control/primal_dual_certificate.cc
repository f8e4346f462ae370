#include "control/primal_dual_certificate.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mfstudy::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Higham's γ_K = K u / (1 − K u): the relative error bound of a sum or dot
// product of K terms in double precision, as a multiple of Σ|terms|.
double Gamma(int k) {
  const double u = std::numeric_limits<double>::epsilon() / 2;
  return k * u / (1.0 - k * u);
}

// A row's residual s = row·ω̂ − rhs with the magnitude Σ|terms| it was formed
// from, and the row's 2-norm.
struct RowResidual {
  double s, mag, norm;
};

RowResidual CalcRowResidual(const Eigen::MatrixXd& A, int k, double rhs,
                            const Eigen::VectorXd& omega) {
  RowResidual r{-rhs, std::abs(rhs), 0.0};
  for (int i = 0; i < omega.size(); ++i) {
    r.s += A(k, i) * omega[i];
    r.mag += std::abs(A(k, i) * omega[i]);
    r.norm += A(k, i) * A(k, i);
  }
  r.norm = std::sqrt(r.norm);
  return r;
}

// The distance in ω that moving the row's boundary by |s| (plus rounding)
// amounts to; a zero row moves nothing only where s = 0.
double CalcRowMove(double s, const RowResidual& r, double gamma) {
  const double move = std::abs(s) + gamma * r.mag;
  if (move == 0.0) return 0.0;
  // The norm is rounded too: shrink it by its own allowance.
  const double norm = r.norm * (1.0 - gamma);
  return norm > 0.0 ? move / norm * (1.0 + gamma) : kInf;
}

}  // namespace

PrimalDualCertificate CalcPrimalDualCertificate(
    const VelocityQp& qp, const Eigen::VectorXd& omega,
    const Eigen::VectorXd& lambda1, const Eigen::VectorXd& lambda2,
    double max_move, VelocityQp* perturbed) {
  const int n = qp.num_dofs(), p = qp.num_equalities(),
            m = static_cast<int>(qp.G.rows());
  const PrimalDualCertificate none{kInf, kInf, kInf};
  if (omega.size() != n || lambda1.size() != p || lambda2.size() != m ||
      !omega.allFinite() || !lambda1.allFinite() || !lambda2.allFinite())
    return none;
  if (perturbed) *perturbed = qp;
  // Every computed quantity below is a short chain of dot products: K bounds
  // the number of roundings along the longest one.
  const double gamma = Gamma(2 * (n + p + m) + 8);
  double move_max = 0.0;

  // Equality rows: b' = E ω̂. Their residuals E ω̂ − b also enter ∇f.
  Eigen::VectorXd eq_res(p), eq_mag(p);
  for (int k = 0; k < p; ++k) {
    const RowResidual r = CalcRowResidual(qp.E, k, qp.b[k], omega);
    eq_res[k] = r.s;
    eq_mag[k] = r.mag;
    move_max = std::max(move_max, CalcRowMove(r.s, r, gamma));
    if (perturbed) perturbed->b[k] = qp.b[k] + r.s;
  }

  // Inequality rows: a row keeps its dual where moving hⱼ onto Gⱼ ω̂ is within
  // max_move; otherwise the dual is dropped and hⱼ moves only if ω̂ violates it.
  Eigen::VectorXd l2(m);
  for (int j = 0; j < m; ++j) {
    l2[j] = std::max(lambda2[j], 0.0);
    if (!std::isfinite(qp.h[j])) {
      if (qp.h[j] < 0) return none;  // h = −inf cannot hold
      l2[j] = 0.0;                   // h = +inf: an absent row
      continue;
    }
    const RowResidual r = CalcRowResidual(qp.G, j, qp.h[j], omega);
    const double active_move = CalcRowMove(r.s, r, gamma);
    if (l2[j] > 0 && active_move <= max_move) {
      move_max = std::max(move_max, active_move);
      if (perturbed) perturbed->h[j] = qp.h[j] + r.s;
    } else {
      l2[j] = 0.0;
      if (r.s + gamma * r.mag > 0) {
        move_max = std::max(move_max, CalcRowMove(std::max(r.s, 0.0), r, gamma));
        if (perturbed && r.s > 0) perturbed->h[j] = qp.h[j] + r.s;
      }
    }
  }

  // The gradient ∂L/∂ω without the box duals, then the box: a joint whose
  // gradient pushes against a finite bound within max_move takes that bound's
  // dual (the bound moved onto ω̂); elsewhere the gradient stays in r.
  double r2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = omega[i];
    double g = qp.c[i] + qp.rho * x;
    double mag = std::abs(qp.c[i]) + std::abs(qp.rho * x);
    for (int k = 0; k < p; ++k) {
      g += qp.E(k, i) * (eq_res[k] - lambda1[k]);
      mag += std::abs(qp.E(k, i)) * (eq_mag[k] + std::abs(lambda1[k]));
    }
    for (int j = 0; j < m; ++j) {
      g += qp.G(j, i) * l2[j];
      mag += std::abs(qp.G(j, i) * l2[j]);
    }
    const double err = gamma * mag;
    // A command outside its box moves that bound onto it (feasibility).
    const double out_lo = std::max(qp.w_min[i] - x, 0.0);
    const double out_hi = std::max(x - qp.w_max[i], 0.0);
    move_max = std::max(move_max, std::max(out_lo, out_hi) * (1 + gamma));
    if (perturbed && out_lo > 0) perturbed->w_min[i] = x;
    if (perturbed && out_hi > 0) perturbed->w_max[i] = x;
    // g > 0 asks for a smaller ω: the lower bound's dual; g < 0 the upper's.
    double r = std::abs(g) + err;
    const double bound = g > 0 ? qp.w_min[i] : qp.w_max[i];
    if (g != 0 && std::isfinite(bound)) {
      const double move = std::abs(x - bound) * (1 + gamma);
      if (move <= max_move) {
        move_max = std::max(move_max, move);
        r = err;
        if (perturbed) (g > 0 ? perturbed->w_min[i] : perturbed->w_max[i]) = x;
      }
    }
    r2 += r * r;
  }
  PrimalDualCertificate cert;
  cert.constraint_move = move_max;
  cert.stationarity = std::sqrt(r2) * (1.0 + gamma);
  cert.distance_bound =
      qp.rho > 0 ? cert.stationarity / qp.rho * (1.0 + gamma) : kInf;
  return cert;
}

}  // namespace mfstudy::control
