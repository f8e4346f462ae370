#pragma once

// The online estimators of k_f behind one factory: a run asks for the
// estimator its options name and never which one it is. Adding an estimator
// is a class implementing KfEstimator (control/<name>_kf_estimator.{h,cc})
// with options that have IsValid, its enumerator and options member here,
// and its case in MakeKfEstimator (docs/architecture.md, "Adding an
// estimator").

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "control/adaptive_kf_estimator.h"
#include "control/hunt_crossley_kf_estimator.h"
#include "control/kalman_kf_estimator.h"
#include "control/kf_estimator.h"
#include "control/rls_kf_estimator.h"

namespace mfstudy::control {

/// Study key `controller.k_f_estimator.type`.
enum class KfEstimatorType { kRls, kKalman, kAdaptive, kHuntCrossley };
inline constexpr std::array<KfEstimatorType, 4> kKfEstimatorTypes = {
    KfEstimatorType::kRls, KfEstimatorType::kKalman, KfEstimatorType::kAdaptive,
    KfEstimatorType::kHuntCrossley};
std::string_view ToString(KfEstimatorType type);

/// An estimator's options: its type, the prior every estimator starts from,
/// and each type's own (only the type's are read).
struct KfEstimatorOptions {
  KfEstimatorType type{KfEstimatorType::kRls};
  KfPrior prior;
  RlsOptions rls;
  KalmanOptions kalman;
  AdaptiveOptions adaptive;
  HuntCrossleyOptions hunt_crossley;

  /// The prior's k_f within the contact laws' range
  /// (model::kMinKf_N_per_m..kMaxKf_N_per_m), its deviations positive, and
  /// the type's options valid.
  bool IsValid(std::string* why) const;
};

/// The estimator of `options`, sampled every `tick_s` seconds.
/// @throws std::invalid_argument if the options are not valid.
std::unique_ptr<KfEstimator> MakeKfEstimator(const KfEstimatorOptions& options,
                                             double tick_s);

}  // namespace mfstudy::control
