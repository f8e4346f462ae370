#include "control/rnn_solver.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

namespace mfstudy::control {
namespace {

struct NaturalMap {
  Eigen::VectorXd phi;                          // [Φ1 (n); Φ2 (p); Φ3 (2n)]
  Eigen::Array<bool, Eigen::Dynamic, 1> free1;  // ω − ∂L/∂ω strictly inside Ω
  Eigen::Array<bool, Eigen::Dynamic, 1> active3;  // λ₂ⱼ + gⱼ(ω) > 0
};

Eigen::VectorXd Stack(const RnnState& xi) {
  Eigen::VectorXd v(xi.omega.size() + xi.lambda1.size() + xi.lambda2.size());
  v << xi.omega, xi.lambda1, xi.lambda2;
  return v;
}

RnnState Unstack(const Eigen::VectorXd& v, const VelocityQp& qp) {
  const int n = qp.num_dofs(), p = qp.num_equalities();
  return {v.head(n), v.segment(n, p), v.tail(2 * n)};
}

// ∂L/∂ω of (21) with the penalty of weight 1 as in (23a) and the damping ρω.
Eigen::VectorXd CalcLagrangianGradient(const VelocityQp& qp,
                                       const RnnState& xi) {
  return qp.c + qp.rho * xi.omega +
         qp.E.transpose() * (qp.E * xi.omega - qp.b) -
         qp.E.transpose() * xi.lambda1 + qp.G.transpose() * xi.lambda2;
}

NaturalMap EvalNaturalMap(const VelocityQp& qp, const RnnState& xi) {
  const int n = qp.num_dofs(), p = qp.num_equalities();
  NaturalMap out;
  const Eigen::VectorXd z = xi.omega - CalcLagrangianGradient(qp, xi);
  out.free1 = (z.array() > qp.w_min.array()) && (z.array() < qp.w_max.array());
  const Eigen::VectorXd s = xi.lambda2 + qp.G * xi.omega - qp.h;
  out.active3 = s.array() > 0.0;
  out.phi.resize(n + p + 2 * n);
  out.phi.head(n) = xi.omega - z.cwiseMax(qp.w_min).cwiseMin(qp.w_max);
  out.phi.segment(n, p) = qp.b - qp.E * xi.omega;
  out.phi.tail(2 * n) = xi.lambda2 - s.cwiseMax(0.0);
  return out;
}

// Ψ(ξ) = μ(ξ − ξ₀) + DΦ(ξ) with D = diag(I, −I, I) (the sign of ε ξ̇ flipped).
Eigen::VectorXd CalcStepResidual(const NaturalMap& map,
                                 const Eigen::VectorXd& v,
                                 const Eigen::VectorXd& v0, double mu, int n,
                                 int p) {
  Eigen::VectorXd psi = map.phi;
  psi.segment(n, p) *= -1.0;
  return psi + mu * (v - v0);
}

// Generalised Jacobian of Ψ (the Clarke element picked by the active sets).
Eigen::MatrixXd CalcStepJacobian(const VelocityQp& qp, const NaturalMap& map,
                                 double mu) {
  const int n = qp.num_dofs(), p = qp.num_equalities(), N = n + p + 2 * n;
  Eigen::MatrixXd Jac = mu * Eigen::MatrixXd::Identity(N, N);
  const Eigen::MatrixXd Q =
      qp.rho * Eigen::MatrixXd::Identity(n, n) + qp.E.transpose() * qp.E;
  for (int i = 0; i < n; ++i) {
    if (map.free1(i)) {
      Jac.block(i, 0, 1, n) += Q.row(i);
      Jac.block(i, n, 1, p) -= qp.E.col(i).transpose();
      Jac.block(i, n + p, 1, 2 * n) += qp.G.col(i).transpose();
    } else {
      Jac(i, i) += 1.0;
    }
  }
  Jac.block(n, 0, p, n) += qp.E;
  for (int j = 0; j < 2 * n; ++j) {
    if (map.active3(j)) {
      Jac.block(n + p + j, 0, 1, n) -= qp.G.row(j);
    } else {
      Jac(n + p + j, n + p + j) += 1.0;
    }
  }
  return Jac;
}

// LU first (the common, nonsingular case); where the Jacobian is singular
// (the literal rows are rank-deficient, or clamped joints overdetermine ω)
// the rank-revealing least-squares step instead.
Eigen::VectorXd SolveNewtonSystem(const Eigen::MatrixXd& Jac,
                                  const Eigen::VectorXd& psi) {
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Jac);
  const Eigen::VectorXd step = lu.solve(psi);
  if (step.allFinite() && (Jac * step - psi).lpNorm<Eigen::Infinity>() <=
                              1e-9 * (1.0 + psi.lpNorm<Eigen::Infinity>())) {
    return step;
  }
  return Jac.completeOrthogonalDecomposition().solve(psi);
}

// Semismooth Newton on Ψ = 0 from `start`. Returns true when ‖Ψ‖∞ ≤ tolerance.
bool SolveNewton(const VelocityQp& qp, const RnnState& xi0,
                 const RnnState& start, double mu, const RnnOptions& options,
                 RnnState* out, int* iterations) {
  const int n = qp.num_dofs(), p = qp.num_equalities();
  const Eigen::VectorXd v0 = Stack(xi0);
  Eigen::VectorXd v = Stack(start);
  double best = std::numeric_limits<double>::infinity();
  int stalled = 0;
  for (int it = 0; it <= options.max_newton_iterations; ++it) {
    const RnnState xi = Unstack(v, qp);
    const NaturalMap map = EvalNaturalMap(qp, xi);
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
    v -= SolveNewtonSystem(CalcStepJacobian(qp, map, mu), psi);
  }
  *out = Unstack(v, qp);
  return false;
}

// Bounds may be infinite (no bound); everything else must be finite.
bool AllFinite(const VelocityQp& qp) {
  auto no_nan = [](const Eigen::VectorXd& v) { return !v.hasNaN(); };
  return qp.c.allFinite() && qp.E.allFinite() && qp.b.allFinite() &&
         std::isfinite(qp.rho) && no_nan(qp.w_min) && no_nan(qp.w_max) &&
         qp.G.allFinite() && no_nan(qp.h);
}

RnnState Sanitize(const RnnState& xi, const VelocityQp& qp) {
  const int n = qp.num_dofs(), p = qp.num_equalities();
  RnnState s = xi;
  if (s.omega.size() != n || !s.omega.allFinite())
    s.omega = Eigen::VectorXd::Zero(n);
  if (s.lambda1.size() != p || !s.lambda1.allFinite())
    s.lambda1 = Eigen::VectorXd::Zero(p);
  if (s.lambda2.size() != 2 * n || !s.lambda2.allFinite())
    s.lambda2 = Eigen::VectorXd::Zero(2 * n);
  s.lambda2 = s.lambda2.cwiseMax(0.0);
  return s;
}

// One backward-Euler step of length Δt = ε/μ; where Newton cannot solve it,
// two steps of Δt/2 instead (μ doubles, and the step's Jacobian is closer to
// μI), down to Δt/2¹⁰.
bool StepImplicitSplitting(const VelocityQp& qp, const RnnState& xi, double mu,
                           const RnnOptions& options, int depth, RnnState* out,
                           int* iterations) {
  if (SolveNewton(qp, xi, xi, mu, options, out, iterations)) return true;
  if (depth >= 10) return false;
  RnnState half;
  return StepImplicitSplitting(qp, xi, 2 * mu, options, depth + 1, &half,
                               iterations) &&
         StepImplicitSplitting(qp, half, 2 * mu, options, depth + 1, out,
                               iterations);
}

// The equilibrium Φ = 0. Fast path: Newton from the warm start (one or two
// iterations on most ticks). Where Newton stalls (Φ's Jacobian is singular
// when the clamped joints and (20b) overdetermine ω), the network is
// integrated with implicit steps of growing length: a step with μ > 0 has a
// nonsingular Jacobian, and as Δt → ∞ (μ → 0) the step lands on the
// equilibrium.
bool SolveEquilibrium(const VelocityQp& qp, const RnnState& warm,
                      const RnnOptions& options, RnnState* out,
                      int* iterations) {
  if (SolveNewton(qp, warm, warm, 0.0, options, out, iterations)) return true;
  RnnState xi = warm;
  // μ starts at the curvature scale ‖Q‖ (a step then contracts) and shrinks
  // after each accepted step; a step Newton cannot solve is retried shorter.
  double mu = options.proximal_mu * std::max(1.0, qp.rho + qp.E.squaredNorm());
  for (int k = 0; k < options.max_proximal_steps; ++k) {
    RnnState next;
    if (SolveNewton(qp, xi, xi, mu, options, &next, iterations)) {
      xi = next;
      if (EvalNaturalMap(qp, xi).phi.lpNorm<Eigen::Infinity>() <=
          options.kkt_tolerance) {
        *out = xi;
        return true;
      }
      mu = std::max(0.3 * mu, 1e-12);
    } else {
      mu *= 10.0;
    }
  }
  *out = xi;
  return false;
}

// The relaxation of (20) when (20b) and (20c) cannot hold inside Ω:
//   minimise f(ω) = cᵀω + ½ρ‖ω‖² + ½w‖Eω − b‖² + ½w‖(Gω − h)⁺‖²  over ω ∈ Ω,
// a strongly convex (ρ > 0), once-differentiable problem on a box. Bertsekas'
// projected Newton with an Armijo search along the projection arc decreases
// f at every step, so it converges from any start.
bool SolveRelaxation(const VelocityQp& qp, double w, const RnnOptions& options,
                     Eigen::VectorXd* omega, int* iterations) {
  const int n = qp.num_dofs();
  const double rho = std::max(qp.rho, 1e-9);
  auto project = [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd(v.cwiseMax(qp.w_min).cwiseMin(qp.w_max));
  };
  auto value = [&](const Eigen::VectorXd& v) {
    return qp.c.dot(v) + 0.5 * rho * v.squaredNorm() +
           0.5 * w * (qp.E * v - qp.b).squaredNorm() +
           0.5 * w * (qp.G * v - qp.h).cwiseMax(0.0).squaredNorm();
  };
  Eigen::VectorXd x =
      project(omega->size() == n ? *omega : Eigen::VectorXd::Zero(n));
  for (int it = 0; it < 200; ++it) {
    const Eigen::VectorXd viol = (qp.G * x - qp.h).cwiseMax(0.0);
    const Eigen::VectorXd grad = qp.c + rho * x +
                                 w * qp.E.transpose() * (qp.E * x - qp.b) +
                                 w * qp.G.transpose() * viol;
    Eigen::MatrixXd hess =
        rho * Eigen::MatrixXd::Identity(n, n) + w * qp.E.transpose() * qp.E;
    for (int j = 0; j < qp.G.rows(); ++j)
      if (viol[j] > 0) hess += w * qp.G.row(j).transpose() * qp.G.row(j);
    // Stationarity in ω units (gradient over curvature): the penalty weight
    // and the literal rows' k_f make the raw gradient's scale arbitrary.
    const double curvature = hess.diagonal().maxCoeff();
    const double stat =
        (x - project(x - grad / curvature)).lpNorm<Eigen::Infinity>();
    if (stat <= options.kkt_tolerance) {
      *omega = x;
      return true;
    }
    ++*iterations;
    // Joints at a bound with the gradient pushing outwards stay there.
    const double eps = std::min(1e-6, stat);
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      const bool at_lo = x[i] <= qp.w_min[i] + eps && grad[i] > 0;
      const bool at_hi = x[i] >= qp.w_max[i] - eps && grad[i] < 0;
      if (!at_lo && !at_hi) free.push_back(i);
    }
    Eigen::VectorXd d = -grad / curvature;
    if (!free.empty()) {
      const int k = static_cast<int>(free.size());
      Eigen::MatrixXd hf(k, k);
      Eigen::VectorXd gf(k);
      for (int a = 0; a < k; ++a) {
        gf[a] = grad[free[a]];
        for (int b = 0; b < k; ++b) hf(a, b) = hess(free[a], free[b]);
      }
      const Eigen::VectorXd df = -hf.ldlt().solve(gf);
      for (int a = 0; a < k; ++a) d[free[a]] = df[a];
    }
    const double f0 = value(x);
    double step = 1.0;
    Eigen::VectorXd trial = project(x + d);
    while (value(trial) > f0 + 1e-4 * grad.dot(trial - x) && step > 1e-12) {
      step *= 0.5;
      trial = project(x + step * d);
    }
    if ((trial - x).lpNorm<Eigen::Infinity>() < 1e-15) break;
    x = trial;
  }
  *omega = x;
  return false;
}

}  // namespace

