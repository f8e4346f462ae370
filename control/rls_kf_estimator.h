#pragma once

#include <Eigen/Core>

#include "control/kf_estimator.h"

namespace mfstudy::control {

struct RlsOptions {
  /// λ ∈ (0, 1]: a sample's weight falls by λ each tick, so the estimate
  /// remembers about 1/(1 − λ) ticks (λ = 1: everything).
  double forgetting{0.999};
  /// Forgetting stops while trace(P) exceeds this times its prior's, so that
  /// P cannot grow without bound in a direction the samples do not excite.
  double max_covariance_growth{1e6};
  /// The information matrix's reciprocal condition below which the samples
  /// count as not exciting.
  double min_excitation{1e-8};
  /// Covariance resetting (0: off): a sample whose prediction error exceeds
  /// this [N] starts the fit anew from the current estimate with the prior's
  /// covariance, forgetting every earlier sample. Without it the samples of
  /// an old material and a new one make one line, whose slope can be far
  /// off, even negative, for about a memory after a step.
  double reset_innovation_N{0};

  /// False, with the rule broken in `why`, unless every option is in range.
  bool IsValid(std::string* why) const;
};

/// Recursive least squares with exponential forgetting on F = k_f·d + b,
/// θ = [k_f, b], φ = [d, 1]:
///   K = P φ / (λ + φᵀ P φ),  θ ← θ + K (F − φᵀ θ),  P ← (P − K φᵀ P) / λ.
/// The claimed deviation of k_f is √(σ̂² P₀₀), σ̂² the residuals' variance,
/// weighted as the samples are.
class RlsKfEstimator : public KfEstimator {
 public:
  RlsKfEstimator(const KfPrior& prior, const RlsOptions& options);
  const KfEstimate& Update(const ContactSample& sample) override;
  const KfEstimate& estimate() const override { return estimate_; }
  /// How many times the covariance was reset.
  int resets() const { return resets_; }

 private:
  RlsOptions options_;
  Eigen::Vector2d theta_;
  Eigen::Matrix2d P_, P_prior_, information_;
  int resets_{0};
  double prior_trace_;
  // The residuals' weighted sum of squares and weight.
  double residual_ss_{0}, weight_{0};
  KfEstimate estimate_;
};

}  // namespace mfstudy::control
