#include "study/run/metrics.h"

#include <algorithm>
#include <map>
#include <cmath>
#include <cstdio>

namespace mfstudy::study {
namespace {

// "Steady" is the last 10 % of the run.
constexpr double kSteadyFraction = 0.9;

// One kind of joint bound: q, the plant's θ̇, or the contact torque τ.
struct BoundChannel {
  const char* key;   // in results.json's `violations`
  const char* name;  // in a reason
  const char* unit;
  Eigen::VectorXd TickRecord::*value;
  const Eigen::VectorXd control::JointBounds::*lo;
  const Eigen::VectorXd control::JointBounds::*hi;
};
const BoundChannel kBoundChannels[] = {
    {"joint_position", "joint position", "rad", &TickRecord::q,
     &control::JointBounds::q_min, &control::JointBounds::q_max},
    {"joint_velocity", "joint velocity", "rad/s", &TickRecord::dq,
     &control::JointBounds::dq_min, &control::JointBounds::dq_max},
    {"joint_torque", "joint torque", "N m", &TickRecord::tau,
     &control::JointBounds::tau_min, &control::JointBounds::tau_max}};

// Ticks where some joint was beyond a bound of `ch` by more than
// kViolationTolerance, and by how much at most.
struct Violation {
  long ticks = 0;
  double worst = 0;
};
Violation FindViolation(const BoundChannel& ch, const control::JointBounds& b,
                        const std::vector<TickRecord>& ticks) {
  Violation out;
  for (const TickRecord& r : ticks) {
    const Eigen::VectorXd& v = r.*ch.value;
    const double over = std::max((v - b.*ch.hi).maxCoeff(),
                                 (b.*ch.lo - v).maxCoeff());
    if (over > kViolationTolerance) {
      ++out.ticks;
      out.worst = std::max(out.worst, over);
    }
  }
  return out;
}

nlohmann::json CountViolations(const control::JointBounds& b,
                               const std::vector<TickRecord>& ticks) {
  nlohmann::json counts;
  for (const BoundChannel& ch : kBoundChannels)
    counts[ch.key] = FindViolation(ch, b, ticks).ticks;
  return counts;
}

// ‖τ‖ over the run: its mean over the last 10 %, its mean, its integral.
void AddTorqueMetrics(const RunConfig& cfg,
                      const std::vector<TickRecord>& ticks, nlohmann::json* m) {
  double j_tau = 0.0, sum_tau = 0.0, steady_sum = 0.0;
  long steady_count = 0;
  for (size_t k = 0; k < ticks.size(); ++k) {
    const TickRecord& r = ticks[k];
    sum_tau += r.tau_norm_Nm;
    if (k > 0) {
      const TickRecord& prev = ticks[k - 1];
      j_tau += 0.5 * (r.tau_norm_Nm + prev.tau_norm_Nm) * (r.t_s - prev.t_s);
    }
    if (r.t_s >= kSteadyFraction * cfg.duration_s) {
      steady_sum += r.tau_norm_Nm;
      ++steady_count;
    }
  }
  (*m)["steady_tau_norm_Nm"] = steady_count ? steady_sum / steady_count : 0.0;
  (*m)["mean_tau_norm_Nm"] = ticks.empty() ? 0.0 : sum_tau / ticks.size();
  (*m)["J_tau_Nms"] = j_tau;
}

// The errors' maxima twice: for t ≥ settle_s (the paper's steady state) and
// over the whole run from the first tick in contact on.
void AddErrorMetrics(const RunConfig& cfg, const std::vector<TickRecord>& ticks,
                     nlohmann::json* m) {
  struct Maxima {
    double position = 0, force = 0, normal_force = 0, orientation = 0;
    void Add(const TickRecord& r) {
      position = std::max(position, r.position_error_m);
      force = std::max(force, r.force_error_N);
      normal_force = std::max(normal_force, r.normal_force_error_N);
      orientation = std::max(orientation, r.orientation_error_rad);
    }
  } settled, since_contact;
  bool touched = false;
  for (const TickRecord& r : ticks) {
    touched = touched || r.depth_m > 0;
    if (r.t_s >= cfg.settle_s) settled.Add(r);
    if (touched) since_contact.Add(r);
  }
  (*m)["max_position_error_m"] = settled.position;
  (*m)["max_force_error_N"] = settled.force;
  (*m)["max_normal_force_error_N"] = settled.normal_force;
  if (cfg.orientation.enabled)
    (*m)["max_orientation_error_rad"] = settled.orientation;
  const nlohmann::json none;  // never touched: no maximum since contact
  auto since = [&](double v) { return touched ? nlohmann::json(v) : none; };
  (*m)["max_position_error_since_contact_m"] = since(since_contact.position);
  (*m)["max_force_error_since_contact_N"] = since(since_contact.force);
  (*m)["max_normal_force_error_since_contact_N"] =
      since(since_contact.normal_force);
  if (cfg.orientation.enabled) {
    (*m)["max_orientation_error_since_contact_rad"] =
        since(since_contact.orientation);
  }
}

nlohmann::json ToJson(const ContactSummary& c) {
  auto time_or_null = [](double t) {
    return t >= 0 ? nlohmann::json(t) : nlohmann::json();
  };
  return {{"first_contact_s", time_or_null(c.first_contact_s)},
          {"initial_depth_m", c.initial_depth_m},
          {"losses", c.losses},
          {"lost_s", c.lost_s},
          {"longest_loss_s", c.longest_loss_s},
          {"first_loss_s", time_or_null(c.first_loss_s)}};
}

std::string Format(const char* format, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// Chattering: total variation of the command, over the run and after
// settle_s, and how often a joint's command reverses direction after
// settle_s.
nlohmann::json CalcChattering(const RunConfig& cfg,
                              const std::vector<TickRecord>& ticks) {
  const double t_end = ticks.empty() ? 0.0 : ticks.back().t_s;
  double tv = 0.0, tv_settled = 0.0;
  long reversals = 0;
  for (size_t k = 1; k < ticks.size(); ++k) {
    const TickRecord& r = ticks[k];
    const TickRecord& prev = ticks[k - 1];
    const double step = (r.w - prev.w).lpNorm<1>();
    tv += step;
    if (r.t_s > cfg.settle_s) {
      tv_settled += step;
      if (k > 1) {
        const Eigen::ArrayXd d1 = (r.w - prev.w).array(),
                             d0 = (prev.w - ticks[k - 2].w).array();
        // A reversal counts only above round-off (1e-9 rad/s per tick).
        reversals +=
            ((d1 * d0 < 0) && (d1.abs() > 1e-9) && (d0.abs() > 1e-9)).count();
      }
    }
  }
  const double settled_s = std::max(1e-12, t_end - cfg.settle_s);
  return {{"total_variation_rad_per_s2", t_end > 0 ? tv / t_end : 0.0},
          {"settled_total_variation_rad_per_s2", tv_settled / settled_s},
          {"settled_reversals_per_s", reversals / settled_s}};
}

}  // namespace

ContactSummary CalcContactSummary(const std::vector<TickRecord>& ticks) {
  ContactSummary c;
  if (ticks.empty()) return c;
  c.initial_depth_m = ticks.front().depth_m;
  const double dt =
      ticks.size() > 1 ? ticks[1].t_s - ticks[0].t_s : 0.0;  // one tick
  double loss_start = -1;
  auto end_loss = [&](double t_end) {
    const double length = t_end - loss_start;
    c.lost_s += length;
    c.longest_loss_s = std::max(c.longest_loss_s, length);
    loss_start = -1;
  };
  for (const TickRecord& r : ticks) {
    const bool in_contact = r.depth_m > 0;
    if (c.first_contact_s < 0) {
      if (in_contact) c.first_contact_s = r.t_s;
      continue;
    }
    if (!in_contact && loss_start < 0) {
      loss_start = r.t_s;
      ++c.losses;
      if (c.first_loss_s < 0) c.first_loss_s = r.t_s;
    } else if (in_contact && loss_start >= 0) {
      end_loss(r.t_s);
    }
  }
  if (loss_start >= 0) end_loss(ticks.back().t_s + dt);
  return c;
}

// Each link that went more than kLinkTolerance_m into the surface: its
// deepest reach, its ticks and when it first did.
struct LinkPenetration {
  std::string link;
  double max_depth_m = 0, first_s = 0;
  long ticks = 0;
};
constexpr double kLinkTolerance_m = 1e-3;

std::vector<LinkPenetration> FindLinkPenetrations(
    const RunConfig& cfg, const std::vector<TickRecord>& ticks) {
  const std::vector<model::LinkCapsule>& capsules =
      cfg.robot_model().link_capsules();
  std::map<std::string, LinkPenetration> by_link;
  std::vector<std::string> order;
  for (const TickRecord& r : ticks) {
    // A link with several shapes counts a tick once, at its deepest.
    std::map<std::string, double> deepest;
    for (Eigen::Index i = 0; i < r.link_depths_m.size(); ++i) {
      if (!(r.link_depths_m[i] > kLinkTolerance_m)) continue;
      double& d = deepest[capsules.at(i).link];
      d = std::max(d, r.link_depths_m[i]);
    }
    for (const auto& [name, depth] : deepest) {
      auto [it, fresh] = by_link.try_emplace(name);
      LinkPenetration& p = it->second;
      if (fresh) {
        p.link = name;
        p.first_s = r.t_s;
        order.push_back(name);
      }
      ++p.ticks;
      p.max_depth_m = std::max(p.max_depth_m, depth);
    }
  }
  std::vector<LinkPenetration> out;
  for (const std::string& name : order) out.push_back(by_link[name]);
  return out;
}

std::vector<std::string> FindPhysicalReasons(
    const RunConfig& cfg, const std::vector<TickRecord>& ticks) {
  std::vector<std::string> reasons;
  if (ticks.empty()) return reasons;
  const ContactSummary c = CalcContactSummary(ticks);
  if (c.first_contact_s < 0) reasons.push_back("never touched the surface");
  const TickRecord& start = ticks.front();
  const double start_force_N = start.f_W.norm();
  const double allowed_N = 2 * std::abs(start.force_desired_N) + 1.0;
  if (start.depth_m > 0 && start_force_N > allowed_N) {
    reasons.push_back(
        Format("starts %.3g m inside the surface, pressing %.4g N (more than "
               "%.4g N: twice the desired force plus 1 N)",
               start.depth_m, start_force_N, allowed_N));
  }
  if (c.losses > 0) {
    reasons.push_back(
        "lost contact " + std::to_string(c.losses) + " time(s) after the first" +
        Format(" contact, %.6g s in all (longest %.6g s, first at t = %.6g s)",
               c.lost_s, c.longest_loss_s, c.first_loss_s));
  }
  for (const LinkPenetration& p : FindLinkPenetrations(cfg, ticks)) {
    reasons.push_back(
        "link " + p.link +
        Format(" went up to %.3g m into the surface on ", p.max_depth_m) +
        std::to_string(p.ticks) + Format(" ticks (first at t = %.6g s)", p.first_s));
  }
  for (const BoundChannel& ch : kBoundChannels) {
    const Violation v = FindViolation(ch, cfg.bounds, ticks);
    if (v.ticks > 0) {
      reasons.push_back(std::string(ch.name) + " beyond its bounds on " +
                        std::to_string(v.ticks) +
                        Format(" ticks, by up to %.3g ", v.worst) + ch.unit);
    }
  }
  return reasons;
}

nlohmann::json CalcRunMetrics(const RunConfig& cfg, const RunOutcome& out) {
  const std::vector<TickRecord>& ticks = out.log.ticks;
  nlohmann::json m;
  AddTorqueMetrics(cfg, ticks, &m);
  AddErrorMetrics(cfg, ticks, &m);
  const ContactSummary contact = CalcContactSummary(ticks);
  m["first_contact_s"] = contact.first_contact_s >= 0
                             ? nlohmann::json(contact.first_contact_s)
                             : nlohmann::json();
  m["contact"] = ToJson(contact);
  m["violations"] = CountViolations(cfg.bounds, ticks);
  nlohmann::json links = nlohmann::json::array();
  for (const LinkPenetration& p : FindLinkPenetrations(cfg, ticks))
    links.push_back({{"link", p.link},
                     {"max_depth_m", p.max_depth_m},
                     {"ticks", p.ticks},
                     {"first_s", p.first_s}});
  m["link_penetrations"] = links;
  m["chattering"] = CalcChattering(cfg, ticks);
  for (const char* key : {"rnn_gap_max", "rnn_gap_bound_max"})
    if (out.solver.contains(key)) m[key] = out.solver[key];
  m["kkt_residual_max"] = out.solver.value("kkt_residual_max", 0.0);
  m["simulated_s"] = ticks.empty() ? 0.0 : ticks.back().t_s;
  m["wall_s"] = out.wall_s;
  return m;
}

nlohmann::json CalcLimitEvents(const RunConfig& cfg, const RunOutcome& out) {
  nlohmann::json events = nlohmann::json::array();
  const auto& ticks = out.log.ticks;
  if (ticks.empty()) return events;
  const int n = out.log.num_dofs;
  const control::JointBounds& b = cfg.bounds;
  struct Channel {
    const char* lo_name;
    const char* hi_name;
    const Eigen::VectorXd* lo;
    const Eigen::VectorXd* hi;
    int which;  // 0 q, 1 dq, 2 tau
  };
  const Channel channels[] = {
      {"q_min", "q_max", &b.q_min, &b.q_max, 0},
      {"dq_min", "dq_max", &b.dq_min, &b.dq_max, 1},
      {"tau_min", "tau_max", &b.tau_min, &b.tau_max, 2}};
  auto value = [&](const TickRecord& r, int which, int i) {
    return which == 0 ? r.q[i] : which == 1 ? r.dq[i] : r.tau[i];
  };
  for (const Channel& ch : channels) {
    for (int i = 0; i < n; ++i) {
      for (int side = 0; side < 2; ++side) {
        const double bound = side == 0 ? (*ch.lo)[i] : (*ch.hi)[i];
        const double sign =
            side == 0 ? -1.0 : 1.0;  // beyond = sign·(v − bound) > 0
        // 0: inside, 1: at the bound (within 1e-6), 2: beyond it by more than
        // 1e-9.
        auto state = [&](double v) {
          const double over = sign * (v - bound);
          return over > 1e-9 ? 2 : (over > -1e-6 ? 1 : 0);
        };
        int current = 0;
        double t0 = 0, extreme = 0;
        for (size_t k = 0; k <= ticks.size(); ++k) {
          const int s =
              k < ticks.size() ? state(value(ticks[k], ch.which, i)) : 0;
          if (s != current) {
            if (current != 0 && events.size() < 200) {
              events.push_back({{"joint", i + 1},
                                {"bound", side == 0 ? ch.lo_name : ch.hi_name},
                                {"kind", current == 2 ? "exceeded" : "reached"},
                                {"t_start_s", t0},
                                {"t_end_s", ticks[k - 1].t_s},
                                {"extreme", extreme}});
            }
            current = s;
            if (k < ticks.size()) {
              t0 = ticks[k].t_s;
              extreme = value(ticks[k], ch.which, i);
            }
          }
          if (k < ticks.size() && current != 0) {
            const double v = value(ticks[k], ch.which, i);
            extreme = sign > 0 ? std::max(extreme, v) : std::min(extreme, v);
          }
        }
      }
    }
  }
  return events;
}

}  // namespace mfstudy::study