RnnState RnnState::Zero(int n, int p) {
  return {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(p),
          Eigen::VectorXd::Zero(2 * n)};
}

bool RnnOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(kkt_tolerance > 0) || !std::isfinite(kkt_tolerance))
    return fail("kkt_tolerance: must be > 0 and finite");
  if (max_newton_iterations < 1)
    return fail("max_newton_iterations: must be >= 1");
  if (max_proximal_steps < 0) return fail("max_proximal_steps: must be >= 0");
  if (!(proximal_mu > 0) || !std::isfinite(proximal_mu))
    return fail("proximal_mu: must be > 0 and finite");
  if (!(infeasible_penalty > 0) || !std::isfinite(infeasible_penalty))
    return fail("infeasible_penalty: must be > 0 and finite");
  return true;
}

std::string_view ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kNonFinite:
      return "non_finite";
    case SolveStatus::kSampled:
      return "sampled";
    case SolveStatus::kDirect:
      return "direct";
  }
  return "unknown";
}

RnnState CalcRnnDerivative(const VelocityQp& qp, const RnnState& xi,
                           double eps) {
  const NaturalMap map = EvalNaturalMap(qp, xi);
  const int n = qp.num_dofs(), p = qp.num_equalities();
  return {-map.phi.head(n) / eps, map.phi.segment(n, p) / eps,
          -map.phi.tail(2 * n) / eps};
}

