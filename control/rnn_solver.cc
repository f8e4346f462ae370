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

}  // namespace

// Buffers of the Newton solves, sized once per (n, p): the converged mode's
// fast path allocates nothing once they are.
struct RnnWorkspace::Buffers {
  int n{-1}, p{-1};
  Eigen::MatrixXd Q;  // ρI + EᵀE
  Eigen::VectorXd inv_diag;  // 1/Qᵢᵢ (1 where Qᵢᵢ = 0)
  Eigen::VectorXd v, v0, psi, step;
  Eigen::VectorXd eq, eq_minus_l1, grad, z, s, t, eq_step, g_step;
  Eigen::Array<bool, Eigen::Dynamic, 1> free1, active3;
  // The box's active set: −1/+1 clamped at the lower/upper bound, 0 free.
  Eigen::VectorXi clamp;
  // The active sets of the last equilibrium found (valid when has_last).
  Eigen::VectorXi last_clamp;
  Eigen::Array<bool, Eigen::Dynamic, 1> last_active3;
  bool has_last{false};
  // ‖Φ‖∞ where the last solve stopped at an equilibrium (NaN otherwise).
  double solved_norm{std::numeric_limits<double>::quiet_NaN()};
  Eigen::VectorXi idx_free, idx_active;
  Eigen::MatrixXd H, Ct, S, jac;
  Eigen::VectorXd rF, r2;
  // The start of a solve, kept for the slow paths; bounds repaired where
  // they cross.
  RnnState warm;
  VelocityQp repaired;

  void Resize(int num_dofs, int num_eq) {
    if (num_dofs == n && num_eq == p) return;
    n = num_dofs;
    p = num_eq;
    const int m = 2 * n, N = n + p + m;
    Q.resize(n, n);
    inv_diag.resize(n);
    for (Eigen::VectorXd* x : {&v, &v0, &psi, &step}) x->resize(N);
    for (Eigen::VectorXd* x : {&grad, &z, &t}) x->resize(n);
    for (Eigen::VectorXd* x : {&eq, &eq_minus_l1, &eq_step}) x->resize(p);
    for (Eigen::VectorXd* x : {&s, &g_step}) x->resize(m);
    free1.resize(n);
    active3.resize(m);
    clamp.resize(n);
    last_clamp.resize(n);
    last_active3.resize(m);
    has_last = false;
    idx_free.resize(n);
    idx_active.resize(m);
    H.resize(n, n);
    Ct.resize(n, p + m);
    S.resize(p + m, p + m);
    rF.resize(n);
    r2.resize(p + m);
  }
  // Once per solve (PrepareSolve): the Hessian of (20a) with the damping.
  void Prepare(const VelocityQp& qp) {
    Resize(qp.num_dofs(), qp.num_equalities());
    Q.noalias() = qp.E.transpose().lazyProduct(qp.E);
    Q.diagonal().array() += qp.rho;
    inv_diag =
        (Q.diagonal().array() > 0).select(Q.diagonal().cwiseInverse(), 1.0);
  }
};

RnnWorkspace::RnnWorkspace() : buffers_(std::make_unique<Buffers>()) {}
RnnWorkspace::~RnnWorkspace() = default;
RnnWorkspace::RnnWorkspace(RnnWorkspace&&) noexcept = default;
RnnWorkspace& RnnWorkspace::operator=(RnnWorkspace&&) noexcept = default;

