#include "study/run/stiffness_segments.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "study/identify/identify.h"

namespace mfstudy::study {
namespace {

bool Differs(double a, double b) {
  return std::abs(a - b) > 1e-12 * std::max(std::abs(a), std::abs(b));
}

std::optional<double> Finite(double v) {
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

// Since when a condition has held, up to the last tick seen.
struct HeldSince {
  std::optional<double> since;
  void Add(bool holds, double t_s) {
    if (!holds) {
      since.reset();
    } else if (!since) {
      since = t_s;
    }
  }
};

struct Segment {
  double start_s{}, settled_s{}, end_s{};
  // k_material before (NaN for the first segment) and after the change.
  double from{std::numeric_limits<double>::quiet_NaN()}, to{};
  // Whether the last tick in contact changed the material.
  bool changing{true};
  // What is measured from the change's last tick on: started again at every
  // tick of the change.
  struct SinceChange {
    HeldSince force_band, k_f_band;
    long sd_ticks{0}, sd_covered{0};
    ContactLog fit_log;
    double depth_sum{0};
    long depth_count{0};
  } since;
  double max_error_N{0};
  double transient_ss{0}, after_ss{0};
  long transient_ticks{0}, after_ticks{0}, beyond_bound_ticks{0};
  double last_hat{}, last_sd{std::numeric_limits<double>::quiet_NaN()},
      last_true{};
  // FitOffline's answer, once the segment has ended (its log then dropped,
  // so that a long run keeps one segment's samples at a time).
  std::optional<OfflineFit> fit;
};

// The plant's law fitted to the segment, as tangent stiffness at the mean
// depth in contact.
OfflineFit FitOffline(const Segment& s, const model::ContactParams& plant) {
  OfflineFit out;
  out.law = std::string(model::ToString(plant.law));
  if (s.since.depth_count < 10) {
    out.status = "too_few_samples";
    return out;
  }
  try {
    const LawFit fit =
        FitContactLaw(s.since.fit_log, plant.law, IdentifyOptions{});
    out.status = ToString(fit.status);
    const auto [k, k_se] = fit.parameters.at("k");
    model::ContactParams fitted = plant;
    if (fit.parameters.count("n"))
      fitted.exponent = fit.parameters.at("n").first;
    const double depth = s.since.depth_sum / s.since.depth_count;
    const double tangent = model::CalcTangentStiffness(fitted, k, depth);
    const double truth = model::CalcTangentStiffness(plant, s.to, depth);
    // The standard error of k scaled as k is; n's own error left out.
    out.values = OfflineFit::Values{
        Finite(tangent), Finite(k > 0 ? k_se * tangent / k : NAN),
        Finite(truth),
        Finite(truth > 0 ? std::abs(tangent - truth) / truth : NAN),
        Finite(fit.rms_N)};
  } catch (const std::invalid_argument& e) {
    out.status = "unidentifiable";
    out.message = e.what();
  }
  return out;
}

}  // namespace

struct StiffnessSegments::State {
  explicit State(const RunConfig& c) : cfg(c) {}
  const RunConfig& cfg;
  std::vector<Segment> segments;
  std::optional<double> last_material;  // at the last tick in contact

  void Begin(const TickRecord& r) {
    if (!segments.empty()) {
      Segment& last = segments.back();
      last.fit = FitOffline(last, cfg.plant.contact);
      last.since.fit_log = ContactLog{};
    }
    Segment s;
    s.start_s = s.settled_s = s.end_s = r.t_s;
    if (last_material) s.from = *last_material;
    s.to = r.k_material;
    segments.push_back(std::move(s));
  }

