// Tests for control/adaptive_kf_estimator.h: on noise-free linear contact the
// normalised gradient law's Lyapunov function V = θ̃ᵀ Γ⁻¹ θ̃ (in the
// normalised parameters) never increases, and the estimate converges to the
// true parameters; out-of-contact samples change nothing.
#include "control/adaptive_kf_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/control/synthetic_contact.h"

namespace mfstudy::control {
namespace {

TEST(AdaptiveKfEstimatorTest, LyapunovDecreasesAndTheEstimateConverges) {
  testing::SyntheticContact c;  // k 2000 N/m, offset 0.3 N, d 1–3 mm
  const AdaptiveOptions o{50, 20, 1e-3};
  AdaptiveKfEstimator a({500, 0, 0}, o, 1e-3);
  auto lyapunov = [&](const KfEstimate& e) {
    const double dk = (e.k_f_N_per_m - 2000) * o.depth_scale_m,
                 db = e.offset_N - 0.3;
    return dk * dk / o.gain_k_per_s + db * db / o.gain_offset_per_s;
  };
  double v = lyapunov(a.estimate());
  for (const ContactSample& s : c.Make(60000)) {
    const double next = lyapunov(a.Update(s));
    ASSERT_LE(next, v * (1 + 1e-12) + 1e-15);
    v = next;
  }
  EXPECT_NEAR(a.estimate().k_f_N_per_m, 2000, 2);
  EXPECT_NEAR(a.estimate().offset_N, 0.3, 0.01);
  EXPECT_EQ(a.estimate().status, EstimatorStatus::kTracking);
  EXPECT_TRUE(std::isnan(a.estimate().k_f_sd_N_per_m));
}

TEST(AdaptiveKfEstimatorTest, SamplesOutOfContactChangeNothing) {
  AdaptiveKfEstimator a({1234, 0, 0}, {}, 1e-3);
  a.Update({0.0, 0, 5});
  EXPECT_EQ(a.estimate().k_f_N_per_m, 1234);
  EXPECT_EQ(a.estimate().status, EstimatorStatus::kPrior);
}

// A Hunt–Crossley contact (n = 1.5, no damping) pressed around 2 mm by
// ±30 %: a linear law fitted there has, to 0.3 %, the tangent stiffness
// n k d₀ⁿ⁻¹. The gradient law finds it only when it adapts more slowly than
// the depth varies (here 6/s against 12.6 rad/s): faster, the offset takes
// up each change of force before the slope can.
TEST(AdaptiveKfEstimatorTest, OnAHuntCrossleyContactFindsTheTangentStiffness) {
  const testing::SyntheticContact c = testing::HuntCrossleyPress(0.3, 0);
  AdaptiveKfEstimator a({1000, 0, 0}, {3, 3, 2e-3}, 1e-3);
  for (const ContactSample& s : c.Make(120000)) a.Update(s);
  const double tangent = c.TangentStiffness();
  EXPECT_NEAR(a.estimate().k_f_N_per_m, tangent, 0.01 * tangent);
}

}  // namespace
}  // namespace mfstudy::control