double CalcKktResidual(const VelocityQp& qp, const RnnState& xi) {
  return EvalNaturalMap(qp, xi).phi.lpNorm<Eigen::Infinity>();
}

bool RepairBounds(VelocityQp* qp) {
  const Eigen::Array<bool, Eigen::Dynamic, 1> crossed =
      qp->w_min.array() > qp->w_max.array();
  if (!crossed.any()) return false;
  // Crossed only when θ is beyond a limit: the escape bound on that side is
  // then the binding one, so the joint returns at the speed bound.
  for (int i = 0; i < qp->num_dofs(); ++i) {
    if (!crossed(i)) continue;
    if (qp->w_max(i) < 0)
      qp->w_max(i) = qp->w_min(i);
    else
      qp->w_min(i) = qp->w_max(i);
  }
  return true;
}

namespace {

void RequireValid(const RnnOptions& options) {
  if (std::string error; !options.IsValid(&error))
    throw std::invalid_argument("RnnOptions: " + error);
}

// The common entry of every mode: finite data (else the kNonFinite result:
// ω = 0, state reset), repaired bounds, a start state of the right sizes.
bool PrepareSolve(const VelocityQp& qp_in, const RnnState& xi, VelocityQp* qp,
                  RnnState* start, RnnResult* result) {
  if (!AllFinite(qp_in)) {
    result->state = RnnState::Zero(qp_in.num_dofs(), qp_in.num_equalities());
    result->summary = RnnSummary{};
    result->summary.status = SolveStatus::kNonFinite;
    result->summary.message = "non-finite QP data; omega = 0";
    return false;
  }
  *qp = qp_in;
  result->summary.bounds_repaired = RepairBounds(qp);
  *start = Sanitize(xi, *qp);
  return true;
}

}  // namespace

