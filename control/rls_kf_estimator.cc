#include "control/rls_kf_estimator.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mfstudy::control {

bool RlsOptions::IsValid(std::string* why) const {
  if (!(forgetting > 0 && forgetting <= 1))
    return Broken(why, "forgetting must be in (0, 1]");
  if (!(max_covariance_growth >= 1))
    return Broken(why, "max_covariance_growth must be >= 1");
  if (!(min_excitation >= 0)) return Broken(why, "min_excitation must be >= 0");
  if (!(reset_innovation_N >= 0))
    return Broken(why, "reset_innovation_N must be >= 0");
  return true;
}

RlsKfEstimator::RlsKfEstimator(const KfPrior& prior, const RlsOptions& options)
    : options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("RLS: " + why);
  theta_ = PriorMean(prior);
  P_ = P_prior_ = PriorCovariance(prior);
  prior_trace_ = P_.trace();
  information_.setZero();
  estimate_ = {prior.k_f_N_per_m, 0, prior.k_f_sd_N_per_m,
               EstimatorStatus::kPrior};
}

const KfEstimate& RlsKfEstimator::Update(const ContactSample& s) {
  if (!(s.depth_m > 0) || !std::isfinite(s.force_N)) return estimate_;
  const double lambda = options_.forgetting;
  const Eigen::Vector2d phi(s.depth_m, 1.0);
  const double innovation = s.force_N - phi.dot(theta_);
  if (options_.reset_innovation_N > 0 &&
      std::abs(innovation) > options_.reset_innovation_N) {
    P_ = P_prior_;
    information_.setZero();
    residual_ss_ = weight_ = 0;
    ++resets_;
  }
  const Eigen::Vector2d Pphi = P_ * phi;
  const Eigen::Vector2d K = Pphi / (lambda + phi.dot(Pphi));
  theta_ += K * innovation;
  P_ -= K * Pphi.transpose();
  P_ = 0.5 * (P_ + P_.transpose());  // keep it symmetric against round-off
  const bool forget =
      P_.trace() <= options_.max_covariance_growth * prior_trace_;
  if (forget) P_ /= lambda;
  const double residual = s.force_N - phi.dot(theta_);
  residual_ss_ = lambda * residual_ss_ + residual * residual;
  weight_ = lambda * weight_ + 1;
  information_ = lambda * information_ + phi * phi.transpose();
  // Excitation in the units of the samples: depth scaled by its own size.
  const double scale = std::sqrt(information_(0, 0) / information_(1, 1));
  Eigen::Matrix2d scaled = information_;
  scaled(0, 0) /= scale * scale;
  scaled(0, 1) /= scale;
  scaled(1, 0) /= scale;
  const Eigen::Vector2d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(
                                  scaled, Eigen::EigenvaluesOnly)
                                  .eigenvalues();
  const bool exciting = eig(1) > 0 && eig(0) / eig(1) > options_.min_excitation;
  // Two parameters: the residuals' variance over the samples' weight less two.
  const double sigma2 = weight_ > 2 ? residual_ss_ / (weight_ - 2)
                                    : std::numeric_limits<double>::quiet_NaN();
  estimate_ = {
      theta_(0), theta_(1), std::sqrt(sigma2 * P_(0, 0)),
      exciting ? EstimatorStatus::kTracking : EstimatorStatus::kNotExciting};
  return estimate_;
}

}  // namespace mfstudy::control
