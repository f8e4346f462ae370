#include "study/run/metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "study/run/force_loop_prediction.h"
#include "study/run/force_stability.h"
#include "study/run/stiffness_segments.h"

namespace mfstudy::study {
namespace {

// "Steady" is the last 10 % of the run.
constexpr double kSteadyFraction = 0.9;

// A run lists at most this many limit events.
constexpr size_t kMaxLimitEvents = 200;

// Each link that went more than kLinkTolerance_m into the surface: its
// deepest reach, its ticks and when it first did.
constexpr double kLinkTolerance_m = 1e-3;

// One kind of joint bound: q, the plant's θ̇, or the contact torque τ.
struct BoundChannel {
  long ViolationTicks::*ticks;  // results.json's `violations`
  const char* name;             // in a reason
  const char* unit;
  JointBound lo_bound, hi_bound;  // in a limit event
  Eigen::VectorXd TickRecord::*value;
  const Eigen::VectorXd control::JointBounds::*lo;
  const Eigen::VectorXd control::JointBounds::*hi;
};
const BoundChannel kBoundChannels[] = {
    {&ViolationTicks::joint_position, "joint position", "rad",
     JointBound::kQMin, JointBound::kQMax, &TickRecord::q,
     &control::JointBounds::q_min, &control::JointBounds::q_max},
    {&ViolationTicks::joint_velocity, "joint velocity", "rad/s",
     JointBound::kDqMin, JointBound::kDqMax, &TickRecord::dq,
     &control::JointBounds::dq_min, &control::JointBounds::dq_max},
    {&ViolationTicks::joint_torque, "joint torque", "N m", JointBound::kTauMin,
     JointBound::kTauMax, &TickRecord::tau, &control::JointBounds::tau_min,
     &control::JointBounds::tau_max}};

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// Contact tick by tick (ContactSummary's rules).
class ContactTracker {
 public:
  void Add(const TickRecord& r) {
    if (count_ == 0) c_.initial_depth_m = r.depth_m;
    if (count_ == 1) dt_ = r.t_s - t_first_;  // one tick
    if (count_ == 0) t_first_ = r.t_s;
    ++count_;
    t_last_ = r.t_s;
    const bool in_contact = r.depth_m > 0;
    if (c_.first_contact_s < 0) {
      if (in_contact) c_.first_contact_s = r.t_s;
      return;
    }
    if (!in_contact && loss_start_ < 0) {
      loss_start_ = r.t_s;
      ++c_.losses;
      if (c_.first_loss_s < 0) c_.first_loss_s = r.t_s;
    } else if (in_contact && loss_start_ >= 0) {
      EndLoss(&c_, r.t_s);
    }
  }
  // A loss still open at the end lasts to one tick after the last.
  ContactSummary Summary() const {
    ContactSummary c = c_;
    if (loss_start_ >= 0) {
      ContactTracker copy = *this;
      copy.EndLoss(&c, t_last_ + dt_);
    }
    return c;
  }

