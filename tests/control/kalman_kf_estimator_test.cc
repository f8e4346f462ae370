// Tests for control/kalman_kf_estimator.h: convergence on a synthetic linear
// contact, a claimed uncertainty that is calibrated (over many seeds the
// error falls within 2 claimed standard deviations about 95 % of the time),
// tracking a step in k_f, and the status on data that cannot separate k_f
// from the offset.
#include "control/kalman_kf_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/control/synthetic_contact.h"

namespace mfstudy::control {
namespace {

TEST(KalmanKfEstimatorTest, ConvergesAndItsUncertaintyIsCalibrated) {
  int covered = 0;
  const int trials = 200;
  for (int seed = 1; seed <= trials; ++seed) {
    testing::SyntheticContact c;
    c.noise_sd_N = 0.05;
    c.seed = seed;
    // No walk: the model is then exact, and so must be its claim.
    KalmanKfEstimator kf({1500, 1000, 1}, {0, 0, 0.05}, 1e-3);
    for (const ContactSample& s : c.Make(1000)) kf.Update(s);
    const KfEstimate& e = kf.estimate();
    EXPECT_EQ(e.status, EstimatorStatus::kTracking);
    EXPECT_LT(e.k_f_sd_N_per_m, 100);
    covered += std::abs(e.k_f_N_per_m - 2000) < 2 * e.k_f_sd_N_per_m;
  }
  // Binomial(200, 0.954): mean 190.9, sd 3.0.
  EXPECT_GE(covered, 181);
  EXPECT_LE(covered, 199);
}

TEST(KalmanKfEstimatorTest, TracksAStepInStiffness) {
  testing::SyntheticContact soft, hard;
  soft.k_N_per_m = 1000;
  hard.k_N_per_m = 10000;
  soft.noise_sd_N = hard.noise_sd_N = 0.02;
  KalmanKfEstimator kf({1000, 500, 1}, {2000, 0.01, 0.02}, 1e-3);
  for (const ContactSample& s : soft.Make(2000)) kf.Update(s);
  EXPECT_NEAR(kf.estimate().k_f_N_per_m, 1000, 50);
  for (const ContactSample& s : hard.Make(2000, 2000)) kf.Update(s);
  EXPECT_NEAR(kf.estimate().k_f_N_per_m, 10000, 500);
}

TEST(KalmanKfEstimatorTest, AConstantDepthIsNotExciting) {
  testing::SyntheticContact c;
  c.depth_amplitude = 0;
  c.noise_sd_N = 0.01;
  KalmanKfEstimator kf({500, 2000, 1}, {100, 0.01, 0.01}, 1e-3);
  for (const ContactSample& s : c.Make(20000)) kf.Update(s);
  const KfEstimate& e = kf.estimate();
  EXPECT_EQ(e.status, EstimatorStatus::kNotExciting);
  EXPECT_TRUE(std::isfinite(e.k_f_N_per_m) && std::isfinite(e.k_f_sd_N_per_m));
  EXPECT_NEAR(e.k_f_N_per_m * 2e-3 + e.offset_N, 2000 * 2e-3 + 0.3, 0.02);
}

// A Hunt–Crossley contact (n = 1.5, no damping) pressed around 2 mm by
// ±10 %: a linear law fitted there has, to 0.1 %, the tangent stiffness
// n k d₀ⁿ⁻¹.
TEST(KalmanKfEstimatorTest, OnAHuntCrossleyContactFindsTheTangentStiffness) {
  const testing::SyntheticContact c = testing::HuntCrossleyPress(0.1, 0.002);
  KalmanKfEstimator kf({1000, 3000, 1}, {30, 0.005, 0.002}, 1e-3);
  for (const ContactSample& s : c.Make(8000)) kf.Update(s);
  const double tangent = c.TangentStiffness();
  EXPECT_NEAR(kf.estimate().k_f_N_per_m, tangent, 0.01 * tangent);
}

}  // namespace
}  // namespace mfstudy::control
