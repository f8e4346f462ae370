#pragma once

// Whether a run's force loop converged, from its logged normal force: the
// rule behind metrics.force_stability (docs/stability.md, "The verdict").
//
// From the first tick in contact on, the signed normal force error e = F − F_d
// (the sensor's reading, as the controller saw it) is cut into windows of
// `window_ticks`; a window's envelope is half its range (max e − min e) / 2,
// which a constant offset such as a sensor bias does not enter. Then:
//   - growth rate σ: the least-squares slope of ln(envelope) against the
//     windows' mid-times, from the first window to the first settled one (at
//     or below the floor, or a thousandth of the first window's envelope),
//     that one counted at that level (so an error that settles within a
//     window gives a bound: it decays at least this fast); a run stopped
//     within its first window: ln(e / the error's size at the first contact)
//     over the time since;
//   - frequency: the error's turning points (sign changes of its tick-to-tick
//     change) in the windows above the floor, two per period;
//   - diverging, and the run stops there: the tool pressed harder than asked
//     by `growth_factor` times the error's size at the first contact (at
//     least `growth_band_N`; pressing is what a growing oscillation does
//     without bound, while a lift-off only takes e to −F_d), or the
//     envelope rose in each of `growth_windows` windows in a row, by
//     `growth_factor` in all, to above `growth_band_N`; at the end: σ times
//     the fitted span is at least ln(growth_factor) and the last envelope is
//     above growth_band_N;
//   - converging: the last envelope is at or below the floor, or within
//     growth_band_N with the envelope not doubled over the fitted span (σ
//     times the span below ln 2): what is left is below the run's force band;
//   - limit_cycle: neither: the error stays above the band (or grows within
//     it).

#include <optional>
#include <string>
#include <vector>

#include "study/run/run_metrics.h"
#include "study/run/run_status.h"

namespace mfstudy::study {

struct StabilityOptions {
  long window_ticks{25};
  /// An envelope at or below this is settled [N] (the sensor's resolution).
  double floor_N{1e-6};
  /// A growth counts once the envelope is above this [N].
  double growth_band_N{0.5};
  double growth_factor{4};
  long growth_windows{3};

  bool IsValid(std::string* why = nullptr) const;
};

/// Fed the run's ticks in order; says when the loop has diverged and, at the
/// end, its verdict.
class ForceStabilityMonitor {
 public:
  ForceStabilityMonitor(const StabilityOptions& options, double tick_s);

  /// One tick: its time, whether the tool is in contact, e = F − F_d [N].
  void Add(double t_s, bool in_contact, double error_N);
  /// Whether the envelope has grown as the diverging rule says.
  bool diverged() const { return stopped_at_s_.has_value(); }
  /// The verdict and its numbers; nullopt before two ticks in contact.
  std::optional<ForceStabilityMetrics> Calc() const;

 private:
  void CloseWindow();
  std::optional<ForceStabilityMetrics> CalcClosed() const;

  StabilityOptions options_;
  double tick_s_;
  bool started_{false};
  double since_s_{0};
  // The window being filled.
  long count_{0};
  double lo_{0}, hi_{0}, start_s_{0};
  long turns_{0};
  std::optional<double> last_error_, last_change_;
  // The windows closed: envelope, mid-time, turning points.
  std::vector<double> envelope_, mid_s_;
  std::vector<long> window_turns_;
  std::optional<double> stopped_at_s_;
  // ln(e / the error's size at the first contact) / time, at a stop by that
  // rule.
  std::optional<double> stop_growth_per_s_;
  // The error at the first contact, at least growth_band_N.
  double reference_N_{0};
};

/// The reason a verdict other than converging gives, with the numbers.
std::optional<RunReason> StabilityReason(const ForceStabilityMetrics& metrics);

}  // namespace mfstudy::study