 private:
  void EndLoss(ContactSummary* c, double t_end) {
    const double length = t_end - loss_start_;
    c->lost_s += length;
    c->longest_loss_s = std::max(c->longest_loss_s, length);
    loss_start_ = -1;
  }
  ContactSummary c_;
  size_t count_{0};
  double t_first_{0}, t_last_{0}, dt_{0};
  double loss_start_{-1};
};

// Ticks where some joint was beyond a bound by more than kViolationTolerance,
// and by how much at most.
struct Violation {
  long ticks = 0;
  double worst = 0;
};

// One joint's side of one bound kind (q_max of joint 3, say): its events.
// 0: inside, 1: at the bound (within 1e-6), 2: beyond it by more than 1e-9.
struct BoundSide {
  int current{0};
  double t0{0}, extreme{0};
  std::vector<LimitEvent> events;  // at most kMaxLimitEvents
};

// A target that does not move on a material that does not change: the only
// runs whose lasting oscillation is the loop's own rather than its answer to
// the reference or the material.
bool HasConstantTarget(const RunConfig& cfg) {
  const model::ContactParams& law = cfg.plant.contact;
  return cfg.reference.type == ReferenceType::kFixedPoint &&
         cfg.reference.force_amplitude == 0 && law.stiffness_schedule.empty() &&
         law.stiffness_regions.empty();
}

// The verdict's floor is what the force sensor cannot resolve (4 σ of its
// noise and its quantum); a growth counts above the run's force band.
StabilityOptions MakeStabilityOptions(const RunConfig& cfg) {
  StabilityOptions o;
  o.floor_N = std::max(o.floor_N, 4 * cfg.sensors.force_noise_N +
                                      cfg.sensors.force_quantization_N);
  o.growth_band_N = cfg.report.force_band_N;
  return o;
}

}  // namespace

struct RunAnalysis::State {
  explicit State(const RunConfig& config) : cfg(config) {
    for (size_t c = 0; c < 3; ++c)
      sides[c].resize(2 * (cfg.bounds.*kBoundChannels[c].lo).size());
    const model::ContactParams& law = cfg.plant.contact;
    if (cfg.controller.k_f_estimator || !law.stiffness_schedule.empty() ||
        !law.stiffness_regions.empty() || cfg.report.k_f_segments)
      segments.emplace(cfg);
    if (HasConstantTarget(cfg))
      stability.emplace(MakeStabilityOptions(cfg), cfg.tick_s());
  }
  const RunConfig& cfg;
  size_t count{0};
  // What later ticks need of earlier ones: the first tick's start, the last
  // tick's time, ‖τ‖ and command, the one before's command.
  struct Start {
    double depth_m, force_N, force_desired_N;
  };
  std::optional<Start> first;
  struct Previous {
    double t_s, tau_norm_Nm;
  };
  std::optional<Previous> last;
  Eigen::VectorXd last_w, before_last_w;
  ContactTracker contact;
  // The force loop's verdict, for a run with a constant target.
  std::optional<ForceStabilityMonitor> stability;
  // ‖τ‖: its sum, its integral, its sum over the steady part.
  double sum_tau{0}, j_tau{0}, steady_sum{0};
  long steady_count{0};
  // The errors' maxima for t ≥ settle_s and since the first contact.
  struct Maxima {
    double position = 0, force = 0, normal_force = 0, orientation = 0;
    void Add(const TickRecord& r) {
      position = std::max(position, r.position_error_m);
      force = std::max(force, r.force_error_N);
      normal_force = std::max(normal_force, r.normal_force_error_N);
      orientation = std::max(orientation, r.orientation_error_rad);
    }
  } settled, since_contact;
  bool touched{false};
  std::array<Violation, 3> violations;
  std::map<std::string, LinkPenetration> links;
  std::vector<std::string> link_order;
  // Chattering: total variation of ω, over the run and after settle_s, and
  // reversals of a joint's command after settle_s.
  double tv{0}, tv_settled{0};
  long reversals{0};
  std::array<std::vector<BoundSide>, 3> sides;
  // k̂_f against the material's stiffness over the ticks in contact.
  struct KfTracking {
    bool any{false};
    double last_hat{0}, last_true{0};
    std::optional<double> within_since;
    long sd_ticks{0}, sd_covered{0};
  } kf;
  // For runs with an estimator, a material that changes or
  // report.k_f_segments.
  std::optional<StiffnessSegments> segments;

  void AddKf(const TickRecord& r) {
    if (!(r.k_f_true_N_per_m > 0)) return;
    kf.any = true;
    kf.last_hat = r.k_f_hat_N_per_m;
    kf.last_true = r.k_f_true_N_per_m;
    const double error = std::abs(r.k_f_hat_N_per_m - r.k_f_true_N_per_m);
    if (error > kKfBand * r.k_f_true_N_per_m) {
      kf.within_since.reset();
    } else if (!kf.within_since) {
      kf.within_since = r.t_s;
    }
    if (std::isfinite(r.k_f_hat_sd_N_per_m)) {
      ++kf.sd_ticks;
      kf.sd_covered += error <= 2 * r.k_f_hat_sd_N_per_m;
    }
  }

