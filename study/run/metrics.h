#pragma once

#include <memory>
#include <string>
#include <vector>

#include "study/config/config.h"
#include "study/run/run_outcome.h"

namespace mfstudy::study {

/// A run's contact summary, reasons, metrics and limit events, computed tick
/// by tick as the run goes, so that nothing of the run needs to stay in
/// memory: Add every logged record in order, then read. The functions below
/// replay a whole log through one.
class RunAnalysis {
 public:
  explicit RunAnalysis(const RunConfig& config);
  ~RunAnalysis();
  RunAnalysis(RunAnalysis&&) noexcept;
  RunAnalysis& operator=(RunAnalysis&&) noexcept;

  void Add(const TickRecord& record);

  /// Records added.
  size_t ticks() const;
  /// Whether the force loop has diverged (study/run/force_stability.h): the
  /// run stops there.
  bool force_diverged() const;
  ContactSummary contact() const;
  /// Why a run whose every tick was solved is still not ok
  /// (docs/outputs.md): it never touched the surface; it started inside it,
  /// pressing harder than twice the desired normal force plus 1 N (a start
  /// that already presses about as asked is a start in contact, not a
  /// mistake); it lost contact after the first; a link went into the
  /// surface; or it left a joint bound by more than kViolationTolerance; or,
  /// for a constant target, its force loop did not converge.
  /// Empty when none holds.
  std::vector<RunReason> physical_reasons() const;
  /// The metrics of the records added (documented in docs/outputs.md), with
  /// the run's solver statistics and wall time.
  RunMetrics metrics(const SolverSummary& solver, double wall_s) const;
  /// When each joint reached (within 1e-6) or exceeded (by more than 1e-9)
  /// each of its bounds, at most 200 events: by bound kind (q, θ̇, τ), joint
  /// and side, each side's in time.
  std::vector<LimitEvent> limit_events() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

ContactSummary CalcContactSummary(const std::vector<TickRecord>& ticks);

/// A value beyond a joint bound by more than this is a violation.
constexpr double kViolationTolerance = 1e-9;

}  // namespace mfstudy::study
