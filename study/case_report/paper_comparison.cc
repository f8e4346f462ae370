#include "study/case_report/paper_comparison.h"

#include <algorithm>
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
    case Kind::kStatus:
      return runs.at(e.args[0]).at("status");
  }
  return json();
}

// The reason kinds of a run's results entry, in its order, each once.
std::vector<std::string> ReasonKindNames(const json& run) {
  std::vector<std::string> names;
  for (const json& tag : run.value("reason_kinds", json::array())) {
    const std::string kind = tag.value("kind", "");
    if (std::find(names.begin(), names.end(), kind) == names.end())
      names.push_back(kind);
  }
  return names;
}

// A status(RUN) entry: reproduced when the run ended as the paper shows it,
// and (where the entry lists them) for no reason the paper does not show.
void CompareStatus(const PaperEntry& f, const json& run, json* row) {
  const std::string& name = f.ours.args[0];
  const std::vector<std::string> ours = ReasonKindNames(run);
  std::vector<std::string> paper, others;
  for (ReasonKind k : f.reasons) paper.emplace_back(ToString(k));
  for (const std::string& k : ours)
    if (!paper.empty() &&
        std::find(paper.begin(), paper.end(), k) == paper.end())
      others.push_back(k);
  (*row)["run"] = name;
  (*row)["ours_reasons"] = ours;
  if (!paper.empty()) (*row)["paper_reasons"] = paper;
  if ((*row)["ours"] != f.paper) {
    (*row)["deviation"] = "other status";
    (*row)["verdict"] = "deviates";
  } else if (!others.empty()) {
    std::string list;
    for (const std::string& k : others) list += (list.empty() ? "" : ", ") + k;
    (*row)["deviation"] = "also " + list;
    (*row)["verdict"] = "deviates";
  } else {
    (*row)["deviation"] = "none";
    (*row)["verdict"] = "reproduced";
  }
}

// Each run of a case with a paper block that is not ok: as the paper shows
// it (a status(RUN) figure of the case reproduced: its status, and no reason
// the figure does not list), or unexpected.
void SortNotOkRuns(const std::string& case_name, const json& c,
                   json* summary) {
  std::vector<std::string> order;
  if (c.contains("run_order")) {
    order = c.at("run_order").get<std::vector<std::string>>();
  } else {
    for (const auto& item : c.at("runs").items()) order.push_back(item.key());
  }
  for (const std::string& run : order) {
    const json& r = c.at("runs").at(run);
    if (r.value("status", "") == "ok") continue;
    const json* shown = nullptr;
    for (const json& row : c.at("comparison"))
      if (row.value("run", "") == run && row.value("verdict", "") == "reproduced")
        shown = &row;
    if (shown)
      (*summary)["not_ok_as_the_paper_shows"].push_back(
          {{"run", case_name + "/" + run},
           {"figure", shown->value("figure", "")},
           {"source", shown->value("source", "")}});
    else
      (*summary)["not_ok_unexpected"].push_back(case_name + "/" + run);
  }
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
    if (f.ours.kind == Kind::kStatus) {
      CompareStatus(f, runs.at(f.ours.args[0]), &row);
    } else if (f.paper.is_boolean() && ours.is_boolean()) {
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
                  {"not_comparable_figures", json::array()},
                  {"not_ok_as_the_paper_shows", json::array()},
                  {"not_ok_unexpected", json::array()}};
  for (const std::string& name : case_order) {
    const json& c = results.at("cases").at(name);
    if (!c.contains("comparison")) continue;
    SortNotOkRuns(name, c, &summary);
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
