#include "control/adaptive_kf_estimator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mfstudy::control {

bool AdaptiveOptions::IsValid(std::string* why) const {
  for (double v : {gain_k_per_s, gain_offset_per_s, depth_scale_m})
    if (!(v > 0) || !std::isfinite(v))
      return Broken(why, "the gains and depth_scale_m must be > 0 and finite");
  return true;
}

AdaptiveKfEstimator::AdaptiveKfEstimator(const KfPrior& prior,
                                         const AdaptiveOptions& options,
                                         double tick_s)
    : options_(options), tick_s_(tick_s) {
  std::string why;
  if (!options.IsValid(&why))
    throw std::invalid_argument("adaptive estimator: " + why);
  if (!(tick_s > 0))
    throw std::invalid_argument("adaptive estimator: tick_s must be > 0");
  theta_ << prior.k_f_N_per_m * options.depth_scale_m, 0;
  estimate_ = {prior.k_f_N_per_m, 0, std::numeric_limits<double>::quiet_NaN(),
               EstimatorStatus::kPrior};
}

const KfEstimate& AdaptiveKfEstimator::Update(const ContactSample& s) {
  if (!(s.depth_m > 0) || !std::isfinite(s.force_N)) return estimate_;
  const double d0 = options_.depth_scale_m, dt = tick_s_;
  const Eigen::Vector2d phi(s.depth_m / d0, 1.0);
  const Eigen::Vector2d gamma(options_.gain_k_per_s,
                              options_.gain_offset_per_s);
  const double e = s.force_N - phi.dot(theta_);
  const Eigen::Vector2d g = gamma.cwiseProduct(phi);
  theta_ += dt * g * e / (1 + dt * phi.dot(g));
  depths_.Add(s.depth_m);
  // As for the Kalman filter: the depth must have varied by a tenth of its
  // scale for k_f to separate from the offset.
  const bool exciting = depths_.span_m() > 0.1 * d0;
  estimate_ = {
      theta_(0) / d0, theta_(1), std::numeric_limits<double>::quiet_NaN(),
      exciting ? EstimatorStatus::kTracking : EstimatorStatus::kNotExciting};
  return estimate_;
}

}  // namespace mfstudy::control
