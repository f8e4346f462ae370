#include "control/rnn_solver.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace mfstudy::control {
namespace {

// Which problem the natural map describes: the QP (20) itself (hard equality,
// penalty weight 1 as in (23a)), or its least-squares relaxation used when
// (20b) cannot hold inside the bounds (no λ₁, large penalty weight).
struct MapKind {
  bool hard{true};
  double penalty{1.0};
};

struct NaturalMap {
  Eigen::VectorXd phi;  // [Φ1 (n); Φ2 (p, hard only); Φ3 (2n)]
  Eigen::Array<bool, Eigen::Dynamic, 1> free1;    // ω_i strictly inside after projection
  Eigen::Array<bool, Eigen::Dynamic, 1> active3;  // λ₂ⱼ + gⱼ > 0
};

int NumEq(const VelocityQp& qp, MapKind kind) { return kind.hard ? qp.num_equalities() : 0; }

Eigen::VectorXd Stack(const RnnState& xi, const VelocityQp& qp, MapKind kind) {
  const int n = qp.num_dofs(), p = NumEq(qp, kind);
  Eigen::VectorXd v(n + p + 2 * n);
  v << xi.omega, xi.lambda1.head(p), xi.lambda2;
  return v;
}

RnnState Unstack(const Eigen::VectorXd& v, const VelocityQp& qp, MapKind kind) {
  const int n = qp.num_dofs(), p = NumEq(qp, kind);
  RnnState xi;
  xi.omega = v.head(n);
  xi.lambda1 = kind.hard ? Eigen::VectorXd(v.segment(n, p))
                         : Eigen::VectorXd::Zero(qp.num_equalities());
  xi.lambda2 = v.tail(2 * n);
  return xi;
}

Eigen::VectorXd CalcLagrangianGradient(const VelocityQp& qp, const RnnState& xi, MapKind kind) {
  Eigen::VectorXd grad = qp.c + qp.rho * xi.omega +
                         kind.penalty * qp.E.transpose() * (qp.E * xi.omega - qp.b) +
                         qp.G.transpose() * xi.lambda2;
  if (kind.hard) grad -= qp.E.transpose() * xi.lambda1;
  return grad;
}

NaturalMap EvalNaturalMap(const VelocityQp& qp, const RnnState& xi, MapKind kind) {
  const int n = qp.num_dofs(), p = NumEq(qp, kind);
  NaturalMap out;
  const Eigen::VectorXd z = xi.omega - CalcLagrangianGradient(qp, xi, kind);
  const Eigen::VectorXd projected = z.cwiseMax(qp.w_min).cwiseMin(qp.w_max);
  out.free1 = (z.array() > qp.w_min.array()) && (z.array() < qp.w_max.array());
  const Eigen::VectorXd s = xi.lambda2 + qp.G * xi.omega - qp.h;
  out.active3 = s.array() > 0.0;
  out.phi.resize(n + p + 2 * n);
  out.phi.head(n) = xi.omega - projected;
  if (kind.hard) out.phi.segment(n, p) = qp.b - qp.E * xi.omega;
  out.phi.tail(2 * n) = xi.lambda2 - s.cwiseMax(0.0);
  return out;
}

// Ψ(ξ) = μ(ξ − ξ₀) + DΦ(ξ) with D = diag(I, −I, I) (the sign of ε ξ̇ flipped).
Eigen::VectorXd CalcStepResidual(const NaturalMap& map, const Eigen::VectorXd& v,
                                 const Eigen::VectorXd& v0, double mu, int n, int p) {
  Eigen::VectorXd psi = map.phi;
  psi.segment(n, p) *= -1.0;
  return psi + mu * (v - v0);
}

// Generalised Jacobian of Ψ (Clarke element picked by the active sets).
Eigen::MatrixXd CalcStepJacobian(const VelocityQp& qp, const NaturalMap& map, double mu,
                                 MapKind kind) {
  const int n = qp.num_dofs(), p = NumEq(qp, kind), N = n + p + 2 * n;
  Eigen::MatrixXd Jac = mu * Eigen::MatrixXd::Identity(N, N);
  const Eigen::MatrixXd Q = qp.rho * Eigen::MatrixXd::Identity(n, n) +
                            kind.penalty * qp.E.transpose() * qp.E;
  for (int i = 0; i < n; ++i) {
    if (map.free1(i)) {
      Jac.block(i, 0, 1, n) += Q.row(i);
      if (kind.hard) Jac.block(i, n, 1, p) -= qp.E.col(i).transpose();
      Jac.block(i, n + p, 1, 2 * n) += qp.G.col(i).transpose();
    } else {
      Jac(i, i) += 1.0;
    }
  }
  if (kind.hard) Jac.block(n, 0, p, n) += qp.E;
  for (int j = 0; j < 2 * n; ++j) {
    if (map.active3(j)) {
      Jac.block(n + p + j, 0, 1, n) -= qp.G.row(j);
    } else {
      Jac(n + p + j, n + p + j) += 1.0;
    }
  }
  return Jac;
}

// Semismooth Newton on Ψ = 0. Returns true when ‖Ψ‖∞ ≤ tolerance.
bool SolveNewton(const VelocityQp& qp, const RnnState& xi0, const RnnState& start, double mu,
                 MapKind kind, const RnnOptions& options, RnnState* out, int* iterations) {
  const int n = qp.num_dofs(), p = NumEq(qp, kind);
  const Eigen::VectorXd v0 = Stack(xi0, qp, kind);
  Eigen::VectorXd v = Stack(start, qp, kind);
  double best = std::numeric_limits<double>::infinity();
  int stalled = 0;
  for (int it = 0; it <= options.max_newton_iterations; ++it) {
    const RnnState xi = Unstack(v, qp, kind);
    const NaturalMap map = EvalNaturalMap(qp, xi, kind);
    const Eigen::VectorXd psi = CalcStepResidual(map, v, v0, mu, n, p);
    if (!psi.allFinite()) break;
    const double norm = psi.lpNorm<Eigen::Infinity>();
    if (norm <= options.kkt_tolerance) {
      *out = xi;
      return true;
    }
    // Φ is piecewise linear: a step that does not shrink Ψ means the active
    // set cycles or the Jacobian is singular there; give up early.
    stalled = norm >= 0.999 * best ? stalled + 1 : 0;
    best = std::min(best, norm);
    if (it == options.max_newton_iterations || stalled >= 3) break;
    ++*iterations;
    // Rank-revealing: the literal equality block has m redundant rows.
    const Eigen::MatrixXd Jac = CalcStepJacobian(qp, map, mu, kind);
    v -= Jac.completeOrthogonalDecomposition().solve(psi);
  }
  *out = Unstack(v, qp, kind);
  return false;
}

// Bounds may be infinite (no bound); everything else must be finite.
bool AllFinite(const VelocityQp& qp) {
  auto no_nan = [](const Eigen::VectorXd& v) { return !v.hasNaN(); };
  return qp.c.allFinite() && qp.E.allFinite() && qp.b.allFinite() && std::isfinite(qp.rho) &&
         no_nan(qp.w_min) && no_nan(qp.w_max) && qp.G.allFinite() && no_nan(qp.h);
}

RnnState Sanitize(const RnnState& xi, const VelocityQp& qp) {
  const int n = qp.num_dofs(), p = qp.num_equalities();
  RnnState s = xi;
  if (s.omega.size() != n || !s.omega.allFinite()) s.omega = Eigen::VectorXd::Zero(n);
  if (s.lambda1.size() != p || !s.lambda1.allFinite()) s.lambda1 = Eigen::VectorXd::Zero(p);
  if (s.lambda2.size() != 2 * n || !s.lambda2.allFinite()) s.lambda2 = Eigen::VectorXd::Zero(2 * n);
  s.lambda2 = s.lambda2.cwiseMax(0.0);
  return s;
}

// Equilibrium of the chosen map. Fast path: Newton on Φ = 0 from the warm
// start (one or two iterations on most ticks). Where Newton stalls (Φ's
// Jacobian is singular when the clamped joints and (20b) overdetermine ω),
// the network is integrated with implicit steps of growing length, μ = ε/Δt
// shrinking tenfold after each accepted step: the Jacobian of a step with
// μ > 0 is nonsingular, and as Δt → ∞ the step lands on the equilibrium.
bool SolveEquilibrium(const VelocityQp& qp, const RnnState& warm, MapKind kind,
                      const RnnOptions& options, RnnState* out, int* iterations) {
  if (SolveNewton(qp, warm, warm, 0.0, kind, options, out, iterations)) return true;
  RnnState xi = warm;
  double mu = options.proximal_mu;
  for (int k = 0; k < options.max_proximal_steps; ++k) {
    RnnState next;
    if (SolveNewton(qp, xi, xi, mu, kind, options, &next, iterations)) {
      xi = next;
      if (EvalNaturalMap(qp, xi, kind).phi.lpNorm<Eigen::Infinity>() <= options.kkt_tolerance) {
        *out = xi;
        return true;
      }
      mu = std::max(0.1 * mu, 1e-12);
    } else {
      mu *= 10.0;
    }
  }
  *out = xi;
  return false;
}

}  // namespace

