#pragma once

// Online estimators of the contact stiffness k_f (issue L; docs/identify.md,
// "Online estimators"): each reads, tick by tick, what the controller reads
// (the tool's depth into the surface, its rate, the sensed normal force)
// and estimates the linear law F = k_f·depth + offset, with the uncertainty
// it claims. One estimator per file, behind KfEstimator. Eigen only.

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <string>
#include <string_view>

namespace mfstudy::control {

/// One tick of contact as the controller sees it.
struct ContactSample {
  double depth_m{};
  double depth_rate_m_per_s{};
  double force_N{};
};

enum class EstimatorStatus {
  /// No sample in contact yet: the estimate is the prior.
  kPrior,
  /// Samples in contact taken; the data determine both parameters.
  kTracking,
  /// The recent samples cannot tell k_f from the offset (the depth barely
  /// changes): the estimate fits them, but k_f alone is not determined.
  kNotExciting,
};
inline constexpr int kNumEstimatorStatus = 3;

std::string_view ToString(EstimatorStatus status);

/// An estimate, its claimed standard deviation (NaN where the estimator
/// claims none) and how it stands.
struct KfEstimate {
  double k_f_N_per_m{};
  double offset_N{};
  double k_f_sd_N_per_m{};
  EstimatorStatus status{EstimatorStatus::kPrior};
};

/// What every estimator starts from.
struct KfPrior {
  double k_f_N_per_m{1000};
  /// The prior's standard deviations.
  double k_f_sd_N_per_m{1000};
  double offset_sd_N{1};
};

/// The rule an option breaks, in `why` (if given): false. The options'
/// IsValid say what they need with it.
inline bool Broken(std::string* why, const std::string& rule) {
  if (why) *why = rule;
  return false;
}

/// The prior as θ = [k_f, offset] and its covariance diag(σ_k², σ_b²).
Eigen::Vector2d PriorMean(const KfPrior& prior);
Eigen::Matrix2d PriorCovariance(const KfPrior& prior);

/// The range of depths seen in contact: k_f separates from the offset only
/// where the depth has varied.
class DepthRange {
 public:
  void Add(double depth_m) {
    min_ = std::min(min_, depth_m);
    max_ = std::max(max_, depth_m);
  }
  double span_m() const { return max_ > min_ ? max_ - min_ : 0.0; }

 private:
  double min_{std::numeric_limits<double>::infinity()};
  double max_{-std::numeric_limits<double>::infinity()};
};

class KfEstimator {
 public:
  virtual ~KfEstimator() = default;
  /// Takes one tick's sample and returns the estimate after it; a sample out
  /// of contact (depth ≤ 0) tells nothing of k_f and leaves it as it was.
  virtual const KfEstimate& Update(const ContactSample& sample) = 0;
  virtual const KfEstimate& estimate() const = 0;
};

}  // namespace mfstudy::control
