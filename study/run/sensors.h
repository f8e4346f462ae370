#pragma once

#include <Eigen/Core>
#include <deque>
#include <random>

#include "model/plant.h"
#include "study/config/config.h"

namespace mfstudy::study {

/// What the controller sees at one tick.
struct SensedState {
  /// Encoder readings [rad].
  Eigen::VectorXd q;
  /// Force sensor reading: the contact force on the tool [N], world frame.
  Eigen::Vector3d f_W;
  /// Both equal to the plant's truth (no imperfection drawn or added).
  bool exact{true};
};

/// Reads the encoders, then the force sensor, through the configured
/// imperfections, each channel quantise(true + bias + N(0, noise²)); every
/// random draw comes from `rng` (seeded from the run's seed).
SensedState Sense(const model::PlantSample& truth, const SensorConfig& sensors,
                  std::mt19937_64* rng);

/// The force sensor's first-order low-pass, sampled once per tick: exact for
/// a force held over the tick, y ← y + (1 − e^(−2π f_c Δt)) (f − y), starting
/// at the first reading.
class ForceFilter {
 public:
  /// `cutoff_hz` 0: the reading passes unchanged.
  ForceFilter(double cutoff_hz, double tick_s);
  Eigen::Vector3d Filter(const Eigen::Vector3d& f_W);

 private:
  double gain_;
  bool started_{false};
  Eigen::Vector3d y_{Eigen::Vector3d::Zero()};
};

/// What reaches the controller of the plant's samples: the force filtered,
/// then the whole sample as it was `delay_ticks` ticks ago (the first sample
/// until there is one that old). Without either, the sample itself.
class SensorFrontEnd {
 public:
  SensorFrontEnd(const SensorConfig& sensors, int delay_ticks, double tick_s);
  /// This tick's sample in; the one the controller reads out.
  const model::PlantSample& Read(const model::PlantSample& truth);

 private:
  ForceFilter filter_;
  int delay_ticks_;
  // No filter and no delay: Read returns the sample it is given.
  bool pass_through_;
  std::deque<model::PlantSample> samples_;
};

}  // namespace mfstudy::study
