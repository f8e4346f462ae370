// The stability verdict on hand-made logs of known growth rate and frequency.
#include "study/run/force_stability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace mfstudy::study {
namespace {

constexpr double kTick = 1e-3;

// Feeds e(k) for `ticks` ticks, all in contact.
ForceStabilityMonitor Feed(const std::function<double(int)>& e, int ticks,
                           StabilityOptions options = {}) {
  ForceStabilityMonitor monitor(options, kTick);
  for (int k = 0; k < ticks && !monitor.diverged(); ++k)
    monitor.Add(k * kTick, true, e(k));
  return monitor;
}

// A e^(σ t) cos(2π f t) + offset.
std::function<double(int)> Mode(double amplitude, double sigma, double f_hz,
                                double offset = 0) {
  return [=](int k) {
    const double t = k * kTick;
    return amplitude * std::exp(sigma * t) * std::cos(2 * M_PI * f_hz * t) +
           offset;
  };
}

TEST(ForceStabilityTest, DecayingOscillationConvergesAtItsRate) {
  const auto m = Feed(Mode(10, -10, 40), 2000).Calc();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->verdict, StabilityVerdict::kConverging);
  EXPECT_NEAR(m->growth_rate_per_s, -10, 0.3);
  ASSERT_TRUE(m->frequency_hz);
  EXPECT_NEAR(*m->frequency_hz, 40, 2);
  EXPECT_FALSE(m->stopped_at_s);
}

TEST(ForceStabilityTest, LastingOscillationIsALimitCycleWhateverItsOffset) {
  // Shrinking by less than half over 2 s; a sensor bias moves the error, not
  // its envelope.
  const auto m = Feed(Mode(3, -0.25, 50, 0.7), 2000).Calc();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->verdict, StabilityVerdict::kLimitCycle);
  EXPECT_NEAR(m->growth_rate_per_s, -0.25, 0.03);
  EXPECT_NEAR(m->last_envelope_N, 3 * std::exp(-0.25 * 1.99), 0.05);
  EXPECT_NEAR(*m->frequency_hz, 50, 2);
  const auto reason = StabilityReason(*m);
  ASSERT_TRUE(reason);
  EXPECT_EQ(reason->tag.kind, ReasonKind::kForceStability);
  EXPECT_NE(reason->text.find("limit_cycle"), std::string::npos);
}

TEST(ForceStabilityTest,
     GrowingOscillationDivergesAndStopsAtFourTimesItsStart) {
  // From 1 N at 5 1/s: e passes 4 N at its first peak after ln 4 / 5 =
  // 0.277 s, the one at 0.3 s.
  const auto monitor = Feed(Mode(1, 5, 20), 4000);
  EXPECT_TRUE(monitor.diverged());
  const auto m = monitor.Calc();
  ASSERT_TRUE(m);
  EXPECT_EQ(m->verdict, StabilityVerdict::kDiverging);
  EXPECT_NEAR(m->growth_rate_per_s, 5, 0.5);
  ASSERT_TRUE(m->stopped_at_s);
  EXPECT_NEAR(*m->stopped_at_s, 0.3, 5e-3);
  EXPECT_NE(StabilityReason(*m)->text.find("stopped at"), std::string::npos);
}

TEST(ForceStabilityTest, GrowthFromASmallErrorStopsOnRisingWindows) {
  // After a 10 N step that settles to 0.01 N the error grows at 40 1/s: the
  // rising windows stop it near 0.5 N, long before 4 × 10 N.
  const auto e = [](int k) {
    return k < 25 ? 10.0 * std::pow(0.5, k) : Mode(0.01, 40, 30)(k - 25);
  };
  const auto monitor = Feed(e, 4000);
  ASSERT_TRUE(monitor.diverged());
  const auto m = monitor.Calc();
  EXPECT_EQ(m->verdict, StabilityVerdict::kDiverging);
  EXPECT_LT(m->last_envelope_N, 2.0);
  EXPECT_GT(m->last_envelope_N, 0.5);
}

TEST(ForceStabilityTest, LiftOffIsNoGrowth) {
  // Pressing at 10 N, the tool leaves the surface: e = −10 N from 0.5 s.
  const auto m =
      Feed([](int k) { return k < 500 ? 1e-3 * std::cos(k) : -10.0; }, 1000)
          .Calc();
  EXPECT_FALSE(m->stopped_at_s);
  EXPECT_NE(m->verdict, StabilityVerdict::kDiverging);
}

TEST(ForceStabilityTest, SmallLastingErrorWithinTheBandConverges) {
  // What a disturbance leaves, 0.02 N, neither growing nor above the band.
  const auto m = Feed(Mode(0.02, -0.1, 2.5), 2000).Calc();
  EXPECT_NEAR(m->growth_rate_per_s, -0.1, 0.05);
  EXPECT_EQ(m->verdict, StabilityVerdict::kConverging);
}

TEST(ForceStabilityTest, ErrorThatSettlesBelowTheFloorConverges) {
  // Gone within the first window: the rate is a bound, the verdict settled.
  const auto m = Feed(Mode(10, -2000, 0), 500).Calc();
  EXPECT_EQ(m->verdict, StabilityVerdict::kConverging);
  EXPECT_LE(m->growth_rate_per_s, -200);
  EXPECT_FALSE(StabilityReason(*m));
}

TEST(ForceStabilityTest, SlowDecayStillAboveTheBandIsNotConverging) {
  // Halved over the run but 2 N off at its end: not settled.
  const auto m = Feed(Mode(10, -0.8, 45), 2000).Calc();
  EXPECT_NEAR(m->growth_rate_per_s, -0.8, 0.1);
  EXPECT_EQ(m->verdict, StabilityVerdict::kLimitCycle);
}

TEST(ForceStabilityTest, NothingBeforeTheFirstContact) {
  ForceStabilityMonitor monitor({}, kTick);
  for (int k = 0; k < 100; ++k) monitor.Add(k * kTick, false, -10);
  EXPECT_FALSE(monitor.Calc());
  StabilityOptions bad;
  bad.window_ticks = 1;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("window_ticks"), std::string::npos);
}

}  // namespace
}  // namespace mfstudy::study
