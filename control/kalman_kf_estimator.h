#pragma once

#include <Eigen/Core>

#include "control/kf_estimator.h"

namespace mfstudy::control {

struct KalmanOptions {
  /// The random walk the parameters are modelled to take: standard deviation
  /// of their change over one second.
  double k_f_walk_N_per_m_per_sqrt_s{100};
  double offset_walk_N_per_sqrt_s{0.01};
  /// The force sensor's noise (one standard deviation).
  double force_sd_N{0.05};

  bool IsValid(std::string* why) const;
};

/// A Kalman filter on θ = [k_f, b] with a random-walk model, measuring
/// F = φᵀ θ + v, φ = [d, 1]:
///   P ← P + Q dt;  K = P φ / (φᵀ P φ + r²);  θ ← θ + K (F − φᵀ θ);
///   P ← (I − K φᵀ) P.
/// The claimed deviation of k_f is √P₀₀.
class KalmanKfEstimator : public KfEstimator {
 public:
  /// `tick_s`: the time between samples [s].
  KalmanKfEstimator(const KfPrior& prior, const KalmanOptions& options,
                    double tick_s);
  const KfEstimate& Update(const ContactSample& sample) override;
  const KfEstimate& estimate() const override { return estimate_; }

 private:
  KalmanOptions options_;
  Eigen::Vector2d theta_;
  Eigen::Matrix2d P_, Q_;
  DepthRange depths_;
  KfEstimate estimate_;
};

}  // namespace mfstudy::control
