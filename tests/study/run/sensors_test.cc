// Tests for the sensor imperfections of a run (config `sensors`): seeded and
// reproducible, and of the configured size.
#include "study/run/sensors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "study/config/config.h"
#include "study/run/runner.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

RunConfig NoisyFixedPoint(std::uint64_t seed) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  RunConfig cfg = testing::FindRun(study, "planar_fixed_point", "rnn");
  cfg.controller.certify = false;
  cfg.duration_s = 2.0;
  cfg.settle_s = 1.5;
  cfg.seed = seed;
  cfg.sensors.force_noise_N = 0.1;
  cfg.sensors.force_quantization_N = 0.01;
  cfg.sensors.encoder_noise_rad = 1e-5;
  return cfg;
}

TEST(SensorsTest, SameSeedSameRunOtherSeedOtherRun) {
  const RunOutcome a = SimulateRun(NoisyFixedPoint(7)),
                   b = SimulateRun(NoisyFixedPoint(7));
  const RunOutcome c = SimulateRun(NoisyFixedPoint(8));
  ASSERT_EQ(a.log.ticks.size(), b.log.ticks.size());
  double same = 0, other = 0;
  for (size_t k = 0; k < a.log.ticks.size(); ++k) {
    same = std::max(same, (a.log.ticks[k].omega - b.log.ticks[k].omega)
                              .lpNorm<Eigen::Infinity>());
    other = std::max(other, (a.log.ticks[k].omega - c.log.ticks[k].omega)
                                .lpNorm<Eigen::Infinity>());
  }
  EXPECT_EQ(same, 0.0);
  EXPECT_GT(other, 0.0);
}

TEST(SensorsTest, ForceReadingCarriesTheConfiguredNoise) {
  const RunOutcome out = SimulateRun(NoisyFixedPoint(3));
  // In contact after 1.5 s the true normal force is 10 N to 1e-6 (the loop
  // averages the noise out); the sensed one scatters with σ = 0.1 N, quantised
  // to 0.01 N.
  double sum = 0, sum2 = 0;
  int count = 0;
  for (const TickRecord& r : out.log.ticks) {
    if (r.t_s < 1.5) continue;
    const double e = r.force_N - 10.0;
    sum += e;
    sum2 += e * e;
    ++count;
    // The normal is y here, so the normal reading is the quantised y channel.
    EXPECT_NEAR(std::round(r.force_N / 0.01) * 0.01, r.force_N, 1e-9);
  }
  const double mean = sum / count, sd = std::sqrt(sum2 / count - mean * mean);
  // 500 samples: σ̂ has a standard error of 0.1/√1000 ≈ 3 % of σ; ±30 % leaves
  // room for the quantisation (±0.005 N) and the loop's response to the noise.
  EXPECT_NEAR(sd, 0.1, 0.03);
  EXPECT_LT(std::abs(mean), 0.05);
}

// A force step through the first-order low-pass sampled at the tick: after k
// ticks y = f (1 − e^(−2π f_c k Δt)), the continuous filter's step response
// at the ticks (the filter starts at the first reading, 0 here).
TEST(SensorsTest, ForceFilterFollowsTheFirstOrderStepResponse) {
  const double f_c = 30, dt = 1e-3;
  ForceFilter filter(f_c, dt);
  filter.Filter(Eigen::Vector3d::Zero());
  const Eigen::Vector3d f(0, 10, -2);
  for (int k = 1; k <= 50; ++k) {
    const Eigen::Vector3d y = filter.Filter(f);
    const double share = -std::expm1(-2 * M_PI * f_c * k * dt);
    EXPECT_LT((y - share * f).norm(), 1e-12 * f.norm()) << "tick " << k;
  }
  ForceFilter none(0, dt);  // no cutoff: the reading passes
  none.Filter(Eigen::Vector3d::Zero());
  EXPECT_EQ(none.Filter(f), f);
}

// The controller reads each sample `delay` ticks late (the first one until
// there is an older one), its force filtered.
TEST(SensorsTest, FrontEndDelaysTheWholeSample) {
  SensorConfig sensors;
  SensorFrontEnd front(sensors, 2, 1e-3);
  for (int k = 0; k < 6; ++k) {
    model::PlantSample s;
    s.t_s = k * 1e-3;
    s.q = Eigen::VectorXd::Constant(2, k);
    s.f_W = Eigen::Vector3d::Constant(k);
    const model::PlantSample& seen = front.Read(s);
    const int expected = std::max(0, k - 2);
    EXPECT_EQ(seen.q[0], expected);
    EXPECT_EQ(seen.f_W[0], expected);
    EXPECT_DOUBLE_EQ(seen.t_s, expected * 1e-3);
  }
}

}  // namespace
}  // namespace mfstudy::study
