#include <fstream>
#include <stdexcept>
#include <string>

#include "study/page/html_page.h"
#include "study/page/page_parts.h"

namespace mfstudy::study {

using nlohmann::json;
using page::Format;
using page::kStyle;

namespace {

void WriteHeadAndSummary(const json& c, std::ostream& out) {
  const std::string a = Format(c["a"].value("study", json())),
                    b = Format(c["b"].value("study", json()));
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      << "<title>mfstudy compare: " << a << " vs " << b << "</title>\n<style>\n"
      << kStyle << "</style></head><body>\n<h1>mfstudy compare</h1>\n"
      << "<p>A: <code>" << Format(c["a"].value("dir", json())) << "</code> ("
      << a << "); B: <code>" << Format(c["b"].value("dir", json()))
      << "</code> (" << b << "). Data: <a href=\"compare.json\">compare.json"
      << "</a>.</p>\n";
  const json& s = c["summary"];
  out << "<p><b>" << Format(s["matched_runs"]) << "</b> runs matched by name; "
      << "<b>" << Format(s["status_changes"]) << "</b> changed status; <b>"
      << Format(s["paper_verdict_changes"]) << "</b> paper verdicts changed; "
      << Format(s["only_in_a"]) << " runs only in A, " << Format(s["only_in_b"])
      << " only in B.</p>\n";
}

// Every matched run's status in A and B, with its reasons.
void WriteStatusTable(const json& c, std::ostream& out) {
  out << "<h2>Status</h2>\n<table><tr><th>run</th><th>A</th><th>B</th>"
         "<th>reasons in A</th><th>reasons in B</th></tr>\n";
  auto reasons = [](const json& list) {
    std::string text;
    for (const json& r : list) text += (text.empty() ? "" : "<br>") + Format(r);
    return text;
  };
  // The engine under the status where the two sides ran on different ones.
  auto engine = [](const json& r, const char* key) {
    return r.value("engine_a", "") == r.value("engine_b", "")
               ? std::string()
               : "<br><small>" + Format(r.value(key, json())) + "</small>";
  };
  for (const json& r : c["runs"]) {
    const std::string name = Format(r["case"]) + "/" + Format(r["run"]);
    out << "<tr><td>" << name << "</td><td class=\""
        << (r["status_changed"].get<bool>() ? "deviates" : "") << "\">"
        << Format(r["status_a"]) << engine(r, "engine_a") << "</td><td class=\""
        << (r["status_changed"].get<bool>() ? "deviates" : "") << "\">"
        << Format(r["status_b"]) << engine(r, "engine_b")
        << "</td><td style=\"text-align:left\">" << reasons(r["reasons_a"])
        << "</td><td style=\"text-align:left\">" << reasons(r["reasons_b"])
        << "</td></tr>\n";
  }
  out << "</table>\n";
}

void WritePaperVerdicts(const json& c, std::ostream& out) {
  if (!c["paper"].empty()) {
    out << "<h2>Paper figures</h2>\n<table><tr><th>case</th><th>figure</th>"
           "<th>ours in A</th><th>ours in B</th><th>verdict A</th>"
           "<th>verdict B</th></tr>\n";
    for (const json& p : c["paper"])
      out << "<tr><td>" << Format(p["case"]) << "</td><td>"
          << Format(p["figure"]) << "</td><td>" << Format(p["ours_a"])
          << "</td><td>" << Format(p["ours_b"]) << "</td><td class=\""
          << Format(p["verdict_a"]) << "\">" << Format(p["verdict_a"])
          << "</td><td class=\"" << Format(p["verdict_b"]) << "\">"
          << Format(p["verdict_b"]) << "</td></tr>\n";
    out << "</table>\n";
  }
}

void WriteUnmatchedRuns(const json& c, std::ostream& out) {
  for (const char* side : {"only_in_a", "only_in_b"}) {
    if (c[side].empty()) continue;
    out << "<p>Runs "
        << (std::string(side) == "only_in_a" ? "only in A" : "only in B")
        << ": ";
    bool first = true;
    for (const json& n : c[side]) {
      out << (first ? "" : ", ") << Format(n);
      first = false;
    }
    out << ".</p>\n";
  }
}

void WriteMetricsThatDiffer(const json& c, std::ostream& out) {
  out << "<h2>Metrics that differ</h2>\n";
  for (const json& r : c["runs"]) {
    out << "<h3>" << Format(r["case"]) << "/" << Format(r["run"]) << "</h3>\n";
    int rows = 0;
    for (const json& m : r["metrics"]) {
      if (!m["differs"].get<bool>()) continue;
      if (rows++ == 0)
        out << "<table><tr><th>metric</th><th>A</th><th>B</th><th>B − A</th>"
               "<th>relative</th></tr>\n";
      out << "<tr><td style=\"text-align:left\">" << Format(m["metric"])
          << "</td><td>" << Format(m["a"]) << "</td><td>" << Format(m["b"])
          << "</td><td>" << Format(m["delta"]) << "</td><td>"
          << Format(m["relative"]) << "</td></tr>\n";
    }
    out << (rows ? "</table>\n" : "<p>Every metric is the same.</p>\n");
  }
}

}  // namespace

void WriteCompareHtml(const json& c, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  WriteHeadAndSummary(c, out);
  WriteStatusTable(c, out);
  WritePaperVerdicts(c, out);
  WriteUnmatchedRuns(c, out);
  WriteMetricsThatDiffer(c, out);
  out << "</body></html>\n";
  out.close();  // the last buffer is written here: check after it
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

}  // namespace mfstudy::study
