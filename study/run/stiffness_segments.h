#pragma once

// The material's stiffness changes over a run, and how the controller's k̂_f
// and normal force fared after each (docs/outputs.md,
// `metrics.k_f_estimate.segments`), computed tick by tick.

#include <memory>
#include <vector>

#include "study/config/config.h"
#include "study/run/run_log.h"
#include "study/run/run_metrics.h"

namespace mfstudy::study {

/// k̂_f within this fraction of k_f_true counts as within 5 % (the
/// metrics' `within_5pct_since_s` and the segments' `k_f_within_5pct_after_s`).
inline constexpr double kKfBand = 0.05;

/// A change of material is a stretch of consecutive ticks in contact whose
/// k_material differs from the tick in contact before it (a step in time,
/// a ramp, a region's boundary crossed, a landing on another material). The
/// run is cut into segments: the first from the first tick in contact, each
/// next from the first tick of a change, each lasting to the tick before the
/// next change (or the run's end). In each, times are counted from the
/// change's last tick (the first: the first contact):
///  - `force_within_band_after_s`: from when the normal force error stayed
///    within `report.recovery_band_N` to the segment's end; null if it ends
///    outside. `recovered`: that time is at most `report.recovery_s`.
///  - `k_f_within_5pct_after_s`: the same for |k̂_f − k_f_true| ≤ 5 % k_f_true
///    over its ticks in contact.
///  - the normal force error's maximum, its RMS over the transient (the
///    change and `report.recovery_s` after it) and after, ticks past a joint
///    bound, the share of ticks whose error the claimed ±2σ covered, and the
///    segment's last k̂_f, claimed deviation and k_f_true.
///  - `offline_fit`: the plant's law fitted with Ceres (FitContactLaw) to the
///    segment's ticks after the change (at most kMaxFitTicks), as tangent
///    stiffness at their mean depth in contact: what an offline fit of the
///    same log gives.
class StiffnessSegments {
 public:
  static constexpr size_t kMaxFitTicks = 200000;

  explicit StiffnessSegments(const RunConfig& config);
  ~StiffnessSegments();
  StiffnessSegments(StiffnessSegments&&) noexcept;
  StiffnessSegments& operator=(StiffnessSegments&&) noexcept;

  /// `beyond_bound`: some joint was past a bound this tick.
  void Add(const TickRecord& record, bool beyond_bound);
  /// The segments so far, each fitted offline.
  std::vector<StiffnessSegment> segments() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mfstudy::study
