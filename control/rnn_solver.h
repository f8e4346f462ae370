#pragma once

// clang-format off
// The projection recurrent neural network (23) that solves the QP (20), with
// the sign fix of (23c) (docs/controller.md) and the damping ρω inside ∂L/∂ω:
//
//   ε ω̇  = −ω + P_Ω(ω − ∂L/∂ω)                                    (23a)
//   ε λ̇₁ = b − E ω                                                 (23b)
//   ε λ̇₂ = −λ₂ + (λ₂ + g(ω))⁺                                      (23c) fixed sign
//   ∂L/∂ω = c + ρω + Eᵀ(E ω − b) − Eᵀ λ₁ + Gᵀ λ₂
//
// Its equilibria are exactly the KKT points of (20): writing the natural map
//   Φ(ξ) = [ω − P_Ω(ω − ∂L/∂ω) ; b − E ω ; λ₂ − (λ₂ + g(ω))⁺ ],  ξ = (ω, λ₁, λ₂),
// the network reads ε ξ̇ = D Φ(ξ) with D = diag(−I, I, −I), and Φ(ξ) = 0 is KKT.
//
// Discretisation (docs/controller.md): one backward-Euler step of size Δt solves
//   μ (ξ⁺ − ξ) + D Φ(ξ⁺) = 0,  μ = ε/Δt,
// by semismooth Newton (Φ is piecewise linear, so Newton ends in finitely many
// steps once the active set is right). μ → 0 (Δt → ∞) is the equilibrium
// itself: the `converged` mode solves Φ = 0 each tick, warm-started from the
// previous tick's state. Backward Euler is unconditionally stable, so the
// network's fast mode (rate ≈ k_f²|J|²/ε in the literal form) costs nothing.
// The plain explicit Euler step of (23) is kept as the literal baseline.
// clang-format on

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>

#include "control/motion_force_qp.h"

namespace mfstudy::control {

/// The network's neurons, carried from tick to tick (Remark 3: 2m + 3n in the
/// literal form; m + 3n in the conditioned one).
struct RnnState {
  Eigen::VectorXd omega;    ///< n [rad/s]
  Eigen::VectorXd lambda1;  ///< p, dual of (20b)
  Eigen::VectorXd lambda2;  ///< 2n, dual of (20c), ≥ 0
  static RnnState Zero(int n, int p);
};

enum class SolveStatus {
  /// KKT residual ≤ tolerance.
  kConverged,
  /// Iteration budget spent; best iterate returned.
  kMaxIterations,
  /// E ω = b cannot hold inside Ω and g ≤ 0: least-squares ω returned.
  kInfeasible,
  /// NaN/Inf in the QP data: ω = 0 returned, state reset.
  kNonFinite,
  /// The network read mid-flow (the sampled and continuous modes): its
  /// updates or its flow went as they should, but its state is not at the
  /// equilibrium (KKT residual above tolerance).
  kSampled,
  /// A closed-form command (JMPI's pseudo-inverse): nothing iterated, so
  /// nothing converged; it does not see the QP's inequalities.
  kDirect,
};
/// How many SolveStatus values there are (for counters indexed by status).
inline constexpr int kNumSolveStatus = 6;
std::string_view ToString(SolveStatus status);

struct RnnOptions {
  /// Tolerance on ‖Φ‖∞.
  double kkt_tolerance{1e-10};
  int max_newton_iterations{30};
  /// Implicit network steps when Newton on Φ = 0 stalls.
  int max_proximal_steps{400};
  /// First μ = ε/Δt of those steps, relative to ‖Q‖.
  double proximal_mu{1.0};
  /// Weight of ‖Eω − b‖² in the least-squares fallback.
  double infeasible_penalty{1e3};

  /// Ceres-style check, used by the study reader and by the solvers: false
  /// with "key: rule" in *error.
  bool IsValid(std::string* error) const;
};

struct RnnSummary {
  SolveStatus status{SolveStatus::kMaxIterations};
  /// Newton iterations in all.
  int iterations{0};
  /// ‖Φ‖∞ at the returned state.
  double kkt_residual{0.0};
  /// ω_min > ω_max somewhere; set to the speed bound.
  bool bounds_repaired{false};
  /// Why the solve did not converge (empty when it did).
  std::string message;
};

struct RnnResult {
  RnnState state;  ///< network state after the solve (ω inside Ω)
  RnnSummary summary;
};

/// ε ξ̇ of (23), split in the three blocks.
RnnState CalcRnnDerivative(const VelocityQp& qp, const RnnState& xi,
                           double eps);

/// ‖Φ(ξ)‖∞, the distance from KKT of (20).
double CalcKktResidual(const VelocityQp& qp, const RnnState& xi);

/// Repairs crossed bounds (a joint beyond its limit with a slower escape
/// bound): ω_max = ω_min there, so the joint returns at the speed limit.
bool RepairBounds(VelocityQp* qp);

/// The buffers of the network's Newton solves, sized on first use for a QP's
/// (n, p) and reused: with one per controller, a tick's solve allocates
/// nothing on its fast path (Newton from the warm start). Not shared between
/// threads.
class RnnWorkspace {
 public:
  RnnWorkspace();
  ~RnnWorkspace();
  RnnWorkspace(RnnWorkspace&&) noexcept;
  RnnWorkspace& operator=(RnnWorkspace&&) noexcept;
  struct Buffers;
  Buffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<Buffers> buffers_;
};

/// One backward-Euler step μ(ξ⁺ − ξ) + DΦ(ξ⁺) = 0 of the network; μ = ε/Δt ≥ 0.
/// ξ in `xi` is replaced by ξ⁺.
void StepRnnImplicit(const VelocityQp& qp, double mu, const RnnOptions& options,
                     RnnWorkspace* workspace, RnnState* xi,
                     RnnSummary* summary);
/// The same with a workspace of its own.
RnnResult StepRnnImplicit(const VelocityQp& qp, const RnnState& xi, double mu,
                          const RnnOptions& options);

/// The `converged` mode: the network's equilibrium, warm-started from `xi`
/// and written there.
void SolveRnnEquilibrium(const VelocityQp& qp, const RnnOptions& options,
                         RnnWorkspace* workspace, RnnState* xi,
                         RnnSummary* summary);
/// The same with a workspace of its own.
RnnResult SolveRnnEquilibrium(const VelocityQp& qp, const RnnState& xi,
                              const RnnOptions& options);

/// Result of integrating the network over one control tick.
struct RnnFlow {
  /// ξ(T).
  RnnState state;
  /// (1/T)∫ω dt over the tick: what a held command must be.
  Eigen::VectorXd omega_mean;
  /// Active-set switches located inside the tick.
  int region_changes{0};
  /// kConverged once the flow reached T; kMaxIterations if it needed more than
  /// max_pieces pieces (ξ and ∫ω up to where it stopped).
  SolveStatus status{SolveStatus::kMaxIterations};
};

/// The `continuous` mode: integrates ε ξ̇ = DΦ(ξ) over [0, T] with the QP data
/// held. Φ is affine between active-set switches, so each piece is solved
/// exactly with a matrix exponential; switches are located by bisection to
/// 1e-12 T. `max_substep_s` bounds how far the flow runs before the active set
/// is checked again (a switch and its reversal inside one substep would be
/// missed); at most `max_pieces` affine pieces are integrated per call.
RnnFlow IntegrateRnnExactly(const VelocityQp& qp, const RnnState& xi,
                            double eps, double T, double max_substep_s,
                            int max_pieces = 100000);

}  // namespace mfstudy::control
