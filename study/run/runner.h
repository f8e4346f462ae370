#pragma once

#include <functional>
#include <string>
#include <vector>

#include "control/motion_force_qp.h"
#include "study/config/config.h"
#include "study/run/run_log.h"
#include "study/run/run_outcome.h"
#include "study/run/run_status.h"

namespace mfstudy::study {

/// Receives a run's tick records as they are logged: files written while the
/// run goes, so that the run holds none of its log in memory.
class TickSink {
 public:
  virtual ~TickSink() = default;
  virtual void Add(const TickRecord& record) = 0;
  /// Forgets every record so far: the run failed and keeps no log.
  virtual void Discard() = 0;
};

/// Progress callback: (simulated time, duration) in seconds.
using ProgressFn = std::function<void(double, double)>;

/// Sees each tick's QP as assembled, before the controller solves it (the
/// benchmarks replay a run's QPs).
using QpObserver = std::function<void(const control::VelocityQp&)>;

/// Simulates one run: the plant on its engine and the run's controller at the
/// control rate, every tick logged. Never throws: a run that cannot start
/// (the plant refuses the model, the log would not fit in memory) or stops
/// is `failed` with the reason, so it fails that run only.
RunOutcome SimulateRun(const RunConfig& config, const ProgressFn& progress = {},
                       const QpObserver& observe_qp = {});

/// The same with every record sent to `sink` as it is logged instead of kept
/// (the outcome's log is empty): memory flat in the run's duration.
/// `log_read_later`: the log will be read back whole (for the report), so a
/// run whose log would not fit in memory fails before it starts, as with
/// SimulateRun.
/// @throws what the sink throws (a write that failed): the output fails, not
///         the run.
RunOutcome StreamRun(const RunConfig& config, TickSink* sink,
                     bool log_read_later, const ProgressFn& progress = {});

}  // namespace mfstudy::study