namespace {

using NewtonBuffers = RnnWorkspace::Buffers;

// Generalised Jacobian of Ψ(ξ) = μ(ξ − ξ₀) + DΦ(ξ), D = diag(I, −I, I) (the
// Clarke element picked by the active sets), in full: the fallback's system.
void CalcStepJacobian(const VelocityQp& qp, const NewtonBuffers& ws, double mu,
                      Eigen::MatrixXd* jac) {
  const int n = qp.num_dofs(), p = qp.num_equalities(), N = n + p + 2 * n;
  Eigen::MatrixXd& Jac = *jac;
  Jac.setZero(N, N);
  Jac.diagonal().setConstant(mu);
  for (int i = 0; i < n; ++i) {
    if (ws.free1(i)) {
      Jac.block(i, 0, 1, n) += ws.Q.row(i);
      Jac.block(i, n, 1, p) -= qp.E.col(i).transpose();
      Jac.block(i, n + p, 1, 2 * n) += qp.G.col(i).transpose();
    } else {
      Jac(i, i) += 1.0;
    }
  }
  Jac.block(n, 0, p, n) += qp.E;
  for (int j = 0; j < 2 * n; ++j) {
    if (ws.active3(j)) {
      Jac.block(n + p + j, 0, 1, n) -= qp.G.row(j);
    } else {
      Jac(n + p + j, n + p + j) += 1.0;
    }
  }
}

// Ψ at ws.v for the active sets in ws.clamp and ws.active3 (and ws.free1
// from them), from the gradient and row values EvalStepResidual computed.
void FillStepRhs(const VelocityQp& qp, double mu, NewtonBuffers* w) {
  NewtonBuffers& ws = *w;
  const int n = qp.num_dofs(), p = qp.num_equalities(), m = 2 * n;
  const auto omega = ws.v.head(n);
  const auto lambda2 = ws.v.tail(m);
  ws.free1 = ws.clamp.array() == 0;
  for (int i = 0; i < n; ++i)
    ws.psi[i] = ws.clamp[i] == 0
                    ? ws.grad[i]
                    : omega[i] - (ws.clamp[i] < 0 ? qp.w_min[i] : qp.w_max[i]);
  ws.psi.segment(n, p) = ws.eq;
  // Φ3 = λ₂ − (λ₂ + g)⁺: −g on an active row, λ₂ on an inactive one.
  for (int j = 0; j < m; ++j)
    ws.psi[n + p + j] = ws.active3(j) ? lambda2[j] - ws.s[j] : lambda2[j];
  if (mu != 0.0) ws.psi += mu * (ws.v - ws.v0);
}

// Ψ at ws.v (against ws.v0 when μ > 0) into ws.psi, and the active sets;
// returns the residual the solve stops on, ‖Ψ‖∞ (at μ = 0: ‖Φ‖∞).
//
// At μ = 0 (the equilibrium) the box's active set is read from the Jacobi-
// scaled step z = ω − diag(Q)⁻¹ ∂L/∂ω instead of ω − ∂L/∂ω: both have the same
// fixed points, and a Newton step on a free row is the same whatever the
// row's scale, but the unit step overshoots the box where Q is large (the
// conditioned rows' row_scale² |J|²), so that a warm start from the last tick
// clamped joints that are free and Newton went through a dozen wrong active
// sets. The stopping test stays on the network's own Φ.
double EvalStepResidual(const VelocityQp& qp, double mu, NewtonBuffers* w) {
  NewtonBuffers& ws = *w;
  const int n = qp.num_dofs(), p = qp.num_equalities(), m = 2 * n;
  const auto omega = ws.v.head(n);
  const auto lambda1 = ws.v.segment(n, p);
  const auto lambda2 = ws.v.tail(m);
  ws.eq.noalias() = qp.E * omega;
  ws.eq -= qp.b;  // E ω − b = −Φ2
  ws.eq_minus_l1 = ws.eq - lambda1;
  ws.grad = qp.c + qp.rho * omega;  // ∂L/∂ω of (23a)
  ws.grad.noalias() += qp.E.transpose() * ws.eq_minus_l1;
  for (int j = 0; j < m; ++j)  // Gᵀλ₂: most rows are inactive, λ₂ⱼ = 0
    if (lambda2[j] != 0.0) ws.grad += lambda2[j] * qp.G.row(j).transpose();
  if (mu == 0.0)
    ws.z = omega - ws.grad.cwiseProduct(ws.inv_diag);
  else
    ws.z = omega - ws.grad;
  for (int i = 0; i < n; ++i)
    ws.clamp[i] = ws.z[i] <= qp.w_min[i] ? -1 : (ws.z[i] >= qp.w_max[i] ? 1 : 0);
  ws.s = lambda2 - qp.h;
  ws.s.noalias() += qp.G * omega;
  ws.active3 = ws.s.array() > 0.0;
  FillStepRhs(qp, mu, &ws);
  if (mu != 0.0) return ws.psi.lpNorm<Eigen::Infinity>();
  // ‖Φ‖∞ with Φ1 = ω − P_Ω(ω − ∂L/∂ω).
  double norm = ws.psi.tail(p + m).lpNorm<Eigen::Infinity>();
  for (int i = 0; i < n; ++i)
    norm = std::max(norm, std::abs(omega[i] -
                                   std::clamp(omega[i] - ws.grad[i],
                                              qp.w_min[i], qp.w_max[i])));
  return norm;
}

// The Newton step J Δ = Ψ reduced by its structure: a clamped joint's and an
// inactive row's unknowns are read off their rows ((1 + μ)Δ = Ψ); the free
// joints x, the equality duals and the active rows' duals y solve
//   H x − Cᵀ y = r_F,  C x + μ y = r₂,  H = μI + Q_FF,  C = [E_F ; −G_AF],
// by Cholesky factors of H and of the Schur complement S = C H⁻¹ Cᵀ + μI.
// False where H or S is not positive definite (ρ = μ = 0, or dependent
// rows): the caller takes the full system then.
bool SolveReducedStep(const VelocityQp& qp, double mu, NewtonBuffers* w) {
  NewtonBuffers& ws = *w;
  const int n = qp.num_dofs(), p = qp.num_equalities(), m = 2 * n;
  int nf = 0, na = 0;
  for (int i = 0; i < n; ++i)
    if (ws.free1(i)) ws.idx_free[nf++] = i;
  for (int j = 0; j < m; ++j)
    if (ws.active3(j)) ws.idx_active[na++] = j;
  const int k = p + na;
  // Directly known parts of the step.
  for (int i = 0; i < n; ++i)
    ws.step[i] = ws.free1(i) ? 0.0 : ws.psi[i] / (1.0 + mu);
  for (int j = 0; j < m; ++j)
    ws.step[n + p + j] = ws.active3(j) ? 0.0 : ws.psi[n + p + j] / (1.0 + mu);
  const auto d_omega = ws.step.head(n);   // clamped entries only, so far
  const auto d_lambda2 = ws.step.tail(m);  // inactive entries only, so far
  // r_F = Ψ_F − Q_F· Δω_clamped − G_·Fᵀ Δλ₂_inactive.
  // (Both steps are sparse: a few clamped joints, a few nonzero duals.)
  ws.t.setZero();
  for (int i = 0; i < n; ++i)
    if (d_omega[i] != 0.0) ws.t += d_omega[i] * ws.Q.col(i);
  for (int j = 0; j < m; ++j)
    if (d_lambda2[j] != 0.0) ws.t += d_lambda2[j] * qp.G.row(j).transpose();
  auto H = ws.H.topLeftCorner(nf, nf);
  auto Ct = ws.Ct.topLeftCorner(nf, k);
  auto rF = ws.rF.head(nf);
  auto r2 = ws.r2.head(k);
  for (int a = 0; a < nf; ++a) {
    const int i = ws.idx_free[a];
    rF[a] = ws.psi[i] - ws.t[i];
    for (int b = 0; b < nf; ++b) H(a, b) = ws.Q(i, ws.idx_free[b]);
    H(a, a) += mu;
    for (int r = 0; r < p; ++r) Ct(a, r) = qp.E(r, i);
    for (int r = 0; r < na; ++r) Ct(a, p + r) = -qp.G(ws.idx_active[r], i);
  }
  // r₂ = Ψ₂ − C_clamped Δω_clamped, rows (eq; active).
  ws.eq_step.setZero();
  ws.g_step.setZero();
  for (int i = 0; i < n; ++i) {
    if (d_omega[i] == 0.0) continue;
    ws.eq_step += d_omega[i] * qp.E.col(i);
    ws.g_step += d_omega[i] * qp.G.col(i);
  }
  for (int r = 0; r < p; ++r) r2[r] = ws.psi[n + r] - ws.eq_step[r];
  for (int r = 0; r < na; ++r) {
    const int j = ws.idx_active[r];
    r2[p + r] = ws.psi[n + p + j] + ws.g_step[j];
  }
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt_h(H);
  if (llt_h.info() != Eigen::Success) return false;
  // W = L⁻¹ Cᵀ, S = Wᵀ W + μI; H⁻¹ = L⁻ᵀ L⁻¹.
  llt_h.matrixL().solveInPlace(Ct);
  auto S = ws.S.topLeftCorner(k, k);
  S.noalias() = Ct.transpose().lazyProduct(Ct);
  S.diagonal().array() += mu;
  llt_h.matrixL().solveInPlace(rF);  // L⁻¹ r_F
  r2.noalias() -= Ct.transpose() * rF;  // r₂ − C H⁻¹ r_F
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt_s(S);
  if (llt_s.info() != Eigen::Success) return false;
  llt_s.solveInPlace(r2);  // y
  rF.noalias() += Ct * r2;  // L⁻¹(r_F + Cᵀ y)
  llt_h.matrixL().transpose().solveInPlace(rF);  // x
  for (int a = 0; a < nf; ++a) ws.step[ws.idx_free[a]] = rF[a];
  for (int r = 0; r < p; ++r) ws.step[n + r] = r2[r];
  for (int r = 0; r < na; ++r) ws.step[n + p + ws.idx_active[r]] = r2[p + r];
  return ws.step.allFinite();
}

// The full system, where the reduced one does not apply: LU first (the
// common, nonsingular case); where the Jacobian is singular (the literal rows
// are rank-deficient, or clamped joints overdetermine ω) the rank-revealing
// least-squares step instead.
void SolveFullStep(const VelocityQp& qp, double mu, NewtonBuffers* w) {
  NewtonBuffers& ws = *w;
  CalcStepJacobian(qp, ws, mu, &ws.jac);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(ws.jac);
  ws.step = lu.solve(ws.psi);
  if (ws.step.allFinite() &&
      (ws.jac * ws.step - ws.psi).lpNorm<Eigen::Infinity>() <=
          1e-9 * (1.0 + ws.psi.lpNorm<Eigen::Infinity>()))
    return;
  ws.step = ws.jac.completeOrthogonalDecomposition().solve(ws.psi);
}

void LoadState(const RnnState& xi, Eigen::VectorXd* v) {
  const Eigen::Index n = xi.omega.size(), p = xi.lambda1.size();
  v->head(n) = xi.omega;
  v->segment(n, p) = xi.lambda1;
  v->tail(xi.lambda2.size()) = xi.lambda2;
}

void StoreState(const Eigen::VectorXd& v, int n, int p, RnnState* xi) {
  xi->omega = v.head(n);
  xi->lambda1 = v.segment(n, p);
  xi->lambda2 = v.tail(2 * n);
}

// Semismooth Newton on Ψ = 0 from `start`. Returns true when ‖Ψ‖∞ ≤ tolerance.
// `out` may be `start` or `xi0`: both are read before it is written.
bool SolveNewton(const VelocityQp& qp, const RnnState& xi0,
                 const RnnState& start, double mu, const RnnOptions& options,
                 NewtonBuffers* w, RnnState* out, int* iterations) {
  NewtonBuffers& ws = *w;
  const int n = qp.num_dofs(), p = qp.num_equalities();
  if (mu != 0.0) LoadState(xi0, &ws.v0);
  LoadState(start, &ws.v);
  ws.solved_norm = std::numeric_limits<double>::quiet_NaN();
  double best = std::numeric_limits<double>::infinity();
  int stalled = 0;
  bool solved = false;
  for (int it = 0; it <= options.max_newton_iterations; ++it) {
    const double norm = EvalStepResidual(qp, mu, &ws);
    if (!ws.psi.allFinite()) break;
    if (norm <= options.kkt_tolerance) {
      solved = true;
      if (mu == 0.0) ws.solved_norm = norm;
      break;
    }
    // The first step of an equilibrium solve takes the last equilibrium's
    // active sets: the warm start's stale duals misread a weakly active
    // bound, and a wrong free set sends the null-space motion (curvature ρ)
    // far out of the box.
    if (it == 0 && mu == 0.0 && ws.has_last) {
      ws.clamp = ws.last_clamp;
      ws.active3 = ws.last_active3;
      FillStepRhs(qp, mu, &ws);
    }
    // Φ is piecewise linear: a step that does not shrink Ψ means the active
    // set cycles or the Jacobian is singular there; give up early.
    stalled = norm >= 0.999 * best ? stalled + 1 : 0;
    best = std::min(best, norm);
    if (it == options.max_newton_iterations || stalled >= 3) break;
    ++*iterations;
    if (!SolveReducedStep(qp, mu, &ws)) SolveFullStep(qp, mu, &ws);
    ws.v -= ws.step;
    if (mu == 0.0) {
      // Back onto Ω and λ₂ ≥ 0, where the equilibrium is: the projection
      // only brings an iterate nearer to it. Without it a step from a wrong
      // free set lands far outside the box, clamps more joints than (20b)
      // leaves free, and the next system is singular.
      ws.v.head(n) = ws.v.head(n).cwiseMax(qp.w_min).cwiseMin(qp.w_max);
      ws.v.tail(2 * n) = ws.v.tail(2 * n).cwiseMax(0.0);
    }
  }
  if (mu == 0.0) {
    ws.has_last = solved;
    if (solved) {
      ws.last_clamp = ws.clamp;
      ws.last_active3 = ws.active3;
    }
  }
  StoreState(ws.v, n, p, out);
  return solved;
}

// Bounds may be infinite (no bound); everything else must be finite.
// (One comparison per entry: NaN fails both tests; Eigen's allFinite()
// subtracts the matrix from itself first.)
bool AllFinite(const VelocityQp& qp) {
  auto finite = [](const auto& x) {
    return (x.array().abs() <= std::numeric_limits<double>::max()).all();
  };
  auto no_nan = [](const Eigen::VectorXd& v) {
    return (v.array() == v.array()).all();
  };
  return finite(qp.c) && finite(qp.E) && finite(qp.b) &&
         std::isfinite(qp.rho) && no_nan(qp.w_min) && no_nan(qp.w_max) &&
         finite(qp.G) && no_nan(qp.h);
}

// A start state of the right sizes, finite, with λ₂ ≥ 0 (in place).
void Sanitize(const VelocityQp& qp, RnnState* s) {
  const int n = qp.num_dofs(), p = qp.num_equalities();
  if (s->omega.size() != n || !s->omega.allFinite()) s->omega.setZero(n);
  if (s->lambda1.size() != p || !s->lambda1.allFinite()) s->lambda1.setZero(p);
  if (s->lambda2.size() != 2 * n || !s->lambda2.allFinite())
    s->lambda2.setZero(2 * n);
  s->lambda2 = s->lambda2.cwiseMax(0.0);
}

// One backward-Euler step of length Δt = ε/μ; where Newton cannot solve it,
// two steps of Δt/2 instead (μ doubles, and the step's Jacobian is closer to
// μI), down to Δt/2¹⁰.
// `out` may be `xi`.
bool StepImplicitSplitting(const VelocityQp& qp, const RnnState& xi, double mu,
                           const RnnOptions& options, int depth,
                           NewtonBuffers* ws, RnnState* out, int* iterations) {
  if (depth == 0) ws->warm = xi;  // the step's start, kept if Newton fails
  const RnnState& start = depth == 0 ? ws->warm : xi;
  if (SolveNewton(qp, start, start, mu, options, ws, out, iterations))
    return true;
  if (depth >= 10) return false;
  RnnState from = start, half;
  return StepImplicitSplitting(qp, from, 2 * mu, options, depth + 1, ws, &half,
                               iterations) &&
         StepImplicitSplitting(qp, half, 2 * mu, options, depth + 1, ws, out,
                               iterations);
}

// The equilibrium Φ = 0. Fast path: Newton from the warm start (one or two
// iterations on most ticks). Where Newton stalls (Φ's Jacobian is singular
// when the clamped joints and (20b) overdetermine ω), the network is
// integrated with implicit steps of growing length: a step with μ > 0 has a
// nonsingular Jacobian, and as Δt → ∞ (μ → 0) the step lands on the
// equilibrium.
// `out` may be `warm`.
bool SolveEquilibrium(const VelocityQp& qp, const RnnState& warm,
                      const RnnOptions& options, NewtonBuffers* ws,
                      RnnState* out, int* iterations) {
  ws->warm = warm;  // kept for the slow path if Newton fails
  if (SolveNewton(qp, ws->warm, ws->warm, 0.0, options, ws, out, iterations))
    return true;
  RnnState xi = ws->warm;
  // μ starts at the curvature scale ‖Q‖ (a step then contracts) and shrinks
  // after each accepted step; a step Newton cannot solve is retried shorter.
  double mu = options.proximal_mu * std::max(1.0, qp.rho + qp.E.squaredNorm());
  for (int k = 0; k < options.max_proximal_steps; ++k) {
    RnnState next;
    if (SolveNewton(qp, xi, xi, mu, options, ws, &next, iterations)) {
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
// ω = 0, state reset), bounds repaired (in the workspace's copy, only where
// they cross), a start state of the right sizes. The QP to solve, or nullptr.
const VelocityQp* PrepareSolve(const VelocityQp& qp_in, NewtonBuffers* ws,
                               RnnState* xi, RnnSummary* summary) {
  *summary = RnnSummary{};
  if (!AllFinite(qp_in)) {
    *xi = RnnState::Zero(qp_in.num_dofs(), qp_in.num_equalities());
    summary->status = SolveStatus::kNonFinite;
    summary->message = "non-finite QP data; omega = 0";
    return nullptr;
  }
  const VelocityQp* qp = &qp_in;
  bool crossed = false;
  for (int i = 0; i < qp_in.num_dofs(); ++i)
    crossed |= qp_in.w_min[i] > qp_in.w_max[i];
  if (crossed) {
    ws->repaired = qp_in;
    summary->bounds_repaired = RepairBounds(&ws->repaired);
    qp = &ws->repaired;
  }
  Sanitize(*qp, xi);
  ws->Prepare(*qp);
  return qp;
}

// ‖Φ‖∞ at ξ, through the workspace (prepared for qp).
double CalcKktResidual(const VelocityQp& qp, const RnnState& xi,
                       NewtonBuffers* ws) {
  LoadState(xi, &ws->v);
  return EvalStepResidual(qp, 0.0, ws);
}

// Whether anything moved.
bool ClampToBox(const VelocityQp& qp, Eigen::VectorXd* omega) {
  bool moved = false;
  for (int i = 0; i < omega->size(); ++i) {
    const double c = std::clamp((*omega)[i], qp.w_min[i], qp.w_max[i]);
    moved |= c != (*omega)[i];
    (*omega)[i] = c;
  }
  return moved;
}

}  // namespace

void StepRnnImplicit(const VelocityQp& qp_in, double mu,
                     const RnnOptions& options, RnnWorkspace* workspace,
                     RnnState* xi, RnnSummary* summary) {
  RequireValid(options);
  NewtonBuffers* ws = &workspace->buffers();
  const VelocityQp* qp = PrepareSolve(qp_in, ws, xi, summary);
  if (!qp) return;
  const bool ok = StepImplicitSplitting(*qp, *xi, mu, options, 0, ws, xi,
                                        &summary->iterations);
  ClampToBox(*qp, &xi->omega);
  summary->status = ok ? SolveStatus::kConverged : SolveStatus::kMaxIterations;
  summary->kkt_residual = CalcKktResidual(*qp, *xi, ws);
}

RnnResult StepRnnImplicit(const VelocityQp& qp, const RnnState& xi, double mu,
                          const RnnOptions& options) {
  RnnWorkspace workspace;
  RnnResult result{xi, {}};
  StepRnnImplicit(qp, mu, options, &workspace, &result.state, &result.summary);
  return result;
}

void SolveRnnEquilibrium(const VelocityQp& qp_in, const RnnOptions& options,
                         RnnWorkspace* workspace, RnnState* xi,
                         RnnSummary* summary) {
  RequireValid(options);
  NewtonBuffers* ws = &workspace->buffers();
  const VelocityQp* qp_ptr = PrepareSolve(qp_in, ws, xi, summary);
  if (!qp_ptr) return;
  const VelocityQp& qp = *qp_ptr;
  RnnSummary& sum = *summary;
  if (SolveEquilibrium(qp, *xi, options, ws, xi, &sum.iterations)) {
    sum.status = SolveStatus::kConverged;
  } else {
    // (20b) and (20c) may be unreachable inside Ω: take the relaxation's ω.
    RnnState relaxed = RnnState::Zero(qp.num_dofs(), qp.num_equalities());
    relaxed.omega = ws->warm.omega;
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
    if (soft_ok) *xi = relaxed;
    ws->solved_norm = std::numeric_limits<double>::quiet_NaN();
    std::ostringstream msg;
    msg << (infeasible ? "constraints unreachable inside the bounds"
                       : "no KKT point found")
        << "; |E w - b|_inf = " << eq_residual
        << ", max g(w) = " << g_violation;
    sum.message = msg.str();
  }
  // The residual Newton stopped on is the state's, unless the state moved.
  const bool moved = ClampToBox(qp, &xi->omega);
  sum.kkt_residual = !moved && !std::isnan(ws->solved_norm)
                         ? ws->solved_norm
                         : CalcKktResidual(qp, *xi, ws);
}

RnnResult SolveRnnEquilibrium(const VelocityQp& qp, const RnnState& xi,
                              const RnnOptions& options) {
  RnnWorkspace workspace;
  RnnResult result{xi, {}};
  SolveRnnEquilibrium(qp, options, &workspace, &result.state, &result.summary);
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
  RnnWorkspace workspace;
  RnnState x = xi;
  RnnSummary prepared;
  const VelocityQp* qp_ptr =
      PrepareSolve(qp_in, &workspace.buffers(), &x, &prepared);
  if (!qp_ptr) {
    flow.state = x;
    flow.omega_mean = Eigen::VectorXd::Zero(n);
    flow.status = SolveStatus::kNonFinite;
    return flow;
  }
  const VelocityQp& qp = *qp_ptr;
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

}  // namespace mfstudy::control
