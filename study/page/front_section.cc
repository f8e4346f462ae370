#include <map>
#include <string>
#include <vector>

#include "study/page/page_parts.h"

namespace mfstudy::study::page {
namespace {

using nlohmann::json;

// How many of the paper's figures are reproduced, and which are not.
void WriteSummary(const json& s, std::ostream& out) {
  out << "<p><b>Against the paper:</b> <span class=\"reproduced\">"
      << Format(s["reproduced"]) << " reproduced</span>, <span "
      << "class=\"deviates\">" << Format(s["deviates"]) << " deviate</span>, "
      << Format(s["not_comparable"]) << " not comparable.";
  for (const char* key : {"deviating", "not_comparable_figures"}) {
    if (s[key].empty()) continue;
    out << (std::string(key) == "deviating" ? " Deviating: "
                                            : " Not comparable: ");
    bool first = true;
    for (const json& label : s[key]) {
      out << (first ? "" : "; ") << Format(label);
      first = false;
    }
    out << ".";
  }
  out << "</p>\n";
}

// The runs not ok listed on the front page; a large sweep's others are
// listed in its case.
constexpr int kMaxListedOnFront = 50;

// The run cache's entries that failed their check (results.json
// `cache_entries_replaced`): their runs were simulated again.
void WriteReplacedEntries(const json& results, std::ostream& out) {
  const json replaced = results.value("cache_entries_replaced", json::array());
  if (!replaced.is_array() || replaced.empty()) return;
  out << "<p>Run cache: " << replaced.size()
      << " entries failed their check and their runs were simulated "
         "again:</p><ul>";
  for (const json& r : replaced)
    out << "<li>" << Format(r.value("case", json())) << "/"
        << Format(r.value("run", json())) << " (entry <code>"
        << Format(r.value("entry", json())).substr(0, 12)
        << "…</code>): " << Format(r.value("reason", json())) << "</li>";
  out << "</ul>\n";
}

// Whether any case was compared with the paper (a `paper` block).
bool HasPaperBlock(const json& results) {
  for (const auto& c : results.at("cases").items())
    if (c.value().contains("comparison")) return true;
  return false;
}

}  // namespace

std::string RunLink(const std::string& name) {
  return "<a href=\"#" + Escape(name) + "\">" + Escape(name) + "</a>";
}

// Each group with its count, its worst amount and its runs (the first ten).
void WriteNotOkGroups(const json& groups, std::ostream& out) {
  if (!groups.is_array() || groups.empty()) return;
  out << "<p>Not <code>ok</code>, by reason (each run under its first "
         "reason):</p><ul class=\"reason-groups\">";
  for (json g : groups) {
    const json names = g.value("names", json::array());
    out << "<li class=\"reason-group\" data-runs=\"" << Format(g["runs"])
        << "\"><b>" << Format(g["label"]) << "</b>: " << Format(g["runs"])
        << " runs";
    if (g["worst"].is_number())
      out << ", worst " << Format(g["worst"]) << " " << Format(g["unit"]);
    out << " (";
    for (size_t i = 0; i < names.size() && i < 10; ++i)
      out << (i ? ", " : "") << RunLink(names[i].get<std::string>());
    if (names.size() > 10) out << ", … " << names.size() - 10 << " more";
    out << ")</li>";
  }
  out << "</ul>\n";
}

namespace {

// The runs not ok of cases with a paper block: those the paper shows so (a
// status figure reproduced, with its source) and those it does not.
void WriteAgainstThePaper(const json& results, std::ostream& out) {
  const json summary = results.value("summary", json::object());
  const json shown = summary.value("not_ok_as_the_paper_shows", json::array());
  const json unexpected = summary.value("not_ok_unexpected", json::array());
  // "case/run": its reasons, as the run states them.
  auto reasons = [&](const std::string& name) {
    const size_t slash = name.find('/');
    const json& cs = results.at("cases").at(name.substr(0, slash));
    return Join(
        RunResultFromJson(cs.at("runs").at(name.substr(slash + 1))).reasons,
        "; ");
  };
  if (shown.empty() && unexpected.empty()) return;
  out << "<p class=\"paper-not-ok\">Of the cases compared with the paper: "
      << shown.size() << " runs not <code>ok</code> as the paper shows, "
      << "<b>" << unexpected.size() << " unexpected</b>.</p><ul>";
  for (const json& u : unexpected)
    out << "<li>unexpected: " << RunLink(u.get<std::string>()) << " ("
        << reasons(u.get<std::string>()) << ")</li>";
  for (json e : shown)
    out << "<li>as the paper shows: " << RunLink(e.value("run", "")) << " ("
        << Format(e["figure"]) << "; " << Format(e["source"]) << ")</li>";
  out << "</ul>\n";
}

// The study at a glance: cases and runs by status, and each run that is not
// ok with its reasons, linked to its case.
void WriteFront(const json& results, std::ostream& out) {
  std::map<std::string, int> by_status;
  int runs = 0, not_ok_runs = 0;
  std::string not_ok;
  const std::vector<std::string> cases = CaseOrder(results);
  for (const std::string& c : cases) {
    const json& cs = results.at("cases").at(c);
    const CaseResults case_runs = ReadCaseResults(cs);
    for (const std::string& r : RunOrder(cs)) {
      const RunResult& run = case_runs.at(r);
      const std::string status(ToString(run.status));
      ++by_status[status];
      ++runs;
      if (run.status == RunStatus::kOk) continue;
      if (++not_ok_runs > kMaxListedOnFront) continue;
      not_ok += "<li>" + RunLink(c + "/" + r) + ": " + Escape(status);
      const std::string why = Join(run.reasons, "; ");
      if (!why.empty()) not_ok += " (" + why + ")";
      not_ok += "</li>";
    }
  }
  out << "<div class=\"summary\" data-not-ok=\"" << not_ok_runs
      << "\"><p><b>Summary:</b> " << cases.size() << " cases, " << runs
      << " runs:";
  bool first = true;
  for (const auto& [status, count] : by_status) {
    out << (first ? " " : ", ") << count << " " << Escape(status);
    first = false;
  }
  out << ".</p>\n";
  WriteAgainstThePaper(results, out);
  WriteNotOkGroups(results.value("not_ok_by_reason", json::array()), out);
  if (!not_ok.empty())
    out << "<details><summary>Every run not <code>ok</code> (" << not_ok_runs
        << ")</summary><ul>" << not_ok
        << (not_ok_runs > kMaxListedOnFront
                ? "<li>… and " +
                      std::to_string(not_ok_runs - kMaxListedOnFront) +
                      " more: see each case</li>"
                : "")
        << "</ul></details>\n";
  WriteReplacedEntries(results, out);
  out << "</div>\n";
}

// "Engine: simbody for every run." or "Engines: simbody for 3 runs, mujoco
// (law contact) for 3 runs.", from each run's `engine`.
std::string DescribeEngines(const json& results) {
  std::map<std::string, int> runs;
  // A reference into `results` (or to an empty object), never a copy: the
  // range-fors below iterate it.
  static const json kNone = json::object();
  auto object = [](const json& j, const char* key) -> const json& {
    const auto it = j.find(key);
    return it != j.end() && it->is_object() ? *it : kNone;
  };
  for (const auto& c : object(results, "cases").items())
    for (const auto& r : object(c.value(), "runs").items()) {
      const json& run = r.value();
      if (!run.is_object()) continue;
      std::string engine = run.value("engine", "simbody");
      const json& plant = object(run, "plant");
      if (plant.contains("mujoco_contact"))
        engine += " (" + plant.value("mujoco_contact", "?") + " contact)";
      ++runs[engine];
    }
  if (runs.empty()) return "";
  if (runs.size() == 1)
    return "Engine: " + Escape(runs.begin()->first) + " for every run.";
  std::string text = "Engines:";
  for (const auto& [engine, n] : runs)
    text += (text.back() == ':' ? " " : ", ") + Escape(engine) + " for " +
            std::to_string(n) + (n == 1 ? " run" : " runs");
  return text + ".";
}

}  // namespace

void WriteHead(const json& results, std::ostream& out) {
  const std::string study = results.value("study", "study");
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      << "<title>mfstudy: " << Escape(study) << "</title>\n<style>\n"
      << kStyle << "</style></head><body>\n<h1>mfstudy: " << Escape(study)
      << "</h1>\n";
  if (results.contains("description"))
    out << "<p class=\"description\">" << Format(results["description"])
        << "</p>\n";
  out << "<p>Source: <code>" << Format(results.value("source", json()))
      << "</code>. Study wall time: "
      << Format(results.value("study_wall_s", json()))
      << " s (figures and frames "
      << Format(results.value("report_wall_s", json()))
      << " s). Data: <a href=\"results.json\">results.json</a>. "
      << DescribeEngines(results) << "</p>\n";
  WriteFront(results, out);
  out << "<ul>";
  for (const std::string& name : CaseOrder(results))
    out << "<li><a href=\"#" << Escape(name) << "\">" << Escape(name)
        << "</a></li>";
  out << "</ul>\n";
  if (results.contains("summary") && HasPaperBlock(results))
    WriteSummary(results["summary"], out);
}

}  // namespace mfstudy::study::page
