#include "study/case_report/paper_comparison.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mfstudy::study {
namespace {

using nlohmann::json;
using Kind = PaperExpression::Kind;

// "RUN.METRIC" of the case's runs (null where the run has none).
json Metric(const CaseResults& runs, const std::string& path) {
  const std::string run = path.substr(0, path.find('.'));
  const std::optional<ScalarMetric> metric =
      ParseScalarMetric(path.substr(path.find('.') + 1));
  if (!metric) return json();  // the study reader refuses it first
  const std::optional<double> v =
      GetScalarMetric(runs.at(run).metrics, *metric);
  return v ? json(*v) : json();
}

// Whether joint args[1] of run args[0] reached or exceeded bound args[2].
bool HasLimitEvent(const PaperExpression& e, const RunResult& run,
                   bool exceeded) {
  const int joint = std::stoi(e.args[1]);
  const std::optional<JointBound> bound = ParseJointBound(e.args[2]);
  for (const LimitEvent& ev : run.limit_events) {
    if (ev.joint != joint || ev.bound != bound) continue;
    if (!exceeded || ev.kind == LimitEventKind::kExceeded) return true;
  }
  return false;
}

json Evaluate(const PaperExpression& e, const CaseResults& runs) {
  switch (e.kind) {
    case Kind::kMetric:
      return Metric(runs, e.args[0]);
    case Kind::kReduction: {
      const json a = Metric(runs, e.args[0]), b = Metric(runs, e.args[1]);
      if (!a.is_number() || !b.is_number() || a.get<double>() == 0)
        return json();
      return (a.get<double>() - b.get<double>()) / a.get<double>();
    }
    case Kind::kKeepsBounds:
      return runs.at(e.args[0]).metrics.violations.total() == 0;
    case Kind::kExceeds:
      return HasLimitEvent(e, runs.at(e.args[0]), true);
    case Kind::kReaches:
      return HasLimitEvent(e, runs.at(e.args[0]), false);
    case Kind::kStatus:
      return ToString(runs.at(e.args[0]).status);
  }
  return json();
}

// The reason kinds of a run, in its order, each once.
std::vector<std::string> ReasonKindNames(const RunResult& run) {
  std::vector<std::string> names;
  for (const ReasonTag& tag : run.reason_kinds) {
    const std::string kind(ToString(tag.kind));
    if (std::find(names.begin(), names.end(), kind) == names.end())
      names.push_back(kind);
  }
  return names;
}

// A status(RUN) entry: reproduced when the run ended as the paper shows it,
// and (where the entry lists them) for no reason the paper does not show.
void CompareStatus(const PaperEntry& f, const RunResult& run,
                   ComparisonRow* row) {
  const std::vector<std::string> ours = ReasonKindNames(run);
  std::vector<std::string> paper, others;
  for (ReasonKind k : f.reasons) paper.emplace_back(ToString(k));
  for (const std::string& k : ours)
    if (!paper.empty() &&
        std::find(paper.begin(), paper.end(), k) == paper.end())
      others.push_back(k);
  row->run = f.ours.args[0];
  row->ours_reasons = ours;
  if (!paper.empty()) row->paper_reasons = paper;
  if (row->ours != f.paper) {
    row->deviation = "other status";
    row->verdict = Verdict::kDeviates;
  } else if (!others.empty()) {
    std::string list;
    for (const std::string& k : others) list += (list.empty() ? "" : ", ") + k;
    row->deviation = "also " + list;
    row->verdict = Verdict::kDeviates;
  } else {
    row->deviation = "none";
    row->verdict = Verdict::kReproduced;
  }
}

// Each run of a case with a paper block that is not ok: as the paper shows
// it (a status(RUN) figure of the case reproduced: its status, and no reason
// the figure does not list), or unexpected.
void SortNotOkRuns(const CaseComparison& c, json* summary) {
  for (const std::string& run : c.run_order) {
    if (c.runs->at(run).status == RunStatus::kOk) continue;
    const ComparisonRow* shown = nullptr;
    for (const ComparisonRow& row : c.rows)
      if (row.run == run && row.verdict == Verdict::kReproduced) shown = &row;
    if (shown)
      (*summary)["not_ok_as_the_paper_shows"].push_back(
          {{"run", c.name + "/" + run},
           {"figure", shown->figure},
           {"source", shown->source}});
    else
      (*summary)["not_ok_unexpected"].push_back(c.name + "/" + run);
  }
}

}  // namespace

