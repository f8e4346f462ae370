#pragma once

#include <optional>

#include "study/config/config.h"
#include "study/run/run_metrics.h"

namespace mfstudy::study {

/// The loop model's prediction (control/force_loop_model.h) for a run whose
/// loop it models: a spring contact of one stiffness (linear, or
/// Kelvin–Voigt without damping, no schedule or regions), ideal joints or
/// the PI velocity servo, whose contact frequency is the normal stiffness
/// through the arm's inertia at q0 (k_f n·J M⁻¹ Jᵀn), with at most 50
/// ticks of delay. With an online estimator, the loop its k̂_f would make if
/// it stayed at its start. nullopt for any other run.
std::optional<ForceStabilityMetrics::Prediction> PredictForceLoop(
    const RunConfig& config);

}  // namespace mfstudy::study
