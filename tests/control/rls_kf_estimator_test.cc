// Tests for control/rls_kf_estimator.h against closed forms: convergence on
// a synthetic linear contact with known parameters (and an uncertainty that
// covers the error), the forgetting factor's memory λ^m after a step, and a
// documented status, not a divergence, on data that cannot separate k_f from
// the offset.
#include "control/rls_kf_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "tests/control/synthetic_contact.h"

namespace mfstudy::control {
namespace {

TEST(RlsKfEstimatorTest, ConvergesOnANoisyLinearContact) {
  testing::SyntheticContact c;
  c.noise_sd_N = 0.02;
  RlsKfEstimator rls({500, 2000, 1}, {0.999});
  EXPECT_EQ(rls.estimate().status, EstimatorStatus::kPrior);
  for (const ContactSample& s : c.Make(5000)) rls.Update(s);
  const KfEstimate& e = rls.estimate();
  EXPECT_EQ(e.status, EstimatorStatus::kTracking);
  EXPECT_NEAR(e.k_f_N_per_m, 2000, 20);
  EXPECT_NEAR(e.offset_N, 0.3, 0.05);
  EXPECT_LT(std::abs(e.k_f_N_per_m - 2000), 4 * e.k_f_sd_N_per_m);
  EXPECT_LT(e.k_f_sd_N_per_m, 20);
  EXPECT_GT(e.k_f_sd_N_per_m, 0.5);
}

// RLS with forgetting is the exponentially weighted least-squares fit: at
// every sample it equals the batch solution with weights λ^(age) (solved
// here from the normal equations), and after a step, at whole periods of
// the alternating depth, it keeps exactly λ^m of the old parameters.
TEST(RlsKfEstimatorTest,
     ForgettingIsWeightedLeastSquaresWithMemoryLambdaToTheM) {
  const double lambda = 0.98;
  RlsKfEstimator rls({1000, 100, 0.1}, {lambda});
  std::vector<ContactSample> samples;
  auto sample = [](int i, double k, double b) {
    const double d = i % 2 ? 3e-3 : 1e-3;
    return ContactSample{d, 0, k * d + b};
  };
  for (int i = 0; i < 3000; ++i) samples.push_back(sample(i, 1000, 0));
  for (const ContactSample& s : samples) rls.Update(s);
  EXPECT_NEAR(rls.estimate().k_f_N_per_m, 1000, 1e-6);
  for (int m = 1; m <= 100; ++m) {
    samples.push_back(sample(3000 + m - 1, 3000, 0.5));
    rls.Update(samples.back());
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d y = Eigen::Vector2d::Zero();
    double w = 1;
    for (auto it = samples.rbegin(); it != samples.rend(); ++it, w *= lambda) {
      const Eigen::Vector2d phi(it->depth_m, 1);
      A += w * phi * phi.transpose();
      y += w * phi * it->force_N;
    }
    const Eigen::Vector2d batch = A.ldlt().solve(y);
    EXPECT_NEAR(rls.estimate().k_f_N_per_m, batch(0), 1e-6 * batch(0)) << m;
    EXPECT_NEAR(rls.estimate().offset_N, batch(1), 1e-6) << m;
    if (m % 2 == 0) {
      const double remembered =
          (rls.estimate().k_f_N_per_m - 3000) / (1000 - 3000);
      EXPECT_NEAR(remembered, std::pow(lambda, m), 1e-7) << m;
    }
  }
}

// A constant depth cannot tell k_f from the offset: the estimate fits the
// force, says so, and stays bounded however long it runs.
TEST(RlsKfEstimatorTest, AConstantDepthIsNotExcitingAndDoesNotDiverge) {
  testing::SyntheticContact c;
  c.depth_amplitude = 0;
  c.noise_sd_N = 0.01;
  RlsKfEstimator rls({500, 2000, 1}, {0.99});
  for (const ContactSample& s : c.Make(20000)) rls.Update(s);
  const KfEstimate& e = rls.estimate();
  EXPECT_EQ(e.status, EstimatorStatus::kNotExciting);
  EXPECT_TRUE(std::isfinite(e.k_f_N_per_m) && std::isfinite(e.offset_N));
  EXPECT_LT(std::abs(e.k_f_N_per_m), 1e7);
  EXPECT_NEAR(e.k_f_N_per_m * 2e-3 + e.offset_N, 2000 * 2e-3 + 0.3, 0.02);
}

TEST(RlsKfEstimatorTest, SamplesOutOfContactChangeNothing) {
  RlsKfEstimator rls({1234, 100, 1}, {});
  rls.Update({0.0, 0, 5});
  rls.Update({-1e-3, 0, 5});
  EXPECT_EQ(rls.estimate().k_f_N_per_m, 1234);
  EXPECT_EQ(rls.estimate().status, EstimatorStatus::kPrior);
}

// At a step the old material's samples and the new one's make one line:
// for about a memory its slope is far off (here its sign flips). With
// covariance resetting the fit starts anew at the step and finds the new
// stiffness within a few samples.
TEST(RlsKfEstimatorTest, CovarianceResettingFollowsAStep) {
  auto sample = [](int i, double k) {
    const double d = i % 2 ? 2.2e-3 : 1.8e-3;
    return ContactSample{d, 0, k * d};
  };
  RlsOptions plain{0.995}, reset = plain;
  reset.reset_innovation_N = 0.5;
  RlsKfEstimator a({1000, 20000, 1}, plain), b({1000, 20000, 1}, reset);
  for (int i = 0; i < 2000; ++i) {
    a.Update(sample(i, 1000));
    b.Update(sample(i, 1000));
  }
  EXPECT_EQ(b.resets(), 0);
  // The depth falls as the controller backs off the harder material.
  for (int i = 0; i < 20; ++i) {
    const ContactSample s = {2e-3 * (1 - 0.02 * i), 0, 0};
    const ContactSample hard = {s.depth_m, 0, 10000 * s.depth_m};
    a.Update(hard);
    b.Update(hard);
  }
  EXPECT_GE(b.resets(), 1);
  EXPECT_NEAR(b.estimate().k_f_N_per_m, 10000, 0.05 * 10000);
  EXPECT_GT(std::abs(a.estimate().k_f_N_per_m - 10000), 0.3 * 10000);
}

// A Hunt–Crossley contact (n = 1.5, no damping) pressed around 2 mm by
// ±10 %: a linear law fitted there has, to 0.1 %, the tangent stiffness
// n k d₀ⁿ⁻¹.
TEST(RlsKfEstimatorTest, OnAHuntCrossleyContactFindsTheTangentStiffness) {
  const testing::SyntheticContact c = testing::HuntCrossleyPress(0.1, 0.002);
  RlsKfEstimator rls({1000, 3000, 1}, {0.999});
  for (const ContactSample& s : c.Make(8000)) rls.Update(s);
  const double tangent = c.TangentStiffness();
  EXPECT_NEAR(rls.estimate().k_f_N_per_m, tangent, 0.01 * tangent);
}

}  // namespace
}  // namespace mfstudy::control
