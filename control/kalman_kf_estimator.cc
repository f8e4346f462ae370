#include "control/kalman_kf_estimator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mfstudy::control {

bool KalmanOptions::IsValid(std::string* why) const {
  if (!(force_sd_N > 0) || !std::isfinite(force_sd_N))
    return Broken(why, "force_sd_N must be > 0 and finite");
  if (!(k_f_walk_N_per_m_per_sqrt_s >= 0) ||
      !std::isfinite(k_f_walk_N_per_m_per_sqrt_s) ||
      !(offset_walk_N_per_sqrt_s >= 0) ||
      !std::isfinite(offset_walk_N_per_sqrt_s))
    return Broken(why, "the random walks must be >= 0 and finite");
  return true;
}

KalmanKfEstimator::KalmanKfEstimator(const KfPrior& prior,
                                     const KalmanOptions& options,
                                     double tick_s)
    : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("Kalman: " + why);
  if (!(tick_s > 0)) throw std::invalid_argument("Kalman: tick_s must be > 0");
  theta_ = PriorMean(prior);
  P_ = PriorCovariance(prior);
  Q_ = Eigen::Vector2d(std::pow(options.k_f_walk_N_per_m_per_sqrt_s, 2),
                       std::pow(options.offset_walk_N_per_sqrt_s, 2))
           .asDiagonal();
  Q_ *= tick_s;
  estimate_ = {prior.k_f_N_per_m, 0, prior.k_f_sd_N_per_m,
               EstimatorStatus::kPrior};
}

const KfEstimate& KalmanKfEstimator::Update(const ContactSample& s) {
  if (!(s.depth_m > 0) || !std::isfinite(s.force_N)) return estimate_;
  const Eigen::Vector2d phi(s.depth_m, 1.0);
  P_ += Q_;
  const Eigen::Vector2d Pphi = P_ * phi;
  const double r2 = options_.force_sd_N * options_.force_sd_N;
  const Eigen::Vector2d K = Pphi / (phi.dot(Pphi) + r2);
  theta_ += K * (s.force_N - phi.dot(theta_));
  P_ -= K * Pphi.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  // k_f and the offset separate only where the depth has varied: by more
  // than the force noise's worth of depth at the current stiffness.
  depths_.Add(s.depth_m);
  const bool exciting =
      std::abs(theta_(0)) * depths_.span_m() > 3 * options_.force_sd_N;
  estimate_ = {
      theta_(0), theta_(1), std::sqrt(std::max(0.0, P_(0, 0))),
      exciting ? EstimatorStatus::kTracking : EstimatorStatus::kNotExciting};
  return estimate_;
}

}  // namespace mfstudy::control
