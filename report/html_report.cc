#include "report/html_report.h"

#include <sys/utsname.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace mfstudy::report {
namespace {

using nlohmann::json;

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Format(const json& v) {
  if (v.is_null()) return "–";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    return buf;
  }
  if (v.is_string()) return Escape(v.get<std::string>());
  return Escape(v.dump());
}

std::string Machine() {
  utsname u{};
  if (uname(&u) != 0) return "unknown";
  return std::string(u.sysname) + " " + u.release + " " + u.machine;
}

constexpr const char* kStyle =
    "body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:1400px;"
    "color:#222}\n"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
    "padding:3px 8px;text-align:right}th{background:#f3f3f3}"
    "td:first-child{text-align:left}\n"
    ".reproduced{color:#1a7f37;font-weight:bold}.deviates{color:#b35900;"
    "font-weight:bold}\n"
    ".figs{display:flex;flex-wrap:wrap}.figs figure{width:640px;margin:4px}"
    ".figs img{width:640px;border:1px solid #ddd}"
    ".figs figcaption{font-size:0.85em;color:#444}\n"
    ".wide{overflow-x:auto}\n";

// The keys of holder[objects] in the study file's order, holder[order]
// (results.json's `case_order`, a case's `run_order`): JSON objects keep none.
std::vector<std::string> InFileOrder(const json& holder, const char* order,
                                     const char* objects) {
  if (holder.contains(order))
    return holder[order].get<std::vector<std::string>>();
  std::vector<std::string> names;
  for (const auto& item : holder.at(objects).items())
    names.push_back(item.key());
  return names;
}

std::vector<std::string> CaseOrder(const json& results) {
  return InFileOrder(results, "case_order", "cases");
}

std::vector<std::string> RunOrder(const json& cs) {
  return InFileOrder(cs, "run_order", "runs");
}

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

