#include "control/hunt_crossley_kf_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/contact_law.h"

namespace mfstudy::control {
namespace {

// The residuals' weighted variance with `unknowns` parameters (NaN while
// there are too few samples to tell).
double ResidualVariance(double ss, double weight, int unknowns) {
  return weight > unknowns ? ss / (weight - unknowns)
                           : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

bool HuntCrossleyOptions::IsValid(std::string* why) const {
  if (!(forgetting > 0 && forgetting <= 1))
    return Broken(why, "forgetting must be in (0, 1]");
  if (!(exponent >= model::kMinHuntCrossleyExponent &&
        exponent <= model::kMaxHuntCrossleyExponent))
    return Broken(why, "exponent must be in [0.5, 3]");
  for (double v : {depth_scale_m, exponent_sd, damping_sd_Ns_per_m})
    if (!(v > 0) || !std::isfinite(v))
      return Broken(why,
                    "depth_scale_m, exponent_sd and damping_sd_Ns_per_m must "
                    "be > 0 and finite");
  if (!(reset_innovation_N >= 0))
    return Broken(why, "reset_innovation_N must be >= 0");
  return true;
}

HuntCrossleyKfEstimator::HuntCrossleyKfEstimator(
    const KfPrior& prior, const HuntCrossleyOptions& options)
    : options_(options), n_(options.exponent) {
  std::string why;
  if (!options.IsValid(&why))
    throw std::invalid_argument("Hunt-Crossley estimator: " + why);
  // The prior's k_f is the tangent n K / d₀ at s = 1.
  const double d0 = options.depth_scale_m;
  theta_ = {prior.k_f_N_per_m * d0 / n_, 0.0};
  const double sd_K = prior.k_f_sd_N_per_m * d0 / n_;
  P_ = Eigen::Vector2d(sd_K * sd_K, options.damping_sd_Ns_per_m *
                                        options.damping_sd_Ns_per_m)
           .asDiagonal();
  P_prior_ = P_;
  prior_trace_ = P_.trace();
  p_n_ = prior_p_n_ = options.exponent_sd * options.exponent_sd;
  estimate_ = {prior.k_f_N_per_m, 0, prior.k_f_sd_N_per_m,
               EstimatorStatus::kPrior};
}

double HuntCrossleyKfEstimator::stiffness() const {
  return theta_(0) / std::pow(options_.depth_scale_m, n_);
}

double HuntCrossleyKfEstimator::damping() const {
  return theta_(1) / std::pow(options_.depth_scale_m, n_);
}

const KfEstimate& HuntCrossleyKfEstimator::Update(const ContactSample& x) {
  if (!(x.depth_m > 0) || !std::isfinite(x.force_N) ||
      !std::isfinite(x.depth_rate_m_per_s))
    return estimate_;
  const double lambda = options_.forgetting;
  const double s = x.depth_m / options_.depth_scale_m;
  const double log_s = std::log(s);
  depths_.Add(x.depth_m);

  // Stage 1: [K, C] at the current n̂.
  const double sn = std::exp(n_ * log_s);
  const Eigen::Vector2d phi(sn, sn * x.depth_rate_m_per_s);
  if (options_.reset_innovation_N > 0 &&
      std::abs(x.force_N - phi.dot(theta_)) > options_.reset_innovation_N) {
    P_ = P_prior_;
    p_n_ = prior_p_n_;
    ss1_ = weight1_ = ss2_ = weight2_ = 0;
    ++resets_;
  }
  const Eigen::Vector2d Pphi = P_ * phi;
  const Eigen::Vector2d gain = Pphi / (lambda + phi.dot(Pphi));
  theta_ += gain * (x.force_N - phi.dot(theta_));
  P_ -= gain * Pphi.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  if (P_.trace() <= options_.max_covariance_growth * prior_trace_) P_ /= lambda;
  const double r1 = x.force_N - phi.dot(theta_);
  ss1_ = lambda * ss1_ + r1 * r1;
  weight1_ = lambda * weight1_ + 1;

  // Stage 2: n from the logarithms, where they exist.
  const double static_part = theta_(0) + theta_(1) * x.depth_rate_m_per_s;
  if (x.force_N > 0 && static_part > 0) {
    const double y = std::log(x.force_N) - std::log(static_part);
    const double g = p_n_ * log_s / (lambda + log_s * p_n_ * log_s);
    n_ = std::clamp(n_ + g * (y - n_ * log_s), model::kMinHuntCrossleyExponent,
                    model::kMaxHuntCrossleyExponent);
    p_n_ -= g * log_s * p_n_;
    if (p_n_ <= options_.max_covariance_growth * prior_p_n_) p_n_ /= lambda;
    const double r2 = y - n_ * log_s;
    ss2_ = lambda * ss2_ + r2 * r2;
    weight2_ = lambda * weight2_ + 1;
  }

  // The tangent stiffness and its deviation to first order.
  const double d0 = options_.depth_scale_m;
  const double s_n1 = std::exp((n_ - 1) * log_s);
  const double k_f = n_ * theta_(0) * s_n1 / d0;
  const double dk_dK = n_ * s_n1 / d0;
  const double dk_dn = theta_(0) * s_n1 * (1 + n_ * log_s) / d0;
  const double var =
      dk_dK * dk_dK * ResidualVariance(ss1_, weight1_, 2) * P_(0, 0) +
      dk_dn * dk_dn * ResidualVariance(ss2_, weight2_, 1) * p_n_;
  const bool exciting =
      depths_.span_m() > options_.min_relative_depth_span * x.depth_m;
  estimate_ = {
      k_f, 0, std::sqrt(var),
      exciting ? EstimatorStatus::kTracking : EstimatorStatus::kNotExciting};
  return estimate_;
}

}  // namespace mfstudy::control
