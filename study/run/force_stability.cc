#include "study/run/force_stability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mfstudy::study {
namespace {

std::string FormatNumbers(const char* format, double a, double b = 0,
                          double c = 0) {
  char buf[320];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// The slope of ys against xs by least squares (0 for fewer than two).
double FitSlope(const std::vector<double>& xs, const std::vector<double>& ys) {
  const size_t n = xs.size();
  if (n < 2) return 0.0;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += xs[i], my += ys[i];
  mx /= n, my /= n;
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (xs[i] - mx) * (ys[i] - my);
    sxx += (xs[i] - mx) * (xs[i] - mx);
  }
  return sxx > 0 ? sxy / sxx : 0.0;
}

}  // namespace

bool StabilityOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* rule) {
    if (why) *why = rule;
    return false;
  };
  if (window_ticks < 2) return fail("window_ticks: must be >= 2");
  if (!(floor_N > 0)) return fail("floor_N: must be > 0");
  if (!(growth_band_N >= 0)) return fail("growth_band_N: must be >= 0");
  if (!(growth_factor > 1)) return fail("growth_factor: must be > 1");
  if (growth_windows < 1) return fail("growth_windows: must be >= 1");
  return true;
}

ForceStabilityMonitor::ForceStabilityMonitor(const StabilityOptions& options,
                                             double tick_s)
    : options_(options), tick_s_(tick_s) {}

void ForceStabilityMonitor::Add(double t_s, bool in_contact, double error_N) {
  if (!started_ && !in_contact) return;
  if (!started_) {
    started_ = true;
    since_s_ = t_s;
    reference_N_ = std::max(std::abs(error_N), options_.growth_band_N);
  }
  // Pressing harder: out of contact the error is only −F_d, so a lift-off
  // is no growth.
  if (!stopped_at_s_ && error_N >= options_.growth_factor * reference_N_) {
    stopped_at_s_ = t_s;
    stop_growth_per_s_ =
        t_s > since_s_ ? std::log(error_N / reference_N_) / (t_s - since_s_)
                       : 0.0;
  }
  if (count_ == 0) {
    lo_ = hi_ = error_N;
    start_s_ = t_s;
    turns_ = 0;
  }
  lo_ = std::min(lo_, error_N);
  hi_ = std::max(hi_, error_N);
  if (last_error_) {
    const double change = error_N - *last_error_;
    if (change != 0) {
      if (last_change_ && (change > 0) != (*last_change_ > 0)) ++turns_;
      last_change_ = change;
    }
  }
  last_error_ = error_N;
  if (++count_ == options_.window_ticks) CloseWindow();
}

void ForceStabilityMonitor::CloseWindow() {
  envelope_.push_back(0.5 * (hi_ - lo_));
  mid_s_.push_back(start_s_ + 0.5 * (count_ - 1) * tick_s_);
  const double end_s = start_s_ + (count_ - 1) * tick_s_;
  window_turns_.push_back(turns_);
  count_ = 0;
  const size_t n = envelope_.size();
  const size_t g = static_cast<size_t>(options_.growth_windows);
  if (stopped_at_s_ || n <= g) return;
  bool rising = true;
  for (size_t i = n - g; i < n; ++i) rising &= envelope_[i] > envelope_[i - 1];
  if (rising && envelope_.back() > options_.growth_band_N &&
      envelope_.back() >= options_.growth_factor * envelope_[n - 1 - g])
    stopped_at_s_ = end_s;
}

std::optional<ForceStabilityMetrics> ForceStabilityMonitor::Calc() const {
  // A window the run ended in (or stopped in) counts from two ticks.
  if (count_ >= 2) {
    ForceStabilityMonitor closed = *this;
    closed.CloseWindow();
    // Closing it is not a stop: the run went to its end or stopped already.
    closed.stopped_at_s_ = stopped_at_s_;
    return closed.CalcClosed();
  }
  return CalcClosed();
}

std::optional<ForceStabilityMetrics> ForceStabilityMonitor::CalcClosed() const {
  if (envelope_.empty()) return std::nullopt;
  const double floor = options_.floor_N;
  ForceStabilityMetrics m;
  m.windows = static_cast<long>(envelope_.size());
  m.window_ticks = options_.window_ticks;
  m.floor_N = floor;
  m.since_s = since_s_;
  m.stopped_at_s = stopped_at_s_;
  m.first_envelope_N = envelope_.front();
  m.last_envelope_N = envelope_.back();
  std::vector<double> xs, ys;
  long turns = 0, above = 0;
  // The fit ends at the first window settled: at the floor, or at a
  // thousandth of the first window (what is left after is what disturbances
  // leave, not the loop's mode).
  const double settled_N = std::max(floor, 1e-3 * envelope_.front());
  for (size_t i = 0; i < envelope_.size(); ++i) {
    if (envelope_[i] > floor) {
      turns += window_turns_[i];
      ++above;
    }
    if (!xs.empty() && ys.back() <= std::log(settled_N)) continue;
    xs.push_back(mid_s_[i]);
    ys.push_back(std::log(std::max(envelope_[i], settled_N)));
  }
  // Stopped within a window: the growth from the first contact to the stop.
  m.growth_rate_per_s = xs.size() < 2 && stop_growth_per_s_
                            ? *stop_growth_per_s_
                            : FitSlope(xs, ys);
  if (turns >= 2)
    m.frequency_hz = turns / (2.0 * above * options_.window_ticks * tick_s_);
  const double span = xs.size() < 2 ? 0.0 : xs.back() - xs.front();
  const double change = m.growth_rate_per_s * span;
  const bool within_band = m.last_envelope_N <= options_.growth_band_N;
  if (stopped_at_s_ ||
      (change >= std::log(options_.growth_factor) && !within_band))
    m.verdict = StabilityVerdict::kDiverging;
  else if (m.last_envelope_N <= floor ||
           (within_band && change < std::log(2.0)))
    m.verdict = StabilityVerdict::kConverging;
  else
    m.verdict = StabilityVerdict::kLimitCycle;
  return m;
}

std::optional<RunReason> StabilityReason(const ForceStabilityMetrics& m) {
  const std::string frequency =
      m.frequency_hz
          ? FormatNumbers(", oscillating at %.4g Hz", *m.frequency_hz, 0, 0)
          : std::string(", not oscillating");
  switch (m.verdict) {
    case StabilityVerdict::kConverging:
      return std::nullopt;
    case StabilityVerdict::kLimitCycle:
      return RunReason{
          FormatNumbers(
              "the force loop did not settle (limit_cycle): the normal "
              "force error's envelope was %.4g N in the first window and "
              "%.4g N in the last (growth %.4g 1/s",
              m.first_envelope_N, m.last_envelope_N, m.growth_rate_per_s) +
              frequency + ")",
          {ReasonKind::kForceStability, m.last_envelope_N, "N"}};
    case StabilityVerdict::kDiverging: {
      std::string text = FormatNumbers(
          "the force loop diverged: the normal force error's envelope grew "
          "from %.4g N to %.4g N (growth %.4g 1/s",
          m.first_envelope_N, m.last_envelope_N, m.growth_rate_per_s);
      text += frequency + ")";
      if (m.stopped_at_s)
        text += FormatNumbers("; the run stopped at t = %.6g s",
                              *m.stopped_at_s, 0, 0);
      return RunReason{text,
                       {ReasonKind::kForceStability, m.last_envelope_N, "N"}};
    }
  }
  return std::nullopt;
}

}  // namespace mfstudy::study
