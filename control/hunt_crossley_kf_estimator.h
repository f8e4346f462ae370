#pragma once

#include <Eigen/Core>

#include "control/kf_estimator.h"

namespace mfstudy::control {

struct HuntCrossleyOptions {
  /// The prior of the exponent n and its standard deviation.
  double exponent{1.5};
  double exponent_sd{0.5};
  /// The prior's standard deviation of the damping force per unit depth
  /// rate at the depth scale, C = c d₀ⁿ [N s/m] (its mean is 0).
  double damping_sd_Ns_per_m{10};
  /// d₀ [m]: depths are measured in units of it, and the prior's k_f is the
  /// tangent stiffness at d₀.
  double depth_scale_m{1e-3};
  /// λ of both stages, as in RlsOptions.
  double forgetting{0.999};
  double max_covariance_growth{1e6};
  /// The depth's relative range below which the samples count as not
  /// exciting (k and n cannot be told apart at one depth).
  double min_relative_depth_span{0.05};
  /// Covariance resetting of both stages, as RlsOptions::reset_innovation_N.
  double reset_innovation_N{0};

  /// The exponent's prior within the contact laws' range
  /// (model::kMinHuntCrossleyExponent..kMaxHuntCrossleyExponent).
  bool IsValid(std::string* why) const;
};

/// Real-time Hunt–Crossley identification, F = k δⁿ + c δⁿ δ̇, in two
/// recursive least-squares stages with forgetting that feed each other
/// every sample (the "double-stage" idea of Haddadi and Hashtrudi-Zaad):
/// with s = δ/d₀, K = k d₀ⁿ, C = c d₀ⁿ,
///   stage 1, linear in [K, C] at the current n̂:  F = [sⁿ̂, sⁿ̂ δ̇] · [K, C],
///   stage 2, linear in n at the new K̂, Ĉ:        ln F − ln(K̂ + Ĉ δ̇) = n ln s,
/// n̂ kept within the contact laws' range of exponents [0.5, 3]. The controller's force row needs the local
/// slope of the force in depth, so the estimate is the tangent stiffness
/// at the last depth, k_f = ∂F/∂δ = n̂ K̂ sⁿ̂⁻¹ / d₀ (offset 0), its claimed
/// deviation propagated from both stages' covariances, each scaled by its
/// residuals' weighted variance.
class HuntCrossleyKfEstimator : public KfEstimator {
 public:
  HuntCrossleyKfEstimator(const KfPrior& prior,
                          const HuntCrossleyOptions& options);
  const KfEstimate& Update(const ContactSample& sample) override;
  const KfEstimate& estimate() const override { return estimate_; }
  int resets() const { return resets_; }

  /// k [N/mⁿ], c [N s/mⁿ⁺¹] and n as estimated.
  double stiffness() const;
  double damping() const;
  double exponent() const { return n_; }

 private:
  HuntCrossleyOptions options_;
  // Stage 1: θ = [K, C], its covariance and residuals.
  Eigen::Vector2d theta_;
  Eigen::Matrix2d P_, P_prior_;
  double prior_trace_;
  int resets_{0};
  double ss1_{0}, weight1_{0};
  // Stage 2: n, its variance and residuals.
  double n_, p_n_, prior_p_n_;
  double ss2_{0}, weight2_{0};
  DepthRange depths_;
  KfEstimate estimate_;
};

}  // namespace mfstudy::control
