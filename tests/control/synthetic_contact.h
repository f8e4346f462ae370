#pragma once

// A synthetic contact for the estimators' tests: F = k dⁿ + c dⁿ ḋ + b +
// noise (n = 1, c = 0: the linear law; b = 0, n ≠ 1: Hunt–Crossley), the
// depth d = d₀ (1 + a sin(2π f t)) (a = 0: constant), seeded.

#include <cmath>
#include <random>
#include <vector>

#include "control/kf_estimator.h"

namespace mfstudy::testing {

struct SyntheticContact {
  /// k [N/mⁿ], b [N], n, c [N s/mⁿ⁺¹].
  double k_N_per_m{2000}, offset_N{0.3}, exponent{1}, damping{0};
  double depth_m{2e-3}, depth_amplitude{0.5}, frequency_hz{2};
  double noise_sd_N{0};
  double dt_s{1e-3};
  unsigned seed{1};

  std::vector<control::ContactSample> Make(int ticks,
                                           int first_tick = 0) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<control::ContactSample> out;
    for (int i = first_tick; i < first_tick + ticks; ++i) {
      const double t = i * dt_s;
      const double w = 2 * M_PI * frequency_hz;
      control::ContactSample s;
      s.depth_m = depth_m * (1 + depth_amplitude * std::sin(w * t));
      s.depth_rate_m_per_s = depth_m * depth_amplitude * w * std::cos(w * t);
      const double dn = std::pow(s.depth_m, exponent);
      s.force_N = k_N_per_m * dn + damping * dn * s.depth_rate_m_per_s +
                  offset_N + noise_sd_N * noise(rng);
      out.push_back(s);
    }
    return out;
  }

  /// ∂F/∂d at d₀: n k d₀ⁿ⁻¹.
  double TangentStiffness() const {
    return exponent * k_N_per_m * std::pow(depth_m, exponent - 1);
  }
};

/// A Hunt–Crossley contact without damping or offset, n = 1.5, k = 5·10⁴
/// N/m^1.5, pressed around 2 mm by ±amplitude.
inline SyntheticContact HuntCrossleyPress(double depth_amplitude,
                                          double noise_sd_N) {
  SyntheticContact c;
  c.k_N_per_m = 5e4;
  c.exponent = 1.5;
  c.offset_N = 0;
  c.depth_amplitude = depth_amplitude;
  c.noise_sd_N = noise_sd_N;
  return c;
}

}  // namespace mfstudy::testing
