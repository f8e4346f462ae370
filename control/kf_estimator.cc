#include "control/kf_estimator.h"

namespace mfstudy::control {

std::string_view ToString(EstimatorStatus status) {
  switch (status) {
    case EstimatorStatus::kPrior:
      return "prior";
    case EstimatorStatus::kTracking:
      return "tracking";
    case EstimatorStatus::kNotExciting:
      return "not_exciting";
  }
  return "unknown";
}

Eigen::Vector2d PriorMean(const KfPrior& prior) {
  return {prior.k_f_N_per_m, 0.0};
}

Eigen::Matrix2d PriorCovariance(const KfPrior& prior) {
  return Eigen::Vector2d(prior.k_f_sd_N_per_m * prior.k_f_sd_N_per_m,
                         prior.offset_sd_N * prior.offset_sd_N)
      .asDiagonal();
}

}  // namespace mfstudy::control