RnnResult StepRnnImplicit(const VelocityQp& qp_in, const RnnState& xi,
                          double mu, const RnnOptions& options) {
  RequireValid(options);
  VelocityQp qp;
  RnnState start;
  RnnResult result;
  if (!PrepareSolve(qp_in, xi, &qp, &start, &result)) return result;
  const bool ok = StepImplicitSplitting(
      qp, start, mu, options, 0, &result.state, &result.summary.iterations);
  result.state.omega = result.state.omega.cwiseMax(qp.w_min).cwiseMin(qp.w_max);
  result.summary.status =
      ok ? SolveStatus::kConverged : SolveStatus::kMaxIterations;
  result.summary.kkt_residual = CalcKktResidual(qp, result.state);
  return result;
}

RnnResult SolveRnnEquilibrium(const VelocityQp& qp_in, const RnnState& xi,
                              const RnnOptions& options) {
  RequireValid(options);
  VelocityQp qp;
  RnnState warm;
  RnnResult result;
  if (!PrepareSolve(qp_in, xi, &qp, &warm, &result)) return result;
  RnnSummary& sum = result.summary;
  if (SolveEquilibrium(qp, warm, options, &result.state, &sum.iterations)) {
    sum.status = SolveStatus::kConverged;
  } else {
    // (20b) and (20c) may be unreachable inside Ω: take the relaxation's ω.
    RnnState relaxed = RnnState::Zero(qp.num_dofs(), qp.num_equalities());
    relaxed.omega = warm.omega;
    const bool soft_ok =
        SolveRelaxation(qp, options.infeasible_penalty, options, &relaxed.omega,
                        &sum.iterations);
    const double eq_residual =
        (qp.E * relaxed.omega - qp.b).lpNorm<Eigen::Infinity>();
    const double g_violation = (qp.G * relaxed.omega - qp.h).maxCoeff();
    const bool infeasible =
        soft_ok &&
        (eq_residual > 1e-6 * (1.0 + qp.b.lpNorm<Eigen::Infinity>()) ||
         g_violation > 1e-6 * (1.0 + qp.h.cwiseAbs().maxCoeff()));
    sum.status =
        infeasible ? SolveStatus::kInfeasible : SolveStatus::kMaxIterations;
    if (soft_ok) result.state = relaxed;
    std::ostringstream msg;
    msg << (infeasible ? "constraints unreachable inside the bounds"
                       : "no KKT point found")
        << "; |E w - b|_inf = " << eq_residual
        << ", max g(w) = " << g_violation;
    sum.message = msg.str();
  }
  result.state.omega = result.state.omega.cwiseMax(qp.w_min).cwiseMin(qp.w_max);
  sum.kkt_residual = CalcKktResidual(qp, result.state);
  return result;
}

