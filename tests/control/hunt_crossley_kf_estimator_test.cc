// Tests for control/hunt_crossley_kf_estimator.h against closed forms: on a
// synthetic Hunt–Crossley contact with known k, c, n it finds them and the
// tangent stiffness n k δⁿ⁻¹; on a linear contact it finds n = 1; at one
// depth it says the samples are not exciting and stays bounded.
#include "control/hunt_crossley_kf_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/control/synthetic_contact.h"

namespace mfstudy::control {
namespace {

testing::SyntheticContact HuntCrossleyContact() {
  testing::SyntheticContact c;
  c.k_N_per_m = 5e4;
  c.exponent = 1.5;
  c.damping = 0.3 * c.k_N_per_m;
  c.offset_N = 0;
  c.noise_sd_N = 0.01;
  return c;
}

TEST(HuntCrossleyKfEstimatorTest, FindsKCAndNOnANoisyHuntCrossleyContact) {
  const testing::SyntheticContact c = HuntCrossleyContact();
  // A prior off by a factor 3 in k_f and 0.4 in n.
  HuntCrossleyOptions options;
  options.exponent = 1.1;
  options.depth_scale_m = 2e-3;
  const double tangent_prior = 1.5 * 5e4 * std::sqrt(2e-3);
  HuntCrossleyKfEstimator hc({tangent_prior / 3, tangent_prior, 1}, options);
  EXPECT_EQ(hc.estimate().status, EstimatorStatus::kPrior);
  const std::vector<ContactSample> samples = c.Make(8000);
  for (const ContactSample& s : samples) hc.Update(s);
  EXPECT_NEAR(hc.exponent(), 1.5, 0.02);
  EXPECT_NEAR(hc.stiffness(), 5e4, 0.05 * 5e4);
  EXPECT_NEAR(hc.damping(), 0.3 * 5e4, 0.2 * 0.3 * 5e4);
  const KfEstimate& e = hc.estimate();
  EXPECT_EQ(e.status, EstimatorStatus::kTracking);
  const double depth = samples.back().depth_m;
  const double tangent = 1.5 * 5e4 * std::sqrt(depth);
  EXPECT_NEAR(e.k_f_N_per_m, tangent, 0.02 * tangent);
  EXPECT_LT(std::abs(e.k_f_N_per_m - tangent), 4 * e.k_f_sd_N_per_m);
  EXPECT_LT(e.k_f_sd_N_per_m, 0.02 * tangent);
}

TEST(HuntCrossleyKfEstimatorTest, FindsExponentOneOnALinearContact) {
  testing::SyntheticContact c;
  c.offset_N = 0;
  c.noise_sd_N = 0.005;
  HuntCrossleyOptions options;
  options.depth_scale_m = 2e-3;
  HuntCrossleyKfEstimator hc({500, 2000, 1}, options);
  for (const ContactSample& s : c.Make(8000)) hc.Update(s);
  EXPECT_NEAR(hc.exponent(), 1.0, 0.02);
  EXPECT_NEAR(hc.estimate().k_f_N_per_m, 2000, 40);
}

// At one depth k δⁿ cannot tell k from n: the status says so, the
// estimate stays finite and still predicts the force it saw.
TEST(HuntCrossleyKfEstimatorTest,
     AConstantDepthIsNotExcitingAndDoesNotDiverge) {
  testing::SyntheticContact c = HuntCrossleyContact();
  c.depth_amplitude = 0;
  HuntCrossleyOptions options;
  options.forgetting = 0.99;
  HuntCrossleyKfEstimator hc({3000, 3000, 1}, options);
  for (const ContactSample& s : c.Make(20000)) hc.Update(s);
  const KfEstimate& e = hc.estimate();
  EXPECT_EQ(e.status, EstimatorStatus::kNotExciting);
  EXPECT_TRUE(std::isfinite(e.k_f_N_per_m));
  EXPECT_GE(hc.exponent(), 0.5);
  EXPECT_LE(hc.exponent(), 3.0);
  const double force = c.k_N_per_m * std::pow(c.depth_m, c.exponent);
  EXPECT_NEAR(hc.stiffness() * std::pow(c.depth_m, hc.exponent()), force,
              0.01 * force);
}

// Out of contact nothing changes; bad options are refused.
TEST(HuntCrossleyKfEstimatorTest,
     IgnoresSamplesOutOfContactAndRefusesBadOptions) {
  HuntCrossleyKfEstimator hc({3000, 3000, 1}, {});
  const KfEstimate before = hc.estimate();
  hc.Update({-1e-3, 0, 5});
  hc.Update({1e-3, NAN, 5});
  EXPECT_EQ(hc.estimate().k_f_N_per_m, before.k_f_N_per_m);
  EXPECT_EQ(hc.estimate().status, EstimatorStatus::kPrior);
  HuntCrossleyOptions bad;
  bad.exponent = 4;
  EXPECT_THROW(HuntCrossleyKfEstimator({3000, 3000, 1}, bad),
               std::invalid_argument);
  bad = {};
  bad.forgetting = 0;
  EXPECT_THROW(HuntCrossleyKfEstimator({3000, 3000, 1}, bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace mfstudy::control
