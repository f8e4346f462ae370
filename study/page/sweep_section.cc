// A swept case as a whole (results.json `sweep_summary`): per run of the
// study file how many of its generated runs kept every limit, stayed within
// the force and position bands and kept contact; the torque reduction; the
// runs that are not ok, each with its reasons and a link to its config (a
// one-run study that reruns it alone); the sweep's figures.

#include <string>

#include "study/page/page_parts.h"

namespace mfstudy::study::page {

using nlohmann::json;

namespace {

// The swept keys, the counts by status, and a line per run of the study
// file.
void WriteGroups(json s, std::ostream& out) {
  out << "<h3>The sweep</h3>\n<p>" << Format(s["runs"]) << " runs over";
  for (const json& key : s.value("keys", json::array()))
    out << " <code>" << Format(key) << "</code>";
  json counts = s["status_counts"];
  out << ": " << Format(counts.value("ok", json(0))) << " ok, "
      << Format(counts.value("degraded", json(0))) << " degraded, "
      << Format(counts.value("failed", json(0))) << " failed.</p>\n";
  out << "<table><tr><th>run</th><th>runs</th><th>ok</th>"
         "<th>kept every joint limit</th><th>force error within band</th>"
         "<th>position error within band</th><th>kept contact</th>"
         "<th>failed</th></tr>\n";
  for (json g : s.value("groups", json::array())) {
    out << "<tr><td>" << Format(g["run"]) << "</td><td>" << Format(g["runs"])
        << "</td><td>" << Format(g["ok"]) << "</td><td>"
        << Format(g["within_limits"]) << "</td><td>"
        << Format(g["force_within_band"]) << " (≤ " << Format(g["force_band_N"])
        << " N)</td><td>" << Format(g["position_within_band"]) << " (≤ "
        << Format(g["position_band_m"]) << " m)</td><td>"
        << Format(g["kept_contact"]) << "</td><td>" << Format(g["failed"])
        << "</td></tr>\n";
  }
  out << "</table>\n";
}

// Each run past a joint bound with the rule that explains it, the
// unexplained ones open.
void WriteLimitExceptions(const std::string& case_name, const json& s,
                          std::ostream& out) {
  for (json g : s.value("groups", json::array())) {
    const json exceptions = g.value("limit_exceptions", json::array());
    if (exceptions.empty()) continue;
    out << "<p>" << Format(g["run"]) << ": " << exceptions.size()
        << " runs past a joint bound:";
    // Held in a local: items() of a temporary would dangle.
    const json by_explanation =
        g.value("limit_exceptions_by_explanation", json::object());
    for (const auto& item : by_explanation.items())
      if (item.value().get<int>() > 0)
        out << " " << Format(item.value()) << " " << Escape(item.key());
    out << ".</p>\n";
    for (const bool unexplained : {true, false}) {
      std::string list;
      size_t n = 0;
      for (const json& e : exceptions) {
        if ((e.value("explanation", "") == "unexplained") != unexplained)
          continue;
        ++n;
        const std::string run = e.value("run", "");
        list += "<li><a href=\"#" + Escape(case_name + "/" + run) + "\">" +
                Escape(run) + "</a> (" + Escape(e.value("explanation", "")) +
                "): " + Escape(e.value("detail", "")) + "</li>\n";
      }
      if (n == 0) continue;
      out << "<details" << (unexplained ? " open" : "") << "><summary>" << n
          << (unexplained ? " unexplained" : " explained") << "</summary><ul>\n"
          << list << "</ul></details>\n";
    }
  }
}

void WriteTorqueReduction(json s, std::ostream& out) {
  json t = s["torque_reduction"];
  if (t.value("pairs", 0) > 0)
    out << "<p>Torque reduction 1 − J<sub>τ</sub>/J<sub>τ, no τ term</sub> "
           "over "
        << Format(t["pairs"]) << " pairs of runs with the same swept values: "
        << "median " << Format(t["median"]) << ", from " << Format(t["min"])
        << " to " << Format(t["max"]) << ".</p>\n";
}

// Per delay of a stability map: the verdicts, the loop model's boundary and
// the simulated one (docs/stability.md).
void WriteStabilityRows(const json& s, std::ostream& out) {
  if (!s.contains("stability")) return;
  out << "<p>The force loop's stability, by delay: the loop model's critical "
         "k<sub>f</sub>/k̂<sub>f</sub> and the simulated boundary, between "
         "the largest ratio that converged and the smallest that did "
         "not.</p>\n<table><tr><th>delay [ticks]</th><th>runs</th>"
         "<th>converging</th><th>limit cycle</th><th>diverging</th>"
         "<th>model's boundary</th><th>simulated boundary</th></tr>\n";
  for (json r : s["stability"].value("rows", json::array()))
    out << "<tr><td>" << Format(r["delay_ticks"]) << "</td><td>"
        << Format(r["runs"]) << "</td><td>" << Format(r["converging"])
        << "</td><td>" << Format(r["limit_cycle"]) << "</td><td>"
        << Format(r["diverging"]) << "</td><td>"
        << Format(r["predicted_critical_ratio"]) << "</td><td>"
        << Format(r["last_converging_ratio"]) << " – "
        << Format(r["first_not_converging_ratio"]) << "</td></tr>\n";
  out << "</table>\n";
}

void WriteFailing(const json& s, std::ostream& out) {
  const json failing = s.value("failing", json::array());
  if (!failing.empty()) {
    out << "<details" << (failing.size() <= 20 ? " open" : "") << "><summary>"
        << failing.size()
        << " runs not ok (each config reruns its run alone)</summary><ul>\n";
    for (json f : failing) {
      out << "<li><a href=\"" << Escape(f.value("config", "")) << "\"><code>"
          << Format(f["run"]) << "</code></a> " << Format(f["status"]);
      std::string why;
      for (const json& reason : f.value("reasons", json::array()))
        why += (why.empty() ? "" : "; ") + Format(reason);
      if (why.empty() && !f.value("message", "").empty())
        why = Format(f["message"]);
      if (!why.empty()) out << ": " << why;
      out << "</li>\n";
    }
    out << "</ul></details>\n";
  }
}

void WriteFigures(const json& cs, std::ostream& out) {
  out << "<div class=\"figs\">\n";
  for (json f : cs.value("sweep_figures", json::array())) {
    const std::string src = f.value("src", "");
    out << "<figure><a href=\"" << Escape(src) << "\"><img src=\""
        << Escape(src) << "\" alt=\"" << Escape(src)
        << "\" loading=\"lazy\"></a><figcaption>" << Format(f["caption"])
        << "</figcaption></figure>\n";
  }
  out << "</div>\n";
}

}  // namespace

void WriteSweep(const std::string& case_name, const json& cs,
                std::ostream& out) {
  const json& s = cs.at("sweep_summary");
  WriteGroups(s, out);
  WriteNotOkGroups(cs.value("not_ok_by_reason", json::array()), out);
  WriteLimitExceptions(case_name, s, out);
  WriteTorqueReduction(s, out);
  WriteStabilityRows(s, out);
  WriteFailing(s, out);
  WriteFigures(cs, out);
}

}  // namespace mfstudy::study::page
