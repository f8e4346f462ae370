#include "control/force_loop_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <vector>

namespace mfstudy::control {
namespace {

ForceLoopOptions Ideal(int delay_ticks, double tick_s = 1e-3) {
  ForceLoopOptions o;
  o.gain_k_per_s = 8;
  o.tick_s = tick_s;
  o.delay_ticks = delay_ticks;
  return o;
}

TEST(ForceLoopModelTest, UndelayedIdealLoopShrinksTheErrorByOneMinusA) {
  // e_{k+1} = (1 − a) e_k: one root, 1 − a.
  const ForceLoopOptions o = Ideal(0);
  for (double a : {0.1, 0.5, 1.0, 1.5, 1.99, 2.5}) {
    const double r = a / (o.gain_k_per_s * o.tick_s);
    EXPECT_NEAR(CalcRootRadius(o, r), std::abs(1 - a), 1e-12) << a;
  }
}

TEST(ForceLoopModelTest, OneTickLateTheRootsAreComplexOfRadiusRootA) {
  // z² − z + a: for a > 1/4 a complex pair of modulus √a.
  const ForceLoopOptions o = Ideal(1);
  for (double a : {0.3, 0.64, 1.0, 1.44}) {
    const double r = a / (o.gain_k_per_s * o.tick_s);
    EXPECT_NEAR(CalcRootRadius(o, r), std::sqrt(a), 1e-12) << a;
  }
}

TEST(ForceLoopModelTest, CriticalRatioIsTheClosedFormForEachDelay) {
  // a = 2 sin(π / (2 (2d + 1))): 2, 1, 0.618..., and at 100 Hz the same a.
  EXPECT_NEAR(CalcIdealCriticalGain(0), 2.0, 1e-15);
  EXPECT_NEAR(CalcIdealCriticalGain(1), 1.0, 1e-15);
  EXPECT_NEAR(CalcIdealCriticalGain(2), (std::sqrt(5.0) - 1) / 2, 1e-15);
  for (double tick_s : {1e-3, 1e-2}) {
    for (int d = 0; d <= 8; ++d) {
      const ForceLoopOptions o = Ideal(d, tick_s);
      const double a = CalcCriticalRatio(o) * o.gain_k_per_s * tick_s;
      EXPECT_NEAR(a, CalcIdealCriticalGain(d), 1e-7) << d << " " << tick_s;
    }
  }
}

TEST(ForceLoopModelTest, LowPassMovesTheBoundaryAsJuryCriterionSays) {
  // (z − 1)(z − β) + a g z = 0, β = 1 − g: stable while a g < 2 (1 + β).
  for (double cutoff : {10.0, 30.0, 100.0}) {
    ForceLoopOptions o = Ideal(0);
    o.filter_cutoff_hz = cutoff;
    const double g = 1 - std::exp(-2 * M_PI * cutoff * o.tick_s);
    const double a = CalcCriticalRatio(o) * o.gain_k_per_s * o.tick_s;
    EXPECT_NEAR(a, 2 * (2 - g) / g, 1e-6 * a) << cutoff;
  }
}

// The PI servo's loop stepped by hand: each update the servo's integral and
// acceleration, then the spring-and-mass hold integrated by RK4 in small
// steps; the controller reads y d ticks late. Returns |y| per tick over the
// last ticks, a measure of the dominant root.
double SimulatedDecayPerTick(const ForceLoopOptions& o, double ratio) {
  const ServoLoopOptions& s = o.servo_loop;
  const double h = 1 / s.rate_hz, k_p = 2 * M_PI * s.bandwidth_hz;
  const double c = k_p * h / s.integral_time_s;
  const double w2 = std::pow(s.contact_frequency_rad_per_s, 2);
  const int updates = std::lround(o.tick_s * s.rate_hz), substeps = 200;
  double y = 1e-3, v = 0, integral = 0;
  std::deque<double> readings;
  std::vector<double> norms;
  for (int k = 0; k < 4000; ++k) {
    readings.push_back(y);
    const double read = readings.front();
    if (static_cast<int>(readings.size()) > o.delay_ticks) readings.pop_front();
    const double u = -o.gain_k_per_s * ratio * read;
    for (int j = 0; j < updates; ++j) {
      integral += c * (u - v);
      const double acc = k_p * (s.setpoint_weight * u - v) + integral;
      const double dt = h / substeps;
      for (int i = 0; i < substeps; ++i) {  // ÿ = acc − ω_c² y
        auto f = [&](double yy, double vv) {
          return std::pair<double, double>{vv, acc - w2 * yy};
        };
        const auto [k1y, k1v] = f(y, v);
        const auto [k2y, k2v] = f(y + dt / 2 * k1y, v + dt / 2 * k1v);
        const auto [k3y, k3v] = f(y + dt / 2 * k2y, v + dt / 2 * k2v);
        const auto [k4y, k4v] = f(y + dt * k3y, v + dt * k3v);
        y += dt / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
        v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      }
    }
    norms.push_back(
        std::hypot(y, v * o.tick_s, integral * o.tick_s * o.tick_s));
  }
  // The geometric mean ratio over the last 2000 ticks.
  return std::pow(norms.back() / norms[norms.size() - 2001], 1.0 / 2000);
}

TEST(ForceLoopModelTest, PiServoRootMatchesTheLoopSteppedByHand) {
  ForceLoopOptions o = Ideal(1, 1e-2);
  o.servo = true;
  o.servo_loop = {1000, 40, 4 / (2 * M_PI * 40), 1, 300};
  for (double ratio : {2.0, 8.0, 11.0}) {
    const double radius = CalcRootRadius(o, ratio);
    EXPECT_NEAR(SimulatedDecayPerTick(o, ratio), radius, 1e-4 * radius)
        << ratio;
  }
}

TEST(ForceLoopModelTest, FastServoBehavesLikeIdealJoints) {
  ForceLoopOptions o = Ideal(0);
  o.servo = true;
  o.servo_loop = {1e5, 2000, 4 / (2 * M_PI * 2000), 1, 0};
  const double ideal = CalcCriticalRatio(Ideal(0));
  const double fast = CalcCriticalRatio(o);
  EXPECT_NEAR(fast / ideal, 1.0, 0.1);
  // A 40 Hz servo's lag brings the boundary below the ideal joints'.
  o.servo_loop = {1000, 40, 4 / (2 * M_PI * 40), 1, 0};
  EXPECT_LT(CalcCriticalRatio(o), 0.9 * ideal);
}

TEST(ForceLoopModelTest, OptionsNameTheRuleBroken) {
  ForceLoopOptions o = Ideal(0);
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.delay_ticks = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("delay_ticks"), std::string::npos);
  o = Ideal(0);
  o.servo = true;
  o.servo_loop.rate_hz = 10;  // less than one update per 1 ms tick
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("rate_hz"), std::string::npos);
}

}  // namespace
}  // namespace mfstudy::control