// The study at a glance: cases and runs by status, and each run that is not
// ok with its reasons, linked to its case.
// The run cache's entries that failed their check (results.json
// `cache_entries_replaced`): their runs were simulated again.
void WriteReplacedEntries(const json& results, std::ostream& out) {
  const json replaced =
      results.value("cache_entries_replaced", json::array());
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

// A run's link on the front page: to its reasons in its case.
std::string RunLink(const std::string& name) {
  return "<a href=\"#" + Escape(name) + "\">" + Escape(name) + "</a>";
}

// The runs not ok by what went wrong (results.json `not_ok_by_reason`): each
// group with its count, its worst amount and its runs (the first ten).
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

// The runs not ok of cases with a paper block: those the paper shows so (a
// status figure reproduced, with its source) and those it does not.
void WriteAgainstThePaper(const json& results, std::ostream& out) {
  const json summary = results.value("summary", json::object());
  const json shown = summary.value("not_ok_as_the_paper_shows", json::array());
  const json unexpected = summary.value("not_ok_unexpected", json::array());
  // "case/run": its reasons, as the run states them.
  auto reasons = [&](const std::string& name) {
    const size_t slash = name.find('/');
    const json run = results.at("cases")
                         .value(name.substr(0, slash), json::object())
                         .value("runs", json::object())
                         .value(name.substr(slash + 1), json::object());
    std::string why;
    for (const json& r : run.value("reasons", json::array()))
      why += (why.empty() ? "" : "; ") + Format(r);
    return why;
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

void WriteFront(const json& results, std::ostream& out) {
  std::map<std::string, int> by_status;
  int runs = 0, not_ok_runs = 0;
  std::string not_ok;
  const std::vector<std::string> cases = CaseOrder(results);
  for (const std::string& c : cases) {
    const json& cs = results.at("cases").at(c);
    for (const std::string& r : RunOrder(cs)) {
      const json& run = cs.at("runs").at(r);
      const std::string status = run.value("status", "unknown");
      ++by_status[status];
      ++runs;
      if (status == "ok") continue;
      if (++not_ok_runs > kMaxListedOnFront) continue;
      not_ok += "<li>" + RunLink(c + "/" + r) + ": " + Escape(status);
      std::string why;
      for (const json& reason : run.value("reasons", json::array()))
        why += (why.empty() ? "" : "; ") + Format(reason);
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
      << " s). Data: <a href=\"results.json\">results.json</a>.</p>\n";
  WriteFront(results, out);
  out << "<ul>";
  for (const std::string& name : CaseOrder(results))
    out << "<li><a href=\"#" << Escape(name) << "\">" << Escape(name)
        << "</a></li>";
  out << "</ul>\n";
  if (results.contains("summary") && HasPaperBlock(results))
    WriteSummary(results["summary"], out);
}

// The case's comparison rows, in the paper block's order, with the band
// that decides each verdict.
void WritePaperTable(const json& rows, std::ostream& out) {
  out << "<table><tr><th>figure</th><th>paper</th><th>ours</th>"
         "<th>deviation</th><th>band</th><th>verdict</th><th>in the paper</th>"
         "<th>note</th></tr>\n";
  auto percent = [](const json& v, const char* format) {
    if (!v.is_number()) return Format(v);
    char buf[32];
    std::snprintf(buf, sizeof buf, format, 100 * v.get<double>());
    return std::string(buf);
  };
  for (const json& row : rows) {
    const std::string v = row["verdict"];
    // A status figure shows the reasons with the status.
    auto with_reasons = [&](const char* value, const char* reasons) {
      std::string text = Format(row[value]);
      const json list = row.value(reasons, json::array());
      std::string kinds;
      for (const json& k : list) kinds += (kinds.empty() ? "" : ", ") + Format(k);
      return kinds.empty() ? text : text + " (" + kinds + ")";
    };
    out << "<tr><td>" << Format(row["figure"]) << "</td><td>"
        << with_reasons("paper", "paper_reasons") << "</td><td>"
        << with_reasons("ours", "ours_reasons")
        << "</td><td>" << percent(row["deviation"], "%+.1f %%") << "</td><td>"
        << percent(row["band"], "±%.0f %%") << "</td><td class=\"" << v << "\">"
        << v << "</td><td>" << Format(row["source"])
        << "</td><td style=\"text-align:left\">"
        << Format(row.value("note", json())) << "</td></tr>\n";
  }
  out << "</table>\n";
}

void WriteRunsTable(const std::string& case_name, const json& cs,
                    std::ostream& out) {
  out << "<div class=\"wide\"><table><tr><th>run</th><th>status</th>"
         "<th>steady ‖τ‖ [N m]</th>"
         "<th>mean ‖τ‖ [N m]</th><th>J<sub>τ</sub> [N m s]</th>"
         "<th>max position error [m]</th><th>max force error [N]</th>"
         "<th>same since first contact [m], [N]</th>"
         "<th>first contact [s]</th><th>contact losses (time lost [s])</th>"
         "<th>violations q / q̇ / τ [ticks]</th>"
         "<th>RNN–exact gap [rad/s]</th><th>KKT residual</th>"
         "<th>settled TV of ω [rad/s²]</th><th>solver ticks</th>"
         "<th>wall [s]</th><th>files</th></tr>\n";
  for (const std::string& name : RunOrder(cs)) {
    // Copies: a key a hand-made results.json lacks reads as null (the
    // const operator[] of nlohmann::json must not be given a missing key).
    json run = cs.at("runs").at(name);
    json m = run.at("metrics");
    std::string run_cell = Escape(name);
    if (run.contains("description"))
      run_cell += "<br><small>" + Format(run["description"]) + "</small>";
    // A swept run's values, by key path.
    const json sweep = run.value("sweep", json::object());
    for (const auto& item : sweep.items())
      run_cell += "<br><small>" + Escape(item.key()) + " = " +
                  Format(item.value()) + "</small>";
    json contact = m.at("contact");
    std::string status = Format(run["status"]);
    if (!run.value("reasons", json::array()).empty())
      status +=
          " <a href=\"#" + Escape(case_name + "/" + name) + "\">(why)</a>";
    json v = m.at("violations");
    std::string counts;
    for (const auto& s : run.at("solver").at("status_counts").items())
      counts +=
          (counts.empty() ? "" : ", ") + s.key() + " " + Format(s.value());
    out << "<tr><td>" << run_cell << "</td><td style=\"text-align:left\">"
        << status << "</td><td>" << Format(m["steady_tau_norm_Nm"])
        << "</td><td>" << Format(m["mean_tau_norm_Nm"]) << "</td><td>"
        << Format(m["J_tau_Nms"]) << "</td><td>"
        << Format(m["max_position_error_m"]) << "</td><td>"
        << Format(m["max_force_error_N"]) << "</td><td>"
        << Format(m["max_position_error_since_contact_m"]) << ", "
        << Format(m["max_force_error_since_contact_N"]) << "</td><td>"
        << Format(m["first_contact_s"]) << "</td><td>"
        << Format(contact["losses"]) << " (" << Format(contact["lost_s"])
        << ")</td><td>" << Format(v["joint_position"]) << " / "
        << Format(v["joint_velocity"]) << " / " << Format(v["joint_torque"])
        << "</td><td>" << Format(m.value("rnn_gap_max", json())) << "</td><td>"
        << Format(m["kkt_residual_max"]) << "</td><td>"
        << Format(m["chattering"]["settled_total_variation_rad_per_s2"])
        << "</td><td>" << Escape(counts) << "</td><td>" << Format(m["wall_s"])
        << "</td><td>"
        << (run.value("csv", json()).is_string()
                ? "<a href=\"" + Escape(run["csv"]) + "\">csv</a> "
                : std::string())
        << "<a href=\"" << Escape(run["config"]) << "\">config</a></td></tr>\n";
  }
  out << "</table></div>\n";
  // Why a run is not ok, under the table (a wide table's cell squeezed them
  // into a column a word wide).
  std::string why;
  for (const std::string& name : RunOrder(cs)) {
    json run = cs.at("runs").at(name);  // a copy, as above
    const json reasons = run.value("reasons", json::array());
    if (reasons.empty()) continue;
    why += "<li id=\"" + Escape(case_name + "/" + name) + "\"><b>" +
           Escape(name) + "</b> " + Format(run["status"]) + ":<ul>";
    for (const json& reason : reasons) why += "<li>" + Format(reason) + "</li>";
    why += "</ul></li>\n";
  }
  if (!why.empty()) out << "<ul class=\"reasons\">\n" << why << "</ul>\n";
}

// The paper's figures a case is compared with ("Fig. 4" from a comparison
// row's source "Fig. 4, Sec. V-B"), for the captions.
std::string PaperFigures(const json& cs) {
  std::vector<std::string> figs;
  for (const json& row : cs.value("comparison", json::array())) {
    if (!row.contains("source") || !row["source"].is_string()) continue;
    const std::string source = row["source"];
    const std::string fig = source.substr(0, source.find(','));
    if (fig.rfind("Fig", 0) == 0 &&
        std::find(figs.begin(), figs.end(), fig) == figs.end())
      figs.push_back(fig);
  }
  std::string out;
  for (const std::string& f : figs) out += (out.empty() ? "" : ", ") + f;
  return out;
}

// What a figure or frame of the case shows, from its file name
// (figures/<case>_<kind>.png, figures/<case>_<run>_<kind>.png,
// frames/<case>_<run>_<k>_t<T>s.png, frames/<case>_<run>.gif).
std::string Caption(const std::string& src, const std::string& case_name,
                    const std::vector<std::string>& runs,
                    const std::string& paper) {
  const std::string file = src.substr(src.find('/') + 1);
  std::string stem = file.substr(0, file.rfind('.'));
  if (stem.rfind(case_name + "_", 0) == 0)
    stem = stem.substr(case_name.size() + 1);
  const bool gif =
      file.size() > 4 && file.compare(file.size() - 4, 4, ".gif") == 0;
  const bool frame = src.rfind("frames/", 0) == 0;
  static const std::vector<std::string> kCaseKinds = {
      "tau_norm",          "force",        "position_error",
      "orientation_error", "k_f_estimate", "normal_force_error",
      "rnn_vs_jmpi_joints"};
  const bool case_figure =
      !frame &&
      std::find(kCaseKinds.begin(), kCaseKinds.end(), stem) != kCaseKinds.end();
  std::string run;
  for (const std::string& r : runs)
    if (!case_figure && (stem == r || stem.rfind(r + "_", 0) == 0) &&
        r.size() > run.size())
      run = r;
  const std::string kind =
      run.empty() ? stem : stem.substr(std::min(stem.size(), run.size() + 1));
  std::string text;
  if (gif) {
    text = run + ": the run, animated";
  } else if (frame) {
    const size_t t = kind.rfind("_t");
    text = run +
           ": the arm, the tool's path and its force on the surface at t = " +
           (t == std::string::npos ? kind : kind.substr(t + 2));
  } else if (kind == "tau_norm") {
    text = "‖τ‖ = ‖Jᵀ F‖ over time, every run of the case";
  } else if (kind == "force") {
    text = "Normal contact force against the desired force, every run";
  } else if (kind == "position_error") {
    text = "Position error in the motion directions, every run";
  } else if (kind == "orientation_error") {
    text = "Angle of the tool axis from the desired one, every run";
  } else if (kind == "k_f_estimate") {
    text =
        "The controller's k̂_f over time, every run, against the material's "
        "true tangent stiffness along the first ok run's path (dashed) and "
        "that run's offline fit per segment";
  } else if (kind == "normal_force_error") {
    text =
        "Normal force error over time, every run, with the recovery band "
        "(dashed)";
  } else if (kind == "rnn_vs_jmpi_joints") {
    text =
        "Joint angles of the RNN run (solid) and the JMPI run (dashed), "
        "with the limits";
  } else if (kind == "trajectory") {
    text = run + ": the tool's path from above against the desired path";
  } else if (kind == "joints") {
    text = run + ": joint angles with their limits (dashed)";
  } else if (kind == "joint_speeds") {
    text = run + ": joint speeds with their limits (dashed)";
  } else if (kind == "path") {
    text = run + ": the tool's path and the arm at six instants";
  } else {
    text = stem;
  }
  if (!paper.empty() && !frame && !gif) text += " (the paper: " + paper + ")";
  return text;
}

// Images that open full size on click, each with its caption.
void WriteGallery(const json& images, const std::string& case_name,
                  const std::vector<std::string>& runs,
                  const std::string& paper, std::ostream& out) {
  out << "<div class=\"figs\">\n";
  for (const json& f : images) {
    const std::string src = f;
    out << "<figure><a href=\"" << Escape(src) << "\"><img src=\""
        << Escape(src) << "\" alt=\"" << Escape(src) << "\"></a><figcaption>"
        << Escape(Caption(src, case_name, runs, paper))
        << "</figcaption></figure>\n";
  }
  out << "</div>\n";
}

void WriteIdentifyThenControl(const json& e, std::ostream& out) {
  out << "<tr><th>k̂/k</th><th>identified k [N/m]</th><th>± [N/m]</th>"
         "<th>force RMS before [N]</th><th>settling before [s]</th>"
         "<th>force RMS after [N]</th><th>settling after [s]</th></tr>\n";
  out << "<tr><td>true k</td><td></td><td></td><td>"
      << Format(e["true_k"]["force_rms_error_N"]) << "</td><td>"
      << Format(e["true_k"]["settling_s"]) << "</td><td></td><td></td></tr>\n";
  for (const json& r : e["factors"]) {
    const json after = r.value("after", json());
    out << "<tr><td>" << Format(r["factor"]) << "</td><td>"
        << Format(r.value("identified_k_N_per_m", json())) << "</td><td>"
        << Format(r.value("identified_k_stderr_N_per_m", json())) << "</td><td>"
        << Format(r["before"]["force_rms_error_N"]) << "</td><td>"
        << Format(r["before"]["settling_s"]) << "</td><td>"
        << Format(after.is_null() ? json() : after["force_rms_error_N"])
        << "</td><td>" << Format(after.is_null() ? json() : after["settling_s"])
        << "</td></tr>\n";
  }
}

void WriteIdentificationAccuracy(const json& e, std::ostream& out) {
  out << "<tr><th>force noise [N]</th><th>excitation</th><th>trials</th>"
         "<th>bias of k̂</th><th>spread of k̂</th><th>±2σ coverage</th>"
         "<th>failed</th></tr>\n";
  for (const json& p : e.value("points", json::array())) {
    out << "<tr><td>" << Format(p["force_noise_N"]) << "</td><td>"
        << Format(p["excitation"]) << "</td><td>" << Format(p["trials"])
        << "</td><td>" << Format(p["bias_rel"]) << "</td><td>"
        << Format(p["spread_rel"]) << "</td><td>"
        << Format(p["coverage_2sigma"]) << "</td><td>" << Format(p["failed"])
        << "</td></tr>\n";
  }
}

void WriteExperiment(const json& e, std::ostream& out) {
  out << "<h3>Experiment: " << Format(e["type"]) << " (" << Format(e["model"])
      << " law, true k = " << Format(e["k_true_N_per_m"])
      << " N/m)</h3>\n<table>";
  if (e.contains("factors"))
    WriteIdentifyThenControl(e, out);
  else
    WriteIdentificationAccuracy(e, out);
  out << "</table>\n";
}

// How k̂_f and the force fared after each change of the material, run by
// run (results.json `metrics.k_f_estimate.segments`): first a line per run
// counting the changes it recovered from, then a table per segment.
bool HasKfSegments(const json& cs) {
  for (const auto& [name, run] : cs.at("runs").items()) {
    json m = run.value("metrics", json::object());
    json kf = m.value("k_f_estimate", json::object());
    if (!kf.value("segments", json::array()).empty()) return true;
  }
  return false;
}

void WriteKfSegments(const json& cs, std::ostream& out) {
  const std::vector<std::string> runs = RunOrder(cs);
  auto segments_of = [&](const std::string& name) {
    json m = cs.at("runs").at(name).value("metrics", json::object());
    return m.value("k_f_estimate", json::object());
  };
  json first = segments_of(runs.front());
  out << "<h3>Online estimation of k<sub>f</sub></h3>\n<p>Each change of "
         "the material starts a segment; the first starts at the first "
         "contact. <em>Recovered</em>: the normal force error came within "
      << Format(first.value("recovery_band_N", json())) << " N within "
      << Format(first.value("recovery_s", json()))
      << " s of the change's end and stayed there to the next change. The "
         "offline fit is the plant's contact law fitted with Ceres to the "
         "same run's log over the segment.</p>\n";
  out << "<table><tr><th>run</th><th>changes recovered from</th>"
         "<th>slowest recovery [s]</th><th>after the first contact</th>"
         "</tr>\n";
  size_t most = 0;
  for (const std::string& name : runs) {
    json segs = segments_of(name).value("segments", json::array());
    most = std::max(most, segs.size());
    int changes = 0, recovered = 0;
    double slowest = 0;
    bool never = false;
    for (size_t i = 1; i < segs.size(); ++i) {
      ++changes;
      recovered += segs[i].value("recovered", false);
      json after = segs[i].value("force_within_band_after_s", json());
      if (after.is_number())
        slowest = std::max(slowest, after.get<double>());
      else
        never = true;
    }
    std::string first_contact = "–";
    if (!segs.empty())
      first_contact =
          segs[0].value("recovered", false) ? "recovered" : "not recovered";
    json run = cs.at("runs").at(name);
    std::string cell = Escape(name);
    if (run.contains("description"))
      cell += "<br><small>" + Format(run["description"]) + "</small>";
    out << "<tr><td>" << cell << "</td><td>" << recovered << " of " << changes
        << "</td><td>"
        << (changes == 0 ? "–"
            : never      ? "never (out of band at the end)"
                         : Format(json(slowest)))
        << "</td><td>" << first_contact << "</td></tr>\n";
  }
  out << "</table>\n";
  for (size_t i = 0; i < most; ++i) {
    json head;
    for (const std::string& name : runs) {
      json segs = segments_of(name).value("segments", json::array());
      if (i < segs.size()) {
        head = segs[i];
        break;
      }
    }
    out << "<h4>";
    if (i == 0)
      out << "From the first contact (t = " << Format(head["start_s"]) << " s)";
    else
      out << "Change " << i << " at t = " << Format(head["start_s"])
          << " s: material " << Format(head["from_k_material"]) << " → "
          << Format(head["to_k_material"]);
    out << "</h4>\n<div class=\"wide\"><table><tr><th>run</th>"
           "<th>force in band after [s]</th><th>recovered</th>"
           "<th>k̂ within 5 % after [s]</th><th>max force error [N]</th>"
           "<th>RMS error, transient / after [N]</th>"
           "<th>ticks past a bound</th><th>k̂ at the end [N/m]</th>"
           "<th>claimed σ [N/m]</th><th>true k<sub>f</sub> [N/m]</th>"
           "<th>±2σ covered</th><th>offline fit [N/m] (error)</th></tr>\n";
    for (const std::string& name : runs) {
      json segs = segments_of(name).value("segments", json::array());
      if (i >= segs.size()) continue;
      json s = segs[i];
      json fit = s.value("offline_fit", json::object());
      out << "<tr><td>" << Escape(name) << "</td><td>"
          << Format(s["force_within_band_after_s"]) << "</td><td>"
          << (s.value("recovered", false) ? "yes" : "no") << "</td><td>"
          << Format(s["k_f_within_5pct_after_s"]) << "</td><td>"
          << Format(s["max_normal_force_error_N"]) << "</td><td>"
          << Format(s["transient_rms_N"]) << " / " << Format(s["after_rms_N"])
          << "</td><td>" << Format(s["beyond_bound_ticks"]) << "</td><td>"
          << Format(s["final_k_f_hat_N_per_m"]) << "</td><td>"
          << Format(s["final_k_f_hat_sd_N_per_m"]) << "</td><td>"
          << Format(s["final_k_f_true_N_per_m"]) << "</td><td>"
          << Format(s["within_2sd_fraction"]) << "</td><td>"
          << Format(fit.value("k_f_N_per_m", json())) << " ("
          << Format(fit.value("relative_error", json())) << ", "
          << Format(fit.value("status", json())) << ")</td></tr>\n";
    }
    out << "</table></div>\n";
  }
}

// A swept case as a whole (results.json `sweep_summary`): per run of the
// study file how many of its generated runs kept every limit, stayed within
// the force and position bands and kept contact; the torque reduction; the
// runs that are not ok, each with its reasons and a link to its config (a
// one-run study that reruns it alone); the sweep's figures.
void WriteSweep(const std::string& case_name, const json& cs,
                std::ostream& out) {
  // Copies, as in WriteRunsTable: a missing key reads as null.
  json s = cs.at("sweep_summary");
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
  WriteNotOkGroups(cs.value("not_ok_by_reason", json::array()), out);
  // Each run past a joint bound with the rule that explains it, the
  // unexplained ones open.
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
  json t = s["torque_reduction"];
  if (t.value("pairs", 0) > 0)
    out << "<p>Torque reduction 1 − J<sub>τ</sub>/J<sub>τ, no τ term</sub> "
           "over "
        << Format(t["pairs"]) << " pairs of runs with the same swept values: "
        << "median " << Format(t["median"]) << ", from " << Format(t["min"])
        << " to " << Format(t["max"]) << ".</p>\n";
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

void WriteCase(const std::string& name, const json& cs, std::ostream& out) {
  out << "<section class=\"case\" id=\"" << Escape(name) << "\">\n<h2>"
      << Escape(name) << "</h2>\n";
  if (cs.contains("description"))
    out << "<p class=\"description\">" << Format(cs["description"]) << "</p>\n";
  if (cs.contains("comparison")) WritePaperTable(cs["comparison"], out);
  if (cs.contains("sweep_summary")) WriteSweep(name, cs, out);
  // A large sweep's table of every run is there to look things up in.
  const bool folded = cs.at("runs").size() > 12;
  if (folded)
    out << "<details><summary>Every run (" << cs.at("runs").size()
        << ")</summary>\n";
  WriteRunsTable(name, cs, out);
  if (folded) out << "</details>\n";
  if (!folded && HasKfSegments(cs)) WriteKfSegments(cs, out);
  const std::vector<std::string> runs = RunOrder(cs);
  const std::string paper = PaperFigures(cs);
  WriteGallery(cs.value("figures", json::array()), name, runs, paper, out);
  if (cs.contains("experiment")) WriteExperiment(cs["experiment"], out);
  if (cs.contains("frames") && !cs["frames"].empty()) {
    out << "<h3>3-D frames and animations</h3>\n";
    // One heading per run: frames/<case>_<run>_… (the longest run name that
    // fits, as with captions).
    std::map<std::string, json> by_run;
    for (const json& f : cs["frames"]) {
      const std::string file = f.get<std::string>().substr(7);
      std::string run;
      for (const std::string& r : runs)
        if (file.rfind(name + "_" + r + "_", 0) == 0 ||
            file == name + "_" + r + ".gif")
          if (r.size() > run.size()) run = r;
      by_run[run].push_back(f);
    }
    for (const std::string& r : runs) {
      if (!by_run.count(r)) continue;
      out << "<h4>" << Escape(r) << "</h4>\n";
      WriteGallery(by_run[r], name, runs, paper, out);
    }
    if (by_run.count("")) WriteGallery(by_run[""], name, runs, paper, out);
  }
  out << "</section>\n";
}

}  // namespace

void WriteIndexHtml(const json& results, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  WriteHead(results, out);
  for (const std::string& name : CaseOrder(results))
    WriteCase(name, results.at("cases").at(name), out);
  out << "<h2>Machine</h2><p>" << Escape(Machine()) << "; "
      << MFSTUDY_LIBRARY_VERSIONS << ".</p>\n</body></html>\n";
  out.close();  // the last buffer is written here: check after it
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

void WriteCompareHtml(const json& c, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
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
  out << "<h2>Status</h2>\n<table><tr><th>run</th><th>A</th><th>B</th>"
         "<th>reasons in A</th><th>reasons in B</th></tr>\n";
  auto reasons = [](const json& list) {
    std::string text;
    for (const json& r : list) text += (text.empty() ? "" : "<br>") + Format(r);
    return text;
  };
  for (const json& r : c["runs"]) {
    const std::string name = Format(r["case"]) + "/" + Format(r["run"]);
    out << "<tr><td>" << name << "</td><td class=\""
        << (r["status_changed"].get<bool>() ? "deviates" : "") << "\">"
        << Format(r["status_a"]) << "</td><td class=\""
        << (r["status_changed"].get<bool>() ? "deviates" : "") << "\">"
        << Format(r["status_b"]) << "</td><td style=\"text-align:left\">"
        << reasons(r["reasons_a"]) << "</td><td style=\"text-align:left\">"
        << reasons(r["reasons_b"]) << "</td></tr>\n";
  }
  out << "</table>\n";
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
  out << "</body></html>\n";
  out.close();  // the last buffer is written here: check after it
  if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
}

}  // namespace mfstudy::report
