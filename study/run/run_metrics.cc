#include "study/run/run_metrics.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace mfstudy::study {
namespace {

using nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();

json OrNull(const std::optional<double>& v) { return v ? json(*v) : json(); }

// A number, or `if_null` where JSON has null (a NaN or an infinity written).
double Number(const json& j, double if_null) {
  return j.is_null() ? if_null : j.get<double>();
}

// A number that JSON writes as null when it is not finite.
double Real(const json& j) {
  return Number(j, std::numeric_limits<double>::quiet_NaN());
}

std::optional<double> Nullable(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

// A count: an integer of JSON (a float or one beyond long is no count).
long Count(const json& j) {
  if (!j.is_number_integer() ||
      (j.is_number_unsigned() &&
       j.get<std::uint64_t>() >
           static_cast<std::uint64_t>(std::numeric_limits<long>::max())))
    throw std::runtime_error("not a count: " + j.dump());
  return j.get<long>();
}

// A time that JSON writes as null when it never happened (negative here).
json TimeOrNull(double t) { return t >= 0 ? json(t) : json(); }
double TimeFromJson(const json& j) {
  return j.is_null() ? -1.0 : j.get<double>();
}

json ToJson(const ContactSummary& c) {
  return {{"first_contact_s", TimeOrNull(c.first_contact_s)},
          {"initial_depth_m", c.initial_depth_m},
          {"losses", c.losses},
          {"lost_s", c.lost_s},
          {"longest_loss_s", c.longest_loss_s},
          {"first_loss_s", TimeOrNull(c.first_loss_s)}};
}

ContactSummary ContactFromJson(const json& j) {
  ContactSummary c;
  c.first_contact_s = TimeFromJson(j.at("first_contact_s"));
  c.initial_depth_m = Real(j.at("initial_depth_m"));
  c.losses = static_cast<int>(std::clamp<long>(
      Count(j.at("losses")), 0, std::numeric_limits<int>::max()));
  c.lost_s = Real(j.at("lost_s"));
  c.longest_loss_s = Real(j.at("longest_loss_s"));
  c.first_loss_s = TimeFromJson(j.at("first_loss_s"));
  return c;
}

json ToJson(const OfflineFit& f) {
  json j = {{"law", f.law}, {"status", f.status}};
  if (f.message) j["message"] = *f.message;
  if (f.values) {
    j["k_f_N_per_m"] = OrNull(f.values->k_f_N_per_m);
    j["k_f_sd_N_per_m"] = OrNull(f.values->k_f_sd_N_per_m);
    j["true_k_f_N_per_m"] = OrNull(f.values->true_k_f_N_per_m);
    j["relative_error"] = OrNull(f.values->relative_error);
    j["rms_N"] = OrNull(f.values->rms_N);
  }
  return j;
}

OfflineFit OfflineFitFromJson(const json& j) {
  OfflineFit f;
  f.law = j.at("law").get<std::string>();
  f.status = j.at("status").get<std::string>();
  if (j.contains("message")) f.message = j.at("message").get<std::string>();
  if (j.contains("k_f_N_per_m"))
    f.values = OfflineFit::Values{
        Nullable(j.at("k_f_N_per_m")), Nullable(j.at("k_f_sd_N_per_m")),
        Nullable(j.at("true_k_f_N_per_m")), Nullable(j.at("relative_error")),
        Nullable(j.at("rms_N"))};
  return f;
}

StiffnessSegment SegmentFromJson(const json& j) {
  StiffnessSegment s;
  s.start_s = Real(j.at("start_s"));
  s.change_end_s = Real(j.at("change_end_s"));
  s.end_s = Real(j.at("end_s"));
  s.from_k_material = Nullable(j.at("from_k_material"));
  s.to_k_material = Real(j.at("to_k_material"));
  s.force_within_band_after_s = Nullable(j.at("force_within_band_after_s"));
  s.recovered = j.at("recovered").get<bool>();
  s.k_f_within_5pct_after_s = Nullable(j.at("k_f_within_5pct_after_s"));
  s.max_normal_force_error_N = Real(j.at("max_normal_force_error_N"));
  s.transient_rms_N = Nullable(j.at("transient_rms_N"));
  s.after_rms_N = Nullable(j.at("after_rms_N"));
  s.beyond_bound_ticks = Count(j.at("beyond_bound_ticks"));
  s.within_2sd_fraction = Nullable(j.at("within_2sd_fraction"));
  s.final_k_f_hat_N_per_m = Nullable(j.at("final_k_f_hat_N_per_m"));
  s.final_k_f_hat_sd_N_per_m = Nullable(j.at("final_k_f_hat_sd_N_per_m"));
  s.final_k_f_true_N_per_m = Nullable(j.at("final_k_f_true_N_per_m"));
  s.offline_fit = OfflineFitFromJson(j.at("offline_fit"));
  return s;
}

json ToJson(const KfEstimateMetrics& k) {
  json segments = json::array();
  for (const StiffnessSegment& s : k.segments) segments.push_back(ToJson(s));
  return {{"final_N_per_m", OrNull(k.final_N_per_m)},
          {"final_true_N_per_m", OrNull(k.final_true_N_per_m)},
          {"final_relative_error", OrNull(k.final_relative_error)},
          {"within_5pct_since_s", OrNull(k.within_5pct_since_s)},
          {"within_2sd_fraction", OrNull(k.within_2sd_fraction)},
          {"recovery_band_N", k.recovery_band_N},
          {"recovery_s", k.recovery_s},
          {"segments", segments}};
}

KfEstimateMetrics KfEstimateFromJson(const json& j) {
  KfEstimateMetrics k;
  k.final_N_per_m = Nullable(j.at("final_N_per_m"));
  k.final_true_N_per_m = Nullable(j.at("final_true_N_per_m"));
  k.final_relative_error = Nullable(j.at("final_relative_error"));
  k.within_5pct_since_s = Nullable(j.at("within_5pct_since_s"));
  k.within_2sd_fraction = Nullable(j.at("within_2sd_fraction"));
  k.recovery_band_N = Real(j.at("recovery_band_N"));
  k.recovery_s = Real(j.at("recovery_s"));
  for (const json& s : j.at("segments"))
    k.segments.push_back(SegmentFromJson(s));
  return k;
}

// The keys of one stretch's error maxima: "max_<error>" + infix + "_<unit>".
struct ErrorKeys {
  std::string position, force, normal_force, orientation;
};
ErrorKeys MakeErrorKeys(const std::string& infix) {
  return {"max_position_error" + infix + "_m", "max_force_error" + infix + "_N",
          "max_normal_force_error" + infix + "_N",
          "max_orientation_error" + infix + "_rad"};
}

std::optional<control::SolveStatus> ParseSolveStatus(const std::string& name) {
  for (int i = 0; i < control::kNumSolveStatus; ++i) {
    const auto s = static_cast<control::SolveStatus>(i);
    if (control::ToString(s) == name) return s;
  }
  return std::nullopt;
}

LimitEventKind ParseLimitEventKind(const std::string& name) {
  if (name == "reached") return LimitEventKind::kReached;
  if (name == "exceeded") return LimitEventKind::kExceeded;
  throw std::runtime_error("limit event kind \"" + name + "\" is unknown");
}

}  // namespace

std::optional<double> GetScalarMetric(const RunMetrics& m, ScalarMetric which) {
  auto since = [&](double ErrorMaxima::*member) -> std::optional<double> {
    if (!m.since_contact) return std::nullopt;
    return (*m.since_contact).*member;
  };
  switch (which) {
    case ScalarMetric::kSteadyTauNorm:
      return m.steady_tau_norm_Nm;
    case ScalarMetric::kMeanTauNorm:
      return m.mean_tau_norm_Nm;
    case ScalarMetric::kJTau:
      return m.J_tau_Nms;
    case ScalarMetric::kMaxPositionError:
      return m.settled.position_m;
    case ScalarMetric::kMaxForceError:
      return m.settled.force_N;
    case ScalarMetric::kMaxNormalForceError:
      return m.settled.normal_force_N;
    case ScalarMetric::kMaxOrientationError:
      return m.settled.orientation_rad;
    case ScalarMetric::kMaxPositionErrorSinceContact:
      return since(&ErrorMaxima::position_m);
    case ScalarMetric::kMaxForceErrorSinceContact:
      return since(&ErrorMaxima::force_N);
    case ScalarMetric::kMaxNormalForceErrorSinceContact:
      return since(&ErrorMaxima::normal_force_N);
    case ScalarMetric::kMaxOrientationErrorSinceContact:
      return m.since_contact ? m.since_contact->orientation_rad : std::nullopt;
    case ScalarMetric::kFirstContact:
      return m.contact.first_contact_s >= 0
                 ? std::optional<double>(m.contact.first_contact_s)
                 : std::nullopt;
    case ScalarMetric::kRnnGapMax:
      return m.rnn_gap_max;
    case ScalarMetric::kRnnGapBoundMax:
      return m.rnn_gap_bound_max;
    case ScalarMetric::kKktResidualMax:
      return m.kkt_residual_max;
    case ScalarMetric::kSimulated:
      return m.simulated_s;
    case ScalarMetric::kWall:
      return m.wall_s;
  }
  return std::nullopt;
}

json ToJson(const SolverSummary& s) {
  json counts = json::object();
  for (int i = 0; i < control::kNumSolveStatus; ++i)
    if (s.status_counts[i] > 0)
      counts[std::string(control::ToString(
          static_cast<control::SolveStatus>(i)))] = s.status_counts[i];
  json j = {{"ticks", s.ticks}, {"status_counts", counts}};
  if (s.solver.empty()) return j;
  j["kkt_residual_max"] = s.kkt_residual_max;
  j["bounds_repaired_ticks"] = s.bounds_repaired_ticks;
  j["command_outside_bounds_ticks"] = s.command_outside_bounds_ticks;
  j["newton_iterations_mean"] = s.newton_iterations_mean;
  j["solver"] = s.solver;
  if (s.g_max) j["g_max"] = *s.g_max;
  if (const auto& c = s.certificate) {
    j["rnn_gap_max"] = c->rnn_gap_max;
    j["rnn_gap_bound_max"] = c->rnn_gap_bound_max;  // +inf: null
    j["certificate_failed_ticks"] = c->certificate_failed_ticks;
    j["exact_ticks"] = c->exact_ticks;
    j["exact_infeasible_ticks"] = c->exact_infeasible_ticks;
    if (c->exact_unsolved_ticks > 0)
      j["exact_unsolved_ticks"] = c->exact_unsolved_ticks;
  }
  return j;
}

SolverSummary SolverSummaryFromJson(const json& j) {
  SolverSummary s;
  s.ticks = Count(j.at("ticks"));
  for (const auto& [name, count] : j.at("status_counts").items()) {
    const std::optional<control::SolveStatus> status = ParseSolveStatus(name);
    if (!status)
      throw std::runtime_error("solver status \"" + name + "\" is unknown");
    s.status_counts[static_cast<int>(*status)] = Count(count);
  }
  if (!j.contains("solver")) return s;
  s.solver = j.at("solver").get<std::string>();
  if (s.solver.empty()) throw std::runtime_error("solver name is empty");
  s.kkt_residual_max = Real(j.at("kkt_residual_max"));
  s.bounds_repaired_ticks = Count(j.at("bounds_repaired_ticks"));
  s.command_outside_bounds_ticks = Count(j.at("command_outside_bounds_ticks"));
  s.newton_iterations_mean = Real(j.at("newton_iterations_mean"));
  if (j.contains("g_max")) s.g_max = Number(j.at("g_max"), -kInf);
  if (j.contains("rnn_gap_max")) {
    CertificateSummary c;
    c.rnn_gap_max = Real(j.at("rnn_gap_max"));
    c.rnn_gap_bound_max = Number(j.at("rnn_gap_bound_max"), kInf);
    c.certificate_failed_ticks = Count(j.at("certificate_failed_ticks"));
    c.exact_ticks = Count(j.at("exact_ticks"));
    c.exact_infeasible_ticks = Count(j.at("exact_infeasible_ticks"));
    if (j.contains("exact_unsolved_ticks"))
      c.exact_unsolved_ticks = Count(j.at("exact_unsolved_ticks"));
    s.certificate = c;
  }
  return s;
}

json ToJson(const StiffnessSegment& s) {
  return {{"start_s", s.start_s},
          {"change_end_s", s.change_end_s},
          {"end_s", s.end_s},
          {"from_k_material", OrNull(s.from_k_material)},
          {"to_k_material", s.to_k_material},
          {"force_within_band_after_s", OrNull(s.force_within_band_after_s)},
          {"recovered", s.recovered},
          {"k_f_within_5pct_after_s", OrNull(s.k_f_within_5pct_after_s)},
          {"max_normal_force_error_N", s.max_normal_force_error_N},
          {"transient_rms_N", OrNull(s.transient_rms_N)},
          {"after_rms_N", OrNull(s.after_rms_N)},
          {"beyond_bound_ticks", s.beyond_bound_ticks},
          {"within_2sd_fraction", OrNull(s.within_2sd_fraction)},
          {"final_k_f_hat_N_per_m", OrNull(s.final_k_f_hat_N_per_m)},
          {"final_k_f_hat_sd_N_per_m", OrNull(s.final_k_f_hat_sd_N_per_m)},
          {"final_k_f_true_N_per_m", OrNull(s.final_k_f_true_N_per_m)},
          {"offline_fit", ToJson(s.offline_fit)}};
}

std::string_view ToString(StabilityVerdict verdict) {
  switch (verdict) {
    case StabilityVerdict::kConverging:
      return "converging";
    case StabilityVerdict::kLimitCycle:
      return "limit_cycle";
    case StabilityVerdict::kDiverging:
      return "diverging";
  }
  return "unknown";
}

std::optional<StabilityVerdict> ParseStabilityVerdict(std::string_view name) {
  for (StabilityVerdict v :
       {StabilityVerdict::kConverging, StabilityVerdict::kLimitCycle,
        StabilityVerdict::kDiverging})
    if (ToString(v) == name) return v;
  return std::nullopt;
}

json ToJson(const ForceStabilityMetrics& f) {
  json j = {{"verdict", std::string(ToString(f.verdict))},
            {"growth_rate_per_s", f.growth_rate_per_s},
            {"frequency_hz", OrNull(f.frequency_hz)},
            {"first_envelope_N", f.first_envelope_N},
            {"last_envelope_N", f.last_envelope_N},
            {"windows", f.windows},
            {"window_ticks", f.window_ticks},
            {"floor_N", f.floor_N},
            {"since_s", f.since_s},
            {"stopped_at_s", OrNull(f.stopped_at_s)},
            {"predicted", json()}};
  if (const auto& p = f.predicted) {
    const bool bounded = std::isfinite(p->critical_ratio);
    j["predicted"] = {
        {"ratio", p->ratio},
        {"root_radius", p->root_radius},
        {"growth_rate_per_s", p->growth_rate_per_s},
        {"critical_ratio", bounded ? json(p->critical_ratio) : json()},
        {"contact_frequency_rad_per_s",
         OrNull(p->contact_frequency_rad_per_s)}};
  }
  return j;
}

ForceStabilityMetrics ForceStabilityFromJson(const json& j) {
  ForceStabilityMetrics f;
  const std::string name = j.at("verdict").get<std::string>();
  const std::optional<StabilityVerdict> verdict = ParseStabilityVerdict(name);
  if (!verdict) throw std::runtime_error("unknown stability verdict " + name);
  f.verdict = *verdict;
  f.growth_rate_per_s = Real(j.at("growth_rate_per_s"));
  f.frequency_hz = Nullable(j.at("frequency_hz"));
  f.first_envelope_N = Real(j.at("first_envelope_N"));
  f.last_envelope_N = Real(j.at("last_envelope_N"));
  f.windows = Count(j.at("windows"));
  f.window_ticks = Count(j.at("window_ticks"));
  f.floor_N = Real(j.at("floor_N"));
  f.since_s = Real(j.at("since_s"));
  f.stopped_at_s = Nullable(j.at("stopped_at_s"));
  if (const json& p = j.at("predicted"); !p.is_null())
    f.predicted = ForceStabilityMetrics::Prediction{
        Real(p.at("ratio")), Real(p.at("root_radius")),
        Real(p.at("growth_rate_per_s")),
        Number(p.at("critical_ratio"), std::numeric_limits<double>::infinity()),
        Nullable(p.at("contact_frequency_rad_per_s"))};
  return f;
}

json ToJson(const RunMetrics& m) {
  json j;
  j["steady_tau_norm_Nm"] = m.steady_tau_norm_Nm;
  j["mean_tau_norm_Nm"] = m.mean_tau_norm_Nm;
  j["J_tau_Nms"] = m.J_tau_Nms;
  const ErrorKeys settled = MakeErrorKeys(""),
                  since = MakeErrorKeys("_since_contact");
  j[settled.position] = m.settled.position_m;
  j[settled.force] = m.settled.force_N;
  j[settled.normal_force] = m.settled.normal_force_N;
  if (m.settled.orientation_rad)
    j[settled.orientation] = *m.settled.orientation_rad;
  const std::optional<ErrorMaxima>& c = m.since_contact;
  j[since.position] = c ? json(c->position_m) : json();
  j[since.force] = c ? json(c->force_N) : json();
  j[since.normal_force] = c ? json(c->normal_force_N) : json();
  if (m.settled.orientation_rad)
    j[since.orientation] = c ? OrNull(c->orientation_rad) : json();
  j["first_contact_s"] = TimeOrNull(m.contact.first_contact_s);
  j["contact"] = ToJson(m.contact);
  j["violations"] = {{"joint_position", m.violations.joint_position},
                     {"joint_velocity", m.violations.joint_velocity},
                     {"joint_torque", m.violations.joint_torque}};
  json links = json::array();
  for (const LinkPenetration& p : m.link_penetrations)
    links.push_back({{"link", p.link},
                     {"max_depth_m", p.max_depth_m},
                     {"ticks", p.ticks},
                     {"first_s", p.first_s}});
  j["link_penetrations"] = links;
  j["chattering"] = {
      {"total_variation_rad_per_s2", m.chattering.total_variation_rad_per_s2},
      {"settled_total_variation_rad_per_s2",
       m.chattering.settled_total_variation_rad_per_s2},
      {"settled_reversals_per_s", m.chattering.settled_reversals_per_s}};
  if (m.rnn_gap_max) j["rnn_gap_max"] = *m.rnn_gap_max;
  if (m.rnn_gap_bound_max) j["rnn_gap_bound_max"] = *m.rnn_gap_bound_max;
  j["kkt_residual_max"] = m.kkt_residual_max;
  j["k_f_estimate"] = ToJson(m.k_f_estimate);
  if (const std::optional<ServoMetrics>& s = m.servo)
    j["servo"] = {
        {"speed_error_max_rad_per_s", s->speed_error_max_rad_per_s},
        {"speed_error_max_at_s", s->speed_error_max_at_s},
        {"speed_error_bound_rad_per_s", s->speed_error_bound_rad_per_s},
        {"saturated_ticks", s->saturated_ticks},
        {"first_saturated_s", s->first_saturated_s}};
  if (const std::optional<ForceStabilityMetrics>& f = m.force_stability)
    j["force_stability"] = ToJson(*f);
  j["simulated_s"] = m.simulated_s;
  j["wall_s"] = m.wall_s;
  return j;
}

RunMetrics RunMetricsFromJson(const json& j) {
  RunMetrics m;
  m.steady_tau_norm_Nm = Real(j.at("steady_tau_norm_Nm"));
  m.mean_tau_norm_Nm = Real(j.at("mean_tau_norm_Nm"));
  m.J_tau_Nms = Real(j.at("J_tau_Nms"));
  const ErrorKeys settled = MakeErrorKeys(""),
                  since = MakeErrorKeys("_since_contact");
  m.settled.position_m = Real(j.at(settled.position));
  m.settled.force_N = Real(j.at(settled.force));
  m.settled.normal_force_N = Real(j.at(settled.normal_force));
  if (j.contains(settled.orientation))
    m.settled.orientation_rad = Real(j.at(settled.orientation));
  if (!j.at(since.position).is_null()) {
    ErrorMaxima c;
    c.position_m = Real(j.at(since.position));
    c.force_N = Real(j.at(since.force));
    c.normal_force_N = Real(j.at(since.normal_force));
    if (m.settled.orientation_rad)
      c.orientation_rad = Nullable(j.at(since.orientation));
    m.since_contact = c;
  }
  m.contact = ContactFromJson(j.at("contact"));
  const json& v = j.at("violations");
  m.violations = {Count(v.at("joint_position")), Count(v.at("joint_velocity")),
                  Count(v.at("joint_torque"))};
  for (const json& p : j.at("link_penetrations"))
    m.link_penetrations.push_back(
        {p.at("link").get<std::string>(), Real(p.at("max_depth_m")),
         Count(p.at("ticks")), Real(p.at("first_s"))});
  const json& ch = j.at("chattering");
  m.chattering = {Real(ch.at("total_variation_rad_per_s2")),
                  Real(ch.at("settled_total_variation_rad_per_s2")),
                  Real(ch.at("settled_reversals_per_s"))};
  if (j.contains("rnn_gap_max")) m.rnn_gap_max = Real(j.at("rnn_gap_max"));
  if (j.contains("rnn_gap_bound_max"))
    m.rnn_gap_bound_max = Number(j.at("rnn_gap_bound_max"), kInf);
  m.kkt_residual_max = Real(j.at("kkt_residual_max"));
  m.k_f_estimate = KfEstimateFromJson(j.at("k_f_estimate"));
  if (j.contains("servo")) {
    const json& s = j.at("servo");
    m.servo = ServoMetrics{Real(s.at("speed_error_max_rad_per_s")),
                           Real(s.at("speed_error_max_at_s")),
                           Real(s.at("speed_error_bound_rad_per_s")),
                           Count(s.at("saturated_ticks")),
                           Real(s.at("first_saturated_s"))};
  }
  if (j.contains("force_stability"))
    m.force_stability = ForceStabilityFromJson(j.at("force_stability"));
  m.simulated_s = Real(j.at("simulated_s"));
  m.wall_s = Real(j.at("wall_s"));
  return m;
}

json ToJson(const LimitEvent& e) {
  return {
      {"joint", e.joint},
      {"bound", std::string(ToString(e.bound))},
      {"kind", e.kind == LimitEventKind::kExceeded ? "exceeded" : "reached"},
      {"t_start_s", e.t_start_s},
      {"t_end_s", e.t_end_s},
      {"extreme", e.extreme}};
}

json ToJson(const std::vector<LimitEvent>& events) {
  json j = json::array();
  for (const LimitEvent& e : events) j.push_back(ToJson(e));
  return j;
}

LimitEvent LimitEventFromJson(const json& j) {
  LimitEvent e;
  const long joint = Count(j.at("joint"));
  if (joint < 1 || joint > 1000)
    throw std::runtime_error("joint " + std::to_string(joint) + " is no joint");
  e.joint = static_cast<int>(joint);
  const std::string bound = j.at("bound").get<std::string>();
  const std::optional<JointBound> b = ParseJointBound(bound);
  if (!b) throw std::runtime_error("joint bound \"" + bound + "\" is unknown");
  e.bound = *b;
  e.kind = ParseLimitEventKind(j.at("kind").get<std::string>());
  e.t_start_s = Real(j.at("t_start_s"));
  e.t_end_s = Real(j.at("t_end_s"));
  e.extreme = Real(j.at("extreme"));
  return e;
}

std::vector<LimitEvent> LimitEventsFromJson(const json& j) {
  std::vector<LimitEvent> events;
  for (const json& e : j) events.push_back(LimitEventFromJson(e));
  return events;
}

}  // namespace mfstudy::study
