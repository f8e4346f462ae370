#pragma once

#include <Eigen/Core>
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

}  // namespace mfstudy::study