  void AddTorque(const TickRecord& r) {
    sum_tau += r.tau_norm_Nm;
    if (last)
      j_tau += 0.5 * (r.tau_norm_Nm + last->tau_norm_Nm) * (r.t_s - last->t_s);
    if (r.t_s >= kSteadyFraction * cfg.duration_s) {
      steady_sum += r.tau_norm_Nm;
      ++steady_count;
    }
  }
  void AddErrors(const TickRecord& r) {
    touched = touched || r.depth_m > 0;
    if (r.t_s >= cfg.settle_s) settled.Add(r);
    if (touched) since_contact.Add(r);
  }
  // Whether some joint was past a bound this tick.
  bool AddViolations(const TickRecord& r) {
    bool beyond = false;
    for (size_t c = 0; c < 3; ++c) {
      const BoundChannel& ch = kBoundChannels[c];
      const Eigen::VectorXd& v = r.*ch.value;
      const double over = std::max((v - cfg.bounds.*ch.hi).maxCoeff(),
                                   (cfg.bounds.*ch.lo - v).maxCoeff());
      if (over > kViolationTolerance) {
        ++violations[c].ticks;
        violations[c].worst = std::max(violations[c].worst, over);
        beyond = true;
      }
    }
    return beyond;
  }
  void AddLinks(const TickRecord& r) {
    const std::vector<model::LinkCapsule>& capsules =
        cfg.robot_model().link_capsules();
    // A link with several shapes counts a tick once, at its deepest.
    std::map<std::string, double> deepest;
    for (Eigen::Index i = 0; i < r.link_depths_m.size(); ++i) {
      if (!(r.link_depths_m[i] > kLinkTolerance_m)) continue;
      double& d = deepest[capsules.at(i).link];
      d = std::max(d, r.link_depths_m[i]);
    }
    for (const auto& [name, depth] : deepest) {
      auto [it, fresh] = links.try_emplace(name);
      LinkPenetration& p = it->second;
      if (fresh) {
        p.link = name;
        p.first_s = r.t_s;
        link_order.push_back(name);
      }
      ++p.ticks;
      p.max_depth_m = std::max(p.max_depth_m, depth);
    }
  }
  void AddChattering(const TickRecord& r) {
    if (count == 0) return;
    const double step = (r.omega - last_w).lpNorm<1>();
    tv += step;
    if (r.t_s > cfg.settle_s) {
      tv_settled += step;
      if (count > 1) {
        const Eigen::ArrayXd d1 = (r.omega - last_w).array(),
                             d0 = (last_w - before_last_w).array();
        // A reversal counts only above round-off (1e-9 rad/s per tick).
        reversals +=
            ((d1 * d0 < 0) && (d1.abs() > 1e-9) && (d0.abs() > 1e-9)).count();
      }
    }
  }
  // Each joint's bound sides: an event when the state changes, ended at the
  // last tick in it.
  void AddLimitEvents(const TickRecord* r) {
    for (size_t c = 0; c < 3; ++c) {
      const BoundChannel& ch = kBoundChannels[c];
      for (size_t k = 0; k < sides[c].size(); ++k) {
        const int i = static_cast<int>(k / 2), side = static_cast<int>(k % 2);
        const double bound =
            side == 0 ? (cfg.bounds.*ch.lo)[i] : (cfg.bounds.*ch.hi)[i];
        const double sign = side == 0 ? -1.0 : 1.0;  // beyond: sign·(v − b) > 0
        BoundSide& b = sides[c][k];
        int s = 0;
        double v = 0;
        if (r) {
          v = (r->*ch.value)[i];
          const double over = sign * (v - bound);
          s = over > 1e-9 ? 2 : (over > -1e-6 ? 1 : 0);
        }
        if (s != b.current) {
          if (b.current != 0 && b.events.size() < kMaxLimitEvents)
            b.events.push_back({i + 1, side == 0 ? ch.lo_bound : ch.hi_bound,
                                b.current == 2 ? LimitEventKind::kExceeded
                                               : LimitEventKind::kReached,
                                b.t0, last->t_s, b.extreme});
          b.current = s;
          if (r) {
            b.t0 = r->t_s;
            b.extreme = v;
          }
        }
        if (r && b.current != 0)
          b.extreme =
              sign > 0 ? std::max(b.extreme, v) : std::min(b.extreme, v);
      }
    }
  }
};

RunAnalysis::RunAnalysis(const RunConfig& config)
    : state_(std::make_unique<State>(config)) {}
RunAnalysis::~RunAnalysis() = default;
RunAnalysis::RunAnalysis(RunAnalysis&&) noexcept = default;
RunAnalysis& RunAnalysis::operator=(RunAnalysis&&) noexcept = default;

void RunAnalysis::Add(const TickRecord& r) {
  State& s = *state_;
  if (!s.first)
    s.first = State::Start{r.depth_m, r.f_W.norm(), r.force_desired_N};
  s.contact.Add(r);
  s.AddTorque(r);
  s.AddErrors(r);
  const bool beyond_bound = s.AddViolations(r);
  if (s.segments) s.segments->Add(r, beyond_bound);
  s.AddLinks(r);
  s.AddChattering(r);
  s.AddLimitEvents(&r);
  s.AddKf(r);
  if (s.stability)
    s.stability->Add(r.t_s, r.depth_m > 0, r.force_N - r.force_desired_N);
  s.last = State::Previous{r.t_s, r.tau_norm_Nm};
  s.before_last_w.swap(s.last_w);  // no allocation once both are sized
  s.last_w = r.omega;
  ++s.count;
}

size_t RunAnalysis::ticks() const { return state_->count; }

bool RunAnalysis::force_diverged() const {
  return state_->stability && state_->stability->diverged();
}

ContactSummary RunAnalysis::contact() const {
  return state_->contact.Summary();
}

std::vector<RunReason> RunAnalysis::physical_reasons() const {
  const State& s = *state_;
  std::vector<RunReason> reasons;
  if (s.count == 0) return reasons;
  if (s.stability)
    if (const auto verdict = s.stability->Calc())
      if (auto reason = StabilityReason(*verdict))
        reasons.push_back(std::move(*reason));
  const ContactSummary c = contact();
  if (c.first_contact_s < 0)
    reasons.push_back({"never touched the surface",
                       {ReasonKind::kNeverTouched,
                        std::numeric_limits<double>::quiet_NaN(), ""}});
  const State::Start& start = *s.first;
  const double start_force_N = start.force_N;
  const double allowed_N = 2 * std::abs(start.force_desired_N) + 1.0;
  if (start.depth_m > 0 && start_force_N > allowed_N) {
    reasons.push_back(
        {Format("starts %.3g m inside the surface, pressing %.4g N (more than "
                "%.4g N: twice the desired force plus 1 N)",
                start.depth_m, start_force_N, allowed_N),
         {ReasonKind::kStartsInside, start.depth_m, "m"}});
  }
  if (c.losses > 0) {
    reasons.push_back(
        {"lost contact " + std::to_string(c.losses) +
             " time(s) after the first" +
             Format(" contact, %.6g s in all (longest %.6g s, first at t = "
                    "%.6g s)",
                    c.lost_s, c.longest_loss_s, c.first_loss_s),
         {ReasonKind::kLostContact, c.lost_s, "s"}});
  }
  for (const std::string& name : s.link_order) {
    const LinkPenetration& p = s.links.at(name);
    reasons.push_back(
        {"link " + p.link +
             Format(" went up to %.3g m into the surface on ", p.max_depth_m) +
             std::to_string(p.ticks) +
             Format(" ticks (first at t = %.6g s)", p.first_s),
         {ReasonKind::kLinkInSurface, p.max_depth_m, "m"}});
  }
  static const ReasonKind kBoundReasons[] = {ReasonKind::kJointPosition,
                                             ReasonKind::kJointVelocity,
                                             ReasonKind::kJointTorque};
  for (size_t k = 0; k < 3; ++k) {
    const Violation& v = s.violations[k];
    if (v.ticks > 0) {
      reasons.push_back({std::string(kBoundChannels[k].name) +
                             " beyond its bounds on " +
                             std::to_string(v.ticks) +
                             Format(" ticks, by up to %.3g ", v.worst) +
                             kBoundChannels[k].unit,
                         {kBoundReasons[k], v.worst, kBoundChannels[k].unit}});
    }
  }
  return reasons;
}

RunMetrics RunAnalysis::metrics(const SolverSummary& solver,
                                double wall_s) const {
  const State& s = *state_;
  const RunConfig& cfg = s.cfg;
  RunMetrics m;
  m.steady_tau_norm_Nm = s.steady_count ? s.steady_sum / s.steady_count : 0.0;
  m.mean_tau_norm_Nm = s.count == 0 ? 0.0 : s.sum_tau / s.count;
  m.J_tau_Nms = s.j_tau;
  auto maxima = [&](const State::Maxima& x) {
    ErrorMaxima e{x.position, x.force, x.normal_force, std::nullopt};
    if (cfg.orientation.enabled) e.orientation_rad = x.orientation;
    return e;
  };
  m.settled = maxima(s.settled);
  if (s.touched) m.since_contact = maxima(s.since_contact);
  m.contact = contact();
  for (size_t k = 0; k < 3; ++k)
    m.violations.*kBoundChannels[k].ticks = s.violations[k].ticks;
  for (const std::string& name : s.link_order)
    m.link_penetrations.push_back(s.links.at(name));
  const double t_end = s.last ? s.last->t_s : 0.0;
  const double settled_s = std::max(1e-12, t_end - cfg.settle_s);
  m.chattering = {t_end > 0 ? s.tv / t_end : 0.0, s.tv_settled / settled_s,
                  s.reversals / settled_s};
  if (solver.certificate) {
    m.rnn_gap_max = solver.certificate->rnn_gap_max;
    m.rnn_gap_bound_max = solver.certificate->rnn_gap_bound_max;
  }
  m.kkt_residual_max = solver.kkt_residual_max;
  KfEstimateMetrics& k = m.k_f_estimate;
  if (s.kf.any) {
    k.final_N_per_m = s.kf.last_hat;
    k.final_true_N_per_m = s.kf.last_true;
    k.final_relative_error =
        std::abs(s.kf.last_hat - s.kf.last_true) / s.kf.last_true;
  }
  k.within_5pct_since_s = s.kf.within_since;
  if (s.kf.sd_ticks > 0)
    k.within_2sd_fraction =
        static_cast<double>(s.kf.sd_covered) / s.kf.sd_ticks;
  k.recovery_band_N = cfg.report.recovery_band_N;
  k.recovery_s = cfg.report.recovery_s;
  if (s.segments) k.segments = s.segments->segments();
  if (s.stability) m.force_stability = s.stability->Calc();
  if (m.force_stability) m.force_stability->predicted = PredictForceLoop(cfg);
  m.simulated_s = t_end;
  m.wall_s = wall_s;
  return m;
}

std::vector<LimitEvent> RunAnalysis::limit_events() const {
  // The events still open end at the last tick: close them on a copy.
  State s_copy_sides = State(state_->cfg);
  s_copy_sides.sides = state_->sides;
  s_copy_sides.last = state_->last;
  std::vector<LimitEvent> events;
  if (state_->count == 0) return events;
  s_copy_sides.AddLimitEvents(nullptr);
  // In the order of the channels, joints and sides, each side's in time.
  for (size_t c = 0; c < 3; ++c)
    for (const BoundSide& b : s_copy_sides.sides[c])
      for (const LimitEvent& e : b.events)
        if (events.size() < kMaxLimitEvents) events.push_back(e);
  return events;
}

ContactSummary CalcContactSummary(const std::vector<TickRecord>& ticks) {
  ContactTracker t;
  for (const TickRecord& r : ticks) t.Add(r);
  return t.Summary();
}

}  // namespace mfstudy::study
