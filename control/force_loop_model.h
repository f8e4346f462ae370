#pragma once

// The force loop as a linear discrete-time system: what the controller's
// normal row does to the normal force, tick by tick, on a spring contact
// (docs/stability.md derives it). Each control tick the normal row asks the
// tool to move along the normal at u = −(k / k̂_f)(F − F_d); the material
// answers F = k_f y, so with r = k_f / k̂_f the loop's gain per tick is
// a = r k Δt. The joints follow u ideally (y grows by u Δt) or through a PI
// velocity servo; the controller reads F through an optional first-order
// low-pass and d ticks late. Its roots (the eigenvalues of the closed-loop
// matrix, which are the roots of its characteristic polynomial) say whether
// the force error decays.

#include <Eigen/Dense>
#include <string>

namespace mfstudy::control {

/// The PI velocity servo as the loop model sees it: one joint coordinate
/// along the normal, updated every 1 / rate_hz with the command's gains
/// (K_p = 2π f_b, T_i, setpoint weight b), against the contact's spring as
/// the arm's inertia feels it (ω_c² = k_f J_n M⁻¹ J_nᵀ; 0: the servo's
/// integral rejects it entirely).
struct ServoLoopOptions {
  double rate_hz{1000};
  double bandwidth_hz{40};
  double integral_time_s{0.0159};
  double setpoint_weight{1};
  double contact_frequency_rad_per_s{0};
};

struct ForceLoopOptions {
  /// k of (16) [1/s].
  double gain_k_per_s{8};
  double tick_s{1e-3};
  /// The command's and the measurement's delays together [ticks].
  int delay_ticks{0};
  /// The force sensor's first-order low-pass (0: none), sampled as the
  /// sensors apply it: y_k = y_{k−1} + g (F_k − y_{k−1}), g = 1 − e^(−2π f Δt).
  double filter_cutoff_hz{0};
  /// Absent: the joints move by exactly u Δt per tick (the prescribed plant).
  bool servo{false};
  ServoLoopOptions servo_loop;

  /// Whether the options describe a loop (positive gain and tick, delay in
  /// [0, 1000], a servo that updates at least once per tick); `why` the rule
  /// broken.
  bool IsValid(std::string* why = nullptr) const;
};

/// The closed-loop matrix at r = k_f / k̂_f: the loop's state (the joint
/// coordinate, its servo states, the filter and the delay line) one tick on.
Eigen::MatrixXd CalcForceLoopMatrix(const ForceLoopOptions& options,
                                    double ratio);

/// The largest |root| of the loop's characteristic polynomial at r: the
/// force error shrinks by about this factor per tick (< 1: it converges).
double CalcRootRadius(const ForceLoopOptions& options, double ratio);

/// The smallest r = k_f / k̂_f in [1e-6, 1e9] at which the root radius
/// exceeds 1, to a relative 1e-9; +inf where none does.
double CalcCriticalRatio(const ForceLoopOptions& options);

/// The ideal joints' critical loop gain with d ticks of delay, the root of
/// z^(d+1) − z^d + a on the unit circle: a = 2 sin(π / (2 (2d + 1))).
double CalcIdealCriticalGain(int delay_ticks);

}  // namespace mfstudy::control