namespace {

// The active sets that make Φ affine: −1/+1 = ω clamped at its lower/upper
// bound, 0 = free; and whether each row of (20c) is active.
struct Region {
  Eigen::VectorXi clamp;
  Eigen::Array<bool, Eigen::Dynamic, 1> active;
  bool operator==(const Region& o) const {
    return clamp == o.clamp && (active == o.active).all();
  }
};

Region FindRegion(const VelocityQp& qp, const RnnState& xi) {
  const Eigen::VectorXd z = xi.omega - CalcLagrangianGradient(qp, xi);
  Region r;
  r.clamp = Eigen::VectorXi::Zero(qp.num_dofs());
  for (int i = 0; i < qp.num_dofs(); ++i)
    r.clamp[i] = z[i] <= qp.w_min[i] ? -1 : (z[i] >= qp.w_max[i] ? 1 : 0);
  r.active = (xi.lambda2 + qp.G * xi.omega - qp.h).array() > 0.0;
  return r;
}

// The generator K of d/dt [ξ; 1; ∫ω] = K [ξ; 1; ∫ω] inside one region.
Eigen::MatrixXd MakeFlowGenerator(const VelocityQp& qp, const Region& r,
                                  double eps) {
  const int n = qp.num_dofs(), p = qp.num_equalities(), N = n + p + 2 * n;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);  // Φ(ξ) = A ξ + a
  Eigen::VectorXd a = Eigen::VectorXd::Zero(N);
  const Eigen::MatrixXd Q =
      qp.rho * Eigen::MatrixXd::Identity(n, n) + qp.E.transpose() * qp.E;
  for (int i = 0; i < n; ++i) {
    if (r.clamp[i] == 0) {  // Φ1ᵢ = ∂L/∂ωᵢ
      A.block(i, 0, 1, n) = Q.row(i);
      A.block(i, n, 1, p) = -qp.E.col(i).transpose();
      A.block(i, n + p, 1, 2 * n) = qp.G.col(i).transpose();
      a[i] = qp.c[i] - qp.E.col(i).dot(qp.b);
    } else {  // Φ1ᵢ = ωᵢ − bound
      A(i, i) = 1.0;
      a[i] = -(r.clamp[i] < 0 ? qp.w_min[i] : qp.w_max[i]);
    }
  }
  A.block(n, 0, p, n) = -qp.E;
  a.segment(n, p) = qp.b;
  for (int j = 0; j < 2 * n; ++j) {
    if (r.active(j)) {
      A.block(n + p + j, 0, 1, n) = -qp.G.row(j);
      a[n + p + j] = qp.h[j];
    } else {
      A(n + p + j, n + p + j) = 1.0;
    }
  }
  // ε ξ̇ = D Φ, D = diag(−I, I, −I).
  Eigen::VectorXd d = Eigen::VectorXd::Constant(N, -1.0);
  d.segment(n, p).setOnes();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N + 1 + n, N + 1 + n);
  K.topLeftCorner(N, N) = d.asDiagonal() * A / eps;
  K.block(0, N, N, 1) = d.asDiagonal() * a / eps;
  K.block(N + 1, 0, n, n).setIdentity();  // d/dt ∫ω = ω
  return K;
}

}  // namespace