  void AddToSegment(Segment& s, const TickRecord& r, bool beyond_bound) {
    s.end_s = r.t_s;
    const double error = r.normal_force_error_N;
    s.max_error_N = std::max(s.max_error_N, error);
    if (r.t_s < s.settled_s + cfg.report.recovery_s) {
      s.transient_ss += error * error;
      ++s.transient_ticks;
    } else {
      s.after_ss += error * error;
      ++s.after_ticks;
    }
    s.beyond_bound_ticks += beyond_bound;
    s.since.force_band.Add(error <= cfg.report.recovery_band_N, r.t_s);
    if (r.k_f_true_N_per_m > 0) {
      const double k_error = std::abs(r.k_f_hat_N_per_m - r.k_f_true_N_per_m);
      s.since.k_f_band.Add(k_error <= kKfBand * r.k_f_true_N_per_m, r.t_s);
      if (std::isfinite(r.k_f_hat_sd_N_per_m)) {
        ++s.since.sd_ticks;
        s.since.sd_covered += k_error <= 2 * r.k_f_hat_sd_N_per_m;
      }
      s.last_hat = r.k_f_hat_N_per_m;
      s.last_sd = r.k_f_hat_sd_N_per_m;
      s.last_true = r.k_f_true_N_per_m;
      s.since.depth_sum += r.depth_m;
      ++s.since.depth_count;
    }
    if (s.since.fit_log.t_s.size() < kMaxFitTicks) {
      s.since.fit_log.t_s.push_back(r.t_s);
      s.since.fit_log.depth_m.push_back(r.depth_m);
      s.since.fit_log.force_N.push_back(r.force_N);
      s.since.fit_log.depth_rate_m_per_s.push_back(r.depth_rate_m_per_s);
    }
  }

  void Add(const TickRecord& r, bool beyond_bound) {
    const bool in_contact = r.k_material > 0;
    if (in_contact &&
        (!last_material || Differs(r.k_material, *last_material))) {
      if (segments.empty() || !segments.back().changing) {
        Begin(r);
      } else {
        segments.back().to = r.k_material;
      }
      // Until the change ends, what is measured after it starts again.
      Segment& s = segments.back();
      s.settled_s = r.t_s;
      s.since = Segment::SinceChange{};
    } else if (in_contact && !segments.empty()) {
      segments.back().changing = false;
    }
    if (in_contact) last_material = r.k_material;
    if (!segments.empty()) AddToSegment(segments.back(), r, beyond_bound);
  }
};

StiffnessSegments::StiffnessSegments(const RunConfig& config)
    : state_(std::make_unique<State>(config)) {}
StiffnessSegments::~StiffnessSegments() = default;
StiffnessSegments::StiffnessSegments(StiffnessSegments&&) noexcept = default;
StiffnessSegments& StiffnessSegments::operator=(StiffnessSegments&&) noexcept =
    default;

void StiffnessSegments::Add(const TickRecord& record, bool beyond_bound) {
  state_->Add(record, beyond_bound);
}

std::vector<StiffnessSegment> StiffnessSegments::segments() const {
  const State& st = *state_;
  std::vector<StiffnessSegment> out;
  for (const Segment& s : st.segments) {
    auto after = [&](const HeldSince& h) {
      return h.since ? std::optional<double>(*h.since - s.settled_s)
                     : std::nullopt;
    };
    auto rms = [](double ss, long n) {
      return n > 0 ? std::optional<double>(std::sqrt(ss / n)) : std::nullopt;
    };
    StiffnessSegment seg;
    seg.start_s = s.start_s;
    seg.change_end_s = s.settled_s;
    seg.end_s = s.end_s;
    seg.from_k_material = Finite(s.from);
    seg.to_k_material = s.to;
    seg.force_within_band_after_s = after(s.since.force_band);
    seg.recovered = seg.force_within_band_after_s.has_value() &&
                    *seg.force_within_band_after_s <= st.cfg.report.recovery_s;
    seg.k_f_within_5pct_after_s = after(s.since.k_f_band);
    seg.max_normal_force_error_N = s.max_error_N;
    seg.transient_rms_N = rms(s.transient_ss, s.transient_ticks);
    seg.after_rms_N = rms(s.after_ss, s.after_ticks);
    seg.beyond_bound_ticks = s.beyond_bound_ticks;
    if (s.since.sd_ticks > 0)
      seg.within_2sd_fraction =
          static_cast<double>(s.since.sd_covered) / s.since.sd_ticks;
    if (s.since.depth_count) {
      seg.final_k_f_hat_N_per_m = s.last_hat;
      seg.final_k_f_true_N_per_m = s.last_true;
    }
    seg.final_k_f_hat_sd_N_per_m = Finite(s.last_sd);
    seg.offline_fit = s.fit ? *s.fit : FitOffline(s, st.cfg.plant.contact);
    out.push_back(std::move(seg));
  }
  return out;
}

}  // namespace mfstudy::study
