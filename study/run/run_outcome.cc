#include "study/run/run_outcome.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mfstudy::study {

nlohmann::json ReasonKindsToJson(const std::vector<ReasonTag>& tags) {
  nlohmann::json list = nlohmann::json::array();
  for (const ReasonTag& t : tags)
    list.push_back({{"kind", ToString(t.kind)},
                    {"worst", std::isfinite(t.worst) ? nlohmann::json(t.worst)
                                                     : nlohmann::json()},
                    {"unit", t.unit}});
  return list;
}

std::vector<ReasonTag> ReasonKindsFromJson(const nlohmann::json& j) {
  if (!j.is_array()) throw std::runtime_error("reason_kinds: not a list");
  std::vector<ReasonTag> tags;
  for (const nlohmann::json& e : j) {
    const std::optional<ReasonKind> kind =
        e.is_object() && e.value("kind", nlohmann::json()).is_string()
            ? ParseReasonKind(e["kind"].get<std::string>())
            : std::nullopt;
    const nlohmann::json worst =
        e.is_object() ? e.value("worst", nlohmann::json()) : nlohmann::json();
    if (!kind || !(worst.is_null() || worst.is_number()) ||
        !e.value("unit", nlohmann::json()).is_string())
      throw std::runtime_error("reason_kinds: not {kind, worst, unit}");
    tags.push_back({*kind,
                    worst.is_null() ? std::numeric_limits<double>::quiet_NaN()
                                    : worst.get<double>(),
                    e["unit"].get<std::string>()});
  }
  return tags;
}

nlohmann::json ToJson(const RunResult& r) {
  return {{"status", ToString(r.status)},
          {"message", r.message},
          {"reasons", r.reasons},
          {"reason_kinds", ReasonKindsToJson(r.reason_kinds)},
          {"solver", ToJson(r.solver)},
          {"metrics", ToJson(r.metrics)},
          {"limit_events", ToJson(r.limit_events)}};
}

RunResult RunResultFromJson(const nlohmann::json& j) {
  RunResult r;
  try {
    const std::string status = j.at("status").get<std::string>();
    const std::optional<RunStatus> s = ParseRunStatus(status);
    if (!s) throw std::runtime_error("status \"" + status + "\" is unknown");
    r.status = *s;
    r.message = j.at("message").get<std::string>();
    r.reasons = j.at("reasons").get<std::vector<std::string>>();
    r.reason_kinds = ReasonKindsFromJson(j.at("reason_kinds"));
    if (r.reason_kinds.size() != r.reasons.size())
      throw std::runtime_error("reason_kinds and reasons differ in length");
    r.solver = SolverSummaryFromJson(j.at("solver"));
    r.metrics = RunMetricsFromJson(j.at("metrics"));
    r.limit_events = LimitEventsFromJson(j.at("limit_events"));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(e.what());
  }
  return r;
}

}  // namespace mfstudy::study
