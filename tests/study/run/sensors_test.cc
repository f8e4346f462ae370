// Tests for the sensor imperfections of a run (config `sensors`): seeded and
// reproducible, and of the configured size.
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
    same = std::max(
        same, (a.log.ticks[k].omega - b.log.ticks[k].omega).lpNorm<Eigen::Infinity>());
    other = std::max(
        other, (a.log.ticks[k].omega - c.log.ticks[k].omega).lpNorm<Eigen::Infinity>());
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

}  // namespace
}  // namespace mfstudy::study
