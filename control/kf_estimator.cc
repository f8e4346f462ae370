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

}  // namespace mfstudy::control