RnnState RnnState::Zero(int n, int p) {
  return {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(p), Eigen::VectorXd::Zero(2 * n)};
}

std::string_view ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kNonFinite: return "non_finite";
  }
  return "unknown";
}

RnnState CalcRnnDerivative(const VelocityQp& qp, const RnnState& xi, double eps) {
  const NaturalMap map = EvalNaturalMap(qp, xi, MapKind{});
  const int n = qp.num_dofs(), p = qp.num_equalities();
  return {-map.phi.head(n) / eps, map.phi.segment(n, p) / eps, -map.phi.tail(2 * n) / eps};
}

double CalcKktResidual(const VelocityQp& qp, const RnnState& xi) {
  return EvalNaturalMap(qp, xi, MapKind{}).phi.lpNorm<Eigen::Infinity>();
}

bool RepairBounds(VelocityQp* qp) {
  const Eigen::Array<bool, Eigen::Dynamic, 1> crossed = qp->w_min.array() > qp->w_max.array();
  if (!crossed.any()) return false;
  // Crossed only when θ is beyond a limit: the escape bound on that side is
  // then the binding one, so the joint returns at the speed bound.
  for (int i = 0; i < qp->num_dofs(); ++i) {
    if (!crossed(i)) continue;
    if (qp->w_max(i) < 0) qp->w_max(i) = qp->w_min(i);
    else qp->w_min(i) = qp->w_max(i);
  }
  return true;
}

