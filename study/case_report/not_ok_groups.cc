#include "study/case_report/not_ok_groups.h"

#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "study/case_report/sweep_report.h"
#include "study/run/run_outcome.h"
#include "study/run/run_status.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

// The group a joint position within the encoders' error falls in: after
// every rule a controller can do something about.
constexpr const char* kWithinEncoderError =
    "joint_position_within_encoder_error";

std::string Label(const std::string& group) {
  static const std::map<std::string, std::string> kLabels = {
      {"failed", "failed (could not start or go on)"},
      {"force_stability", "the force loop did not converge"},
      {"infeasible_ticks",
       "ticks with no feasible command (least squares used)"},
      {"max_iterations_ticks", "ticks whose solve ran out of iterations"},
      {"non_finite_ticks", "ticks with non-finite data"},
      {"never_touched", "never touched the surface"},
      {"starts_inside", "started inside the surface pressing too hard"},
      {"lost_contact", "lost contact after the first contact"},
      {"link_in_surface", "a link of the arm more than 1 mm into the surface"},
      {"joint_position", "joint position beyond its bounds"},
      {"joint_velocity", "joint velocity beyond its bounds"},
      {"joint_torque", "contact torque beyond its bounds"},
      {"servo_saturated", "the servo clamped a motor"},
      {"servo_tracking", "a joint missed its commanded speed"},
      {kWithinEncoderError,
       "joint position past its bounds within the encoders' error only"}};
  const auto it = kLabels.find(group);
  return it == kLabels.end() ? group : it->second;
}

// The group of one run that is not ok, and the worst amount of that kind.
std::pair<std::string, std::optional<double>> GroupOf(const RunConfig& cfg,
                                                      const RunResult& run) {
  const std::vector<ReasonTag>& tags = run.reason_kinds;
  std::optional<ReasonKind> first;
  for (ReasonKind k : kReasonKinds)
    for (const ReasonTag& t : tags)
      if (!first && t.kind == k) first = k;
  if (run.status == RunStatus::kFailed || !first)
    return {"failed", std::nullopt};
  std::optional<double> worst;
  for (const ReasonTag& t : tags)
    if (t.kind == *first && std::isfinite(t.worst))
      worst = std::max(worst.value_or(-std::numeric_limits<double>::infinity()),
                       t.worst);
  // A position bound alone, within what the encoders cannot tell apart.
  if (*first == ReasonKind::kJointPosition && tags.size() == 1 &&
      ExplainLimitException(cfg, run).value("explanation", "") ==
          "encoder_error")
    return {kWithinEncoderError, worst};
  return {std::string(ToString(*first)), worst};
}

}  // namespace

json GroupNotOkRuns(const std::vector<const RunConfig*>& configs,
                    const std::vector<const RunResult*>& runs) {
  std::vector<std::string> order;
  for (ReasonKind k : kReasonKinds) order.emplace_back(ToString(k));
  order.emplace_back(kWithinEncoderError);
  std::map<std::string, json> groups;
  for (size_t i = 0; i < configs.size(); ++i) {
    const RunResult& run = *runs[i];
    if (run.status == RunStatus::kOk) continue;
    const auto [group, worst] = GroupOf(*configs[i], run);
    json& g = groups[group];
    if (g.is_null())
      g = {{"kind", group}, {"label", Label(group)},
           {"runs", 0},     {"worst", nullptr},
           {"unit", ""},    {"names", json::array()}};
    g["runs"] = g["runs"].get<int>() + 1;
    g["names"].push_back(configs[i]->case_name + "/" + configs[i]->run_name);
    if (worst && (g["worst"].is_null() || *worst > g["worst"].get<double>()))
      g["worst"] = *worst;
    for (const ReasonTag& t : run.reason_kinds)
      if (ToString(t.kind) == group || (group == kWithinEncoderError &&
                                        t.kind == ReasonKind::kJointPosition))
        g["unit"] = t.unit;
  }
  json out = json::array();
  for (const std::string& name : order)
    if (groups.count(name)) out.push_back(groups[name]);
  return out;
}

}  // namespace mfstudy::study
