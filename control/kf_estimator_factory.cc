#include "control/kf_estimator_factory.h"

#include <cmath>
#include <stdexcept>

#include "model/contact_law.h"

namespace mfstudy::control {

std::string_view ToString(KfEstimatorType type) {
  switch (type) {
    case KfEstimatorType::kRls:
      return "rls";
    case KfEstimatorType::kKalman:
      return "kalman";
    case KfEstimatorType::kAdaptive:
      return "adaptive";
    case KfEstimatorType::kHuntCrossley:
      return "hunt_crossley";
  }
  return "unknown";
}

bool KfEstimatorOptions::IsValid(std::string* why) const {
  if (!(prior.k_f_N_per_m >= model::kMinKf_N_per_m &&
        prior.k_f_N_per_m <= model::kMaxKf_N_per_m))
    return Broken(why, "the prior's k_f must be in [1, 1e12] N/m");
  if (!(prior.k_f_sd_N_per_m > 0) || !std::isfinite(prior.k_f_sd_N_per_m) ||
      !(prior.offset_sd_N > 0) || !std::isfinite(prior.offset_sd_N))
    return Broken(why, "the prior's deviations must be > 0 and finite");
  switch (type) {
    case KfEstimatorType::kRls:
      return rls.IsValid(why);
    case KfEstimatorType::kKalman:
      return kalman.IsValid(why);
    case KfEstimatorType::kAdaptive:
      return adaptive.IsValid(why);
    case KfEstimatorType::kHuntCrossley:
      return hunt_crossley.IsValid(why);
  }
  return Broken(why, "unknown type");
}

std::unique_ptr<KfEstimator> MakeKfEstimator(const KfEstimatorOptions& o,
                                             double tick_s) {
  std::string why;
  if (!o.IsValid(&why))
    throw std::invalid_argument("k_f estimator " +
                                std::string(ToString(o.type)) + ": " + why);
  switch (o.type) {
    case KfEstimatorType::kRls:
      return std::make_unique<RlsKfEstimator>(o.prior, o.rls);
    case KfEstimatorType::kKalman:
      return std::make_unique<KalmanKfEstimator>(o.prior, o.kalman, tick_s);
    case KfEstimatorType::kAdaptive:
      return std::make_unique<AdaptiveKfEstimator>(o.prior, o.adaptive, tick_s);
    case KfEstimatorType::kHuntCrossley:
      return std::make_unique<HuntCrossleyKfEstimator>(o.prior,
                                                       o.hunt_crossley);
  }
  return nullptr;
}

}  // namespace mfstudy::control