RnnResult StepRnnImplicit(const VelocityQp& qp_in, const RnnState& xi, double mu,
                          const RnnOptions& options) {
  RnnResult result;
  if (!AllFinite(qp_in)) {
    result.state = RnnState::Zero(qp_in.num_dofs(), qp_in.num_equalities());
    result.summary = {SolveStatus::kNonFinite, 0, 0.0, false, "non-finite QP data; omega = 0"};
    return result;
  }
  VelocityQp qp = qp_in;
  result.summary.bounds_repaired = RepairBounds(&qp);
  const RnnState start = Sanitize(xi, qp);
  const bool ok = SolveNewton(qp, start, start, mu, MapKind{}, options, &result.state,
                              &result.summary.iterations);
  result.state.omega = result.state.omega.cwiseMax(qp.w_min).cwiseMin(qp.w_max);
  result.summary.status = ok ? SolveStatus::kConverged : SolveStatus::kMaxIterations;
  result.summary.kkt_residual = CalcKktResidual(qp, result.state);
  return result;
}

RnnResult SolveRnnEquilibrium(const VelocityQp& qp_in, const RnnState& xi,
                              const RnnOptions& options) {
  RnnResult result;
  RnnSummary& sum = result.summary;
  if (!AllFinite(qp_in)) {
    result.state = RnnState::Zero(qp_in.num_dofs(), qp_in.num_equalities());
    sum = {SolveStatus::kNonFinite, 0, 0.0, false, "non-finite QP data; omega = 0"};
    return result;
  }
  VelocityQp qp = qp_in;
  sum.bounds_repaired = RepairBounds(&qp);
  const RnnState warm = Sanitize(xi, qp);
  if (SolveEquilibrium(qp, warm, MapKind{}, options, &result.state, &sum.iterations)) {
    sum.status = SolveStatus::kConverged;
  } else {
    // (20b) may be unreachable inside Ω and g ≤ 0: take the least-squares ω.
    const MapKind soft{false, options.infeasible_penalty};
    RnnState relaxed;
    const bool soft_ok = SolveEquilibrium(qp, warm, soft, options, &relaxed, &sum.iterations);
    const double eq_residual = (qp.E * relaxed.omega - qp.b).lpNorm<Eigen::Infinity>();
    const bool infeasible = soft_ok && eq_residual > 1e-6 * (1.0 + qp.b.lpNorm<Eigen::Infinity>());
    sum.status = infeasible ? SolveStatus::kInfeasible : SolveStatus::kMaxIterations;
    if (soft_ok) result.state = relaxed;
    std::ostringstream msg;
    msg << (infeasible ? "equality unreachable inside the bounds" : "no KKT point found")
        << "; |E w - b|_inf = " << eq_residual;
    sum.message = msg.str();
  }
  result.state.omega = result.state.omega.cwiseMax(qp.w_min).cwiseMin(qp.w_max);
  sum.kkt_residual = CalcKktResidual(qp, result.state);
  return result;
}

RnnState StepRnnExplicit(const VelocityQp& qp, const RnnState& xi, double eps, double dt) {
  const RnnState d = CalcRnnDerivative(qp, xi, eps);
  return {xi.omega + dt * d.omega, xi.lambda1 + dt * d.lambda1, xi.lambda2 + dt * d.lambda2};
}

}  // namespace mfstudy::control
