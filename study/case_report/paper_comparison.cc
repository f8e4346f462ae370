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
  json rows = json::array();
  for (const PaperEntry& f : spec) {
    const json ours = Evaluate(f.ours, runs);
    json row = {{"figure", f.figure}, {"source", f.source},
                {"paper", f.paper},   {"ours", ours},
                {"deviation", nullptr}, {"band", nullptr},
                {"verdict", "not_comparable"}};
    if (f.paper.is_boolean() && ours.is_boolean()) {
      row["deviation"] = ours == f.paper ? "none" : "opposite";
      row["verdict"] = ours == f.paper ? "reproduced" : "deviates";
    } else if (f.paper.is_number() && ours.is_number()) {
      const double p = f.paper, o = ours;
      const double dev = p != 0 ? (o - p) / std::abs(p) : o - p;
      row["deviation"] = dev;
      row["band"] = f.tolerance;
      row["verdict"] = std::abs(dev) <= f.tolerance ? "reproduced" : "deviates";
    }
    if (f.note) row["note"] = *f.note;
    rows.push_back(std::move(row));
  }
  return rows;
}

json SummarizeComparisons(const json& results,
                          const std::vector<std::string>& case_order) {
  json summary = {{"reproduced", 0}, {"deviates", 0}, {"not_comparable", 0},
                  {"deviating", json::array()},
                  {"not_comparable_figures", json::array()}};
  for (const std::string& name : case_order) {
    const json& c = results.at("cases").at(name);
    if (!c.contains("comparison")) continue;
    for (const json& row : c.at("comparison")) {
      const std::string verdict = row.at("verdict");
      summary[verdict] = summary[verdict].get<int>() + 1;
      const std::string label = name + ": " + row.at("figure").get<std::string>();
      if (verdict == "deviates") summary["deviating"].push_back(label);
      if (verdict == "not_comparable")
        summary["not_comparable_figures"].push_back(label);
    }
  }
  return summary;
}

}  // namespace mfstudy::study