std::string_view ToString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kReproduced:
      return "reproduced";
    case Verdict::kDeviates:
      return "deviates";
    case Verdict::kNotComparable:
      return "not_comparable";
  }
  return "unknown";
}

std::optional<Verdict> ParseVerdict(std::string_view name) {
  for (Verdict v :
       {Verdict::kReproduced, Verdict::kDeviates, Verdict::kNotComparable})
    if (ToString(v) == name) return v;
  return std::nullopt;
}

std::vector<ComparisonRow> ComparePaper(const PaperSpec& spec,
                                        const CaseResults& runs) {
  std::vector<ComparisonRow> rows;
  for (const PaperEntry& f : spec) {
    ComparisonRow row;
    row.figure = f.figure;
    row.source = f.source;
    row.paper = f.paper;
    row.ours = Evaluate(f.ours, runs);
    if (f.ours.kind == Kind::kStatus) {
      CompareStatus(f, runs.at(f.ours.args[0]), &row);
    } else if (f.paper.is_boolean() && row.ours.is_boolean()) {
      row.deviation = row.ours == f.paper ? "none" : "opposite";
      row.verdict =
          row.ours == f.paper ? Verdict::kReproduced : Verdict::kDeviates;
    } else if (f.paper.is_number() && row.ours.is_number()) {
      const double p = f.paper, o = row.ours;
      const double dev = p != 0 ? (o - p) / std::abs(p) : o - p;
      row.deviation = dev;
      row.band = f.tolerance;
      row.verdict = std::abs(dev) <= f.tolerance ? Verdict::kReproduced
                                                 : Verdict::kDeviates;
    }
    row.note = f.note;
    rows.push_back(std::move(row));
  }
  return rows;
}

json ToJson(const std::vector<ComparisonRow>& rows) {
  json out = json::array();
  for (const ComparisonRow& r : rows) {
    json j = {{"figure", r.figure},
              {"source", r.source},
              {"paper", r.paper},
              {"ours", r.ours},
              {"deviation", r.deviation},
              {"band", r.band ? json(*r.band) : json()},
              {"verdict", ToString(r.verdict)}};
    if (r.note) j["note"] = *r.note;
    if (r.run) {
      j["run"] = *r.run;
      j["ours_reasons"] = r.ours_reasons;
      if (r.paper_reasons) j["paper_reasons"] = *r.paper_reasons;
    }
    out.push_back(std::move(j));
  }
  return out;
}

std::vector<ComparisonRow> ComparisonRowsFromJson(const json& j) {
  std::vector<ComparisonRow> rows;
  try {
    for (const json& e : j) {
      ComparisonRow r;
      r.figure = e.at("figure").get<std::string>();
      r.source = e.at("source").get<std::string>();
      r.paper = e.at("paper");
      r.ours = e.at("ours");
      r.deviation = e.at("deviation");
      if (!e.at("band").is_null()) r.band = e.at("band").get<double>();
      const std::string verdict = e.at("verdict").get<std::string>();
      const std::optional<Verdict> v = ParseVerdict(verdict);
      if (!v)
        throw std::runtime_error("verdict \"" + verdict + "\" is unknown");
      r.verdict = *v;
      if (e.contains("note")) r.note = e.at("note").get<std::string>();
      if (e.contains("run")) {
        r.run = e.at("run").get<std::string>();
        r.ours_reasons = e.at("ours_reasons").get<std::vector<std::string>>();
        if (e.contains("paper_reasons"))
          r.paper_reasons =
              e.at("paper_reasons").get<std::vector<std::string>>();
      }
      rows.push_back(std::move(r));
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("comparison: ") + e.what());
  }
  return rows;
}

json SummarizeComparisons(const std::vector<CaseComparison>& cases) {
  json summary = {{"reproduced", 0},
                  {"deviates", 0},
                  {"not_comparable", 0},
                  {"deviating", json::array()},
                  {"not_comparable_figures", json::array()},
                  {"not_ok_as_the_paper_shows", json::array()},
                  {"not_ok_unexpected", json::array()}};
  for (const CaseComparison& c : cases) {
    SortNotOkRuns(c, &summary);
    for (const ComparisonRow& row : c.rows) {
      const std::string verdict(ToString(row.verdict));
      summary[verdict] = summary[verdict].get<int>() + 1;
      const std::string label = c.name + ": " + row.figure;
      if (row.verdict == Verdict::kDeviates)
        summary["deviating"].push_back(label);
      if (row.verdict == Verdict::kNotComparable)
        summary["not_comparable_figures"].push_back(label);
    }
  }
  return summary;
}

}  // namespace mfstudy::study
