#pragma once

#include <Eigen/Core>

#include "control/kf_estimator.h"

namespace mfstudy::control {

struct AdaptiveOptions {
  /// Adaptation gains Γ = diag(γ_k, γ_b) [1/s], for the normalised
  /// regressor (below). The offset's is small: with both fast, the offset
  /// takes up each change of force before k_f can (the depth varies much
  /// less than the force level), and k_f adapts on the slow mode only.
  double gain_k_per_s{200};
  double gain_offset_per_s{1};
  /// The depth [m] and force [N] the regressor is normalised by: φ̄ = [d/d₀,
  /// 1], θ̄ = [k_f d₀, b], so both gains act on forces.
  double depth_scale_m{1e-3};

  bool IsValid(std::string* why) const;
};

/// The indirect adaptive law: the normalised gradient of the prediction
/// error, integrated over each tick,
///   θ̄ ← θ̄ + dt Γ φ̄ e / (1 + φ̄ᵀ Γ φ̄ dt),  e = F − φ̄ᵀ θ̄,
/// stable for any positive gains (the normalisation bounds each step). It
/// claims no uncertainty (NaN).
class AdaptiveKfEstimator : public KfEstimator {
 public:
  /// `tick_s`: the time between samples [s].
  AdaptiveKfEstimator(const KfPrior& prior, const AdaptiveOptions& options,
                      double tick_s);
  const KfEstimate& Update(const ContactSample& sample) override;
  const KfEstimate& estimate() const override { return estimate_; }

 private:
  AdaptiveOptions options_;
  double tick_s_;
  Eigen::Vector2d theta_;  // [k_f d₀, b]
  DepthRange depths_;
  KfEstimate estimate_;
};

}  // namespace mfstudy::control
