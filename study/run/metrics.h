#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study/config/config.h"
#include "study/run/run_outcome.h"

namespace mfstudy::study {

/// Contact over a run, from its log: a tick is in contact when its depth is
/// positive; a loss is a stretch of ticks out of contact after the first
/// in contact, lasting from its first tick to the next tick in contact (or
/// the end of the log).
struct ContactSummary {
  /// Time of the first tick in contact; negative if the tool never touched.
  double first_contact_s{-1};
  /// Depth at the first tick [m] (positive: the run starts inside).
  double initial_depth_m{0};
  int losses{0};
  double lost_s{0}, longest_loss_s{0};
  /// Start of the first loss; negative if contact was never lost.
  double first_loss_s{-1};
};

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
  ContactSummary contact() const;
  /// Why a run whose every tick was solved is still not ok
  /// (docs/outputs.md): it never touched the surface; it started inside it,
  /// pressing harder than twice the desired normal force plus 1 N (a start
  /// that already presses about as asked is a start in contact, not a
  /// mistake); it lost contact after the first; a link went into the
  /// surface; or it left a joint bound by more than kViolationTolerance.
  /// Empty when none holds.
  std::vector<RunReason> physical_reasons() const;
  /// The metrics of the records added (documented in docs/outputs.md), with
  /// the run's solver statistics and wall time.
  nlohmann::json metrics(const nlohmann::json& solver, double wall_s) const;
  /// When each joint reached (within 1e-6) or exceeded (by more than 1e-9)
  /// each of its bounds: [{joint (1-based), bound, kind, t_start_s, t_end_s,
  /// extreme}], at most 200 events.
  nlohmann::json limit_events() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

ContactSummary CalcContactSummary(const std::vector<TickRecord>& ticks);

/// A value beyond a joint bound by more than this is a violation.
constexpr double kViolationTolerance = 1e-9;

}  // namespace mfstudy::study
