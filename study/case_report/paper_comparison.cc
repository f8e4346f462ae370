#include "study/case_report/paper_comparison.h"

#include <cmath>
#include <string>

namespace mfstudy::study {
namespace {

using nlohmann::json;
using Kind = PaperExpression::Kind;

json Metric(const json& runs, const std::string& path) {
  const std::string run = path.substr(0, path.find('.'));
  const std::string key = path.substr(path.find('.') + 1);
  const json& m = runs.at(run).at("metrics");
  return m.contains(key) ? m.at(key) : json();
}

// Whether joint args[1] of run args[0] reached or exceeded bound args[2].
bool HasLimitEvent(const PaperExpression& e, const json& run, bool exceeded) {
  const int joint = std::stoi(e.args[1]);
  for (const json& ev : run.at("limit_events")) {
    if (ev.at("joint") != joint || ev.at("bound") != e.args[2]) continue;
    if (!exceeded || ev.at("kind") == "exceeded") return true;
  }
  return false;
}

json Evaluate(const PaperExpression& e, const json& runs) {
  switch (e.kind) {
    case Kind::kMetric:
      return Metric(runs, e.args[0]);
    case Kind::kReduction: {
      const json a = Metric(runs, e.args[0]), b = Metric(runs, e.args[1]);
      if (!a.is_number() || !b.is_number() || a.get<double>() == 0)
        return json();
      return (a.get<double>() - b.get<double>()) / a.get<double>();
    }
    case Kind::kKeepsBounds: {
      const json& v = runs.at(e.args[0]).at("metrics").at("violations");
      return v.at("joint_position") == 0 && v.at("joint_velocity") == 0 &&
             v.at("joint_torque") == 0;
    }
    case Kind::kExceeds:
      return HasLimitEvent(e, runs.at(e.args[0]), true);
    case Kind::kReaches:
      return HasLimitEvent(e, runs.at(e.args[0]), false);
  }
  return json();
}

}  // namespace

json ComparePaper(const PaperSpec& spec, const json& runs) {
  json out = {{"paper", json::object()},
              {"ours", json::object()},
              {"deviation", json::object()},
              {"verdict", json::object()},
              {"notes", json::object()}};
  for (const PaperEntry& f : spec) {
    const std::string& name = f.figure;
    const json ours = Evaluate(f.ours, runs);
    out["paper"][name] = f.paper;
    out["ours"][name] = ours;
    std::string verdict = "deviates";
    if (f.paper.is_boolean()) {
      out["deviation"][name] = ours == f.paper ? "none" : "opposite";
      if (ours == f.paper) verdict = "reproduced";
    } else if (ours.is_number()) {
      const double p = f.paper, o = ours;
      const double dev = p != 0 ? (o - p) / std::abs(p) : o - p;
      out["deviation"][name] = dev;
      if (std::abs(dev) <= f.tolerance) verdict = "reproduced";
    } else {
      out["deviation"][name] = nullptr;
    }
    out["verdict"][name] = verdict;
    if (f.note) out["notes"][name] = *f.note;
  }
  return out;
}

}  // namespace mfstudy::study
