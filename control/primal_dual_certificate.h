#pragma once

// clang-format off
// A certificate of one tick's command from the network's own variables, in
// plain double precision with an explicit rounding allowance (docs/controller.md,
// "The certificate").
//
// The QP (20) with the damping ρ > 0 has the objective
//   f(ω) = cᵀω + ½‖Eω − b‖² + ½ρ‖ω‖²,   ∇²f = Q = ρI + EᵀE ⪰ ρI.
// Given the command ω̂ and duals λ₁ (free), λ₂ ≥ 0 and box duals μ ≥ 0 (chosen
// here from the gradient), the Lagrangian
//   L(ω) = f(ω) − λ₁ᵀ(Eω − b) + λ₂ᵀ(Gω − h) + μ_hiᵀ(ω − ω_max) + μ_loᵀ(ω_min − ω)
// has the gradient r = ∇L(ω̂) at ω̂. Move each constraint's boundary by the
// least amount that makes ω̂ feasible and every used dual complementary
// (b' = Eω̂; h'ⱼ = Gⱼω̂ where λ₂ⱼ is used; a box bound onto ω̂ where its dual is
// used): ω̂ is feasible for that perturbed QP and, by weak duality and
// ρ-strong convexity,
//   f(ω̂) − f*' ≤ ‖r‖²/(2ρ),   ‖ω̂ − ω*'‖₂ ≤ ‖r‖₂/ρ.
// A move is measured as a distance in ω: |Δ_k|/‖row_k‖₂ for a row, |Δ| for a
// box bound [rad/s]. Both results are upper bounds after rounding: every
// computed quantity is enlarged by γ_K times the sum of the magnitudes it was
// formed from (Higham's bound for dot products).
// clang-format on

#include <Eigen/Core>

#include "control/motion_force_qp.h"

namespace mfstudy::control {

struct PrimalDualCertificate {
  /// The largest move of a constraint's boundary, as a distance in ω, that
  /// makes ω̂ feasible and its used duals complementary [rad/s]; +inf when no
  /// finite move does (a zero row with b ≠ 0, h = −inf).
  double constraint_move{0.0};
  /// ‖ω̂ − ω*'‖₂ ≤ this for the optimum ω*' of the perturbed QP [rad/s]; +inf
  /// when ρ = 0 (no strong convexity).
  double distance_bound{0.0};
  /// ‖∇L(ω̂)‖₂ after the box duals, rounding included.
  double stationarity{0.0};
};

/// The certificate of ω̂ with the duals (λ₁, λ₂) of (20b), (20c). λ₂ < 0 is
/// taken as 0; an inequality (a row of (20c), a box bound) is taken as active,
/// its dual used, only if making it complementary moves it by at most
/// `max_move` [rad/s], else its dual is dropped (any λ₂ ≥ 0 is a dual). Sizes
/// must match the QP (else +inf everywhere). `perturbed` (optional): the
/// perturbed QP rounded to double, the one `distance_bound` is about.
PrimalDualCertificate CalcPrimalDualCertificate(
    const VelocityQp& qp, const Eigen::VectorXd& omega,
    const Eigen::VectorXd& lambda1, const Eigen::VectorXd& lambda2,
    double max_move, VelocityQp* perturbed = nullptr);

}  // namespace mfstudy::control