RnnFlow IntegrateRnnExactly(const VelocityQp& qp_in, const RnnState& xi,
                            double eps, double T, double max_substep_s,
                            int max_pieces) {
  RnnFlow flow;
  const int n = qp_in.num_dofs(), p = qp_in.num_equalities(), N = n + p + 2 * n;
  VelocityQp qp;
  RnnState x;
  RnnResult prepared;
  if (!PrepareSolve(qp_in, xi, &qp, &x, &prepared)) {
    flow.state = prepared.state;
    flow.omega_mean = Eigen::VectorXd::Zero(n);
    flow.status = SolveStatus::kNonFinite;
    return flow;
  }
  Eigen::VectorXd integral = Eigen::VectorXd::Zero(n);
  auto advance = [&](const Eigen::MatrixXd& K, double h) {
    Eigen::VectorXd y(N + 1 + n);
    y << Stack(x), 1.0, integral;
    return Eigen::VectorXd((K * h).exp() * y);
  };
  double t = 0.0;
  int pieces = 0;
  while (t < T * (1 - 1e-12) && pieces++ < max_pieces) {
    const Region region = FindRegion(qp, x);
    const Eigen::MatrixXd K = MakeFlowGenerator(qp, region, eps);
    double h = std::min(max_substep_s, T - t);
    Eigen::VectorXd y = advance(K, h);
    if (!(FindRegion(qp, Unstack(y.head(N), qp)) == region)) {
      // Bisect for the first switch; stop just past it.
      double lo = 0.0, hi = h;
      while (hi - lo > 1e-12 * T) {
        const double mid = 0.5 * (lo + hi);
        if (FindRegion(qp, Unstack(advance(K, mid).head(N), qp)) == region)
          lo = mid;
        else
          hi = mid;
      }
      h = hi;
      y = advance(K, h);
      ++flow.region_changes;
    }
    x = Unstack(y.head(N), qp);
    integral = y.tail(n);
    t += h;
  }
  x.omega = x.omega.cwiseMax(qp.w_min).cwiseMin(qp.w_max);
  flow.state = x;
  flow.omega_mean = (integral / T).cwiseMax(qp.w_min).cwiseMin(qp.w_max);
  flow.status = t < T * (1 - 1e-12) ? SolveStatus::kMaxIterations
                                    : SolveStatus::kConverged;
  return flow;
}

RnnState StepRnnExplicit(const VelocityQp& qp, const RnnState& xi, double eps,
                         double dt) {
  const RnnState d = CalcRnnDerivative(qp, xi, eps);
  return {xi.omega + dt * d.omega, xi.lambda1 + dt * d.lambda1,
          xi.lambda2 + dt * d.lambda2};
}

}  // namespace mfstudy::control
