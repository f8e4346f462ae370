#pragma once

// A case's `experiment` block (docs/identify.md), parsed once when the study
// is read.

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "model/contact_law.h"

namespace mfstudy::study {

enum class ExperimentType { kIdentifyThenControl, kIdentificationAccuracy };
std::string_view ToString(ExperimentType type);

enum class Excitation { kConstant, kSinusoidal };
std::string_view ToString(Excitation excitation);

struct ExperimentSpec {
  ExperimentType type{ExperimentType::kIdentifyThenControl};
  /// The law identified from each log.
  model::ContactLaw law{model::ContactLaw::kLinear};
  /// identify_then_control: k̂_f = factor · k_f, each > 0.
  std::vector<double> factors;
  /// identification_accuracy: force-noise levels [N], each ≥ 0.
  std::vector<double> noise_levels_N;
  std::vector<Excitation> excitations{Excitation::kConstant,
                                      Excitation::kSinusoidal};
  /// Seeded runs per point, ≥ 2.
  int trials{0};
  /// The sinusoidal excitation: F_d (1 + a sin(ω t)).
  double force_amplitude{0.3};
  double force_omega_rad_per_s{2 * M_PI};
};

/// Parses and checks an `experiment` block; `where` is the key path of its
/// case. @throws ConfigError naming the file, the key, the value and the rule.
ExperimentSpec ReadExperimentSpec(const nlohmann::json& spec,
                                  const std::string& file,
                                  const std::string& where);

}  // namespace mfstudy::study
