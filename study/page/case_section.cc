#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "study/case_report/paper_comparison.h"
#include "study/page/page_parts.h"

namespace mfstudy::study::page {
namespace {

using nlohmann::json;

// The case's comparison rows, in the paper block's order, with the band
// that decides each verdict.
void WritePaperTable(const std::vector<ComparisonRow>& rows,
                     std::ostream& out) {
  out << "<table><tr><th>figure</th><th>paper</th><th>ours</th>"
         "<th>deviation</th><th>band</th><th>verdict</th><th>in the paper</th>"
         "<th>note</th></tr>\n";
  auto percent = [](const json& v, const char* format) {
    if (!v.is_number()) return Format(v);
    char buf[32];
    std::snprintf(buf, sizeof buf, format, 100 * v.get<double>());
    return std::string(buf);
  };
  // A status figure shows the reasons with the status.
  auto with_reasons = [](const json& value,
                         const std::vector<std::string>& reasons) {
    const std::string kinds = Join(reasons, ", ");
    return kinds.empty() ? Format(value) : Format(value) + " (" + kinds + ")";
  };
  for (const ComparisonRow& row : rows) {
    const std::string v(ToString(row.verdict));
    out << "<tr><td>" << Format(json(row.figure)) << "</td><td>"
        << with_reasons(row.paper,
                        row.paper_reasons.value_or(std::vector<std::string>{}))
        << "</td><td>" << with_reasons(row.ours, row.ours_reasons)
        << "</td><td>" << percent(row.deviation, "%+.1f %%") << "</td><td>"
        << percent(row.band ? json(*row.band) : json(), "±%.0f %%")
        << "</td><td class=\"" << v << "\">" << v << "</td><td>"
        << Format(json(row.source)) << "</td><td style=\"text-align:left\">"
        << Format(row.note) << "</td></tr>\n";
  }
  out << "</table>\n";
}

// A run's name with its description and swept values, by key path.
// A run's plant block of results.json in words: "pi_velocity servo at 1000
// Hz, bandwidth 40 Hz, semi_explicit_euler; delay 1 + 1 ticks, jitter
// 0.0002 s; force filter 30 Hz".
std::string DescribePlant(const json& plant) {
  auto number = [&](const char* key) {
    return plant.contains(key) ? Format(plant[key]) : std::string("?");
  };
  auto positive = [&](const char* key) {
    return plant.contains(key) && plant[key].is_number() &&
           plant[key].get<double>() > 0;
  };
  std::string text;
  if (plant.value("tracking", "") == "servo") {
    text = Escape(plant.value("servo", "?")) + " servo at " +
           number("rate_hz") + " Hz";
    if (plant.contains("bandwidth_hz"))
      text += ", bandwidth " + number("bandwidth_hz") + " Hz";
    if (plant.contains("gain_per_s"))
      text += ", K_v " + number("gain_per_s") + " /s";
    text += ", " + Escape(plant.value("integrator", "?"));
    if (plant.contains("armature_kg_m2")) text += ", rotor inertia";
  } else {
    text = "prescribed joints";
  }
  if (plant.contains("mujoco_contact"))
    text +=
        "; MuJoCo, " + Escape(plant.value("mujoco_contact", "?")) + " contact";
  if (positive("command_delay_ticks") || positive("measurement_delay_ticks"))
    text += "; delay " + number("command_delay_ticks") + " + " +
            number("measurement_delay_ticks") + " ticks";
  if (positive("jitter_s")) text += ", jitter " + number("jitter_s") + " s";
  if (positive("force_cutoff_hz"))
    text += "; force filter " + number("force_cutoff_hz") + " Hz";
  return text;
}

std::string RunCell(const std::string& name, const json& run) {
  std::string cell = Escape(name);
  if (run.contains("description"))
    cell += "<br><small>" + Format(run["description"]) + "</small>";
  const json sweep =
      run.value("sweep", json::object());  // items() keeps no copy
  for (const auto& item : sweep.items())
    cell += "<br><small>" + Escape(item.key()) + " = " + Format(item.value()) +
            "</small>";
  // The plant, where it is not the prescribed joints with exact timing
  // (results.json names it only then, so the paper's pages are unchanged).
  if (run.contains("plant") && run["plant"].is_object())
    cell += "<br><small>plant: " + DescribePlant(run["plant"]) + "</small>";
  return cell;
}

// Ticks per solver status by name, as "converged 3000, max_iterations 2".
std::string StatusCounts(const SolverSummary& s) {
  std::map<std::string, long> by_name;
  for (int i = 0; i < control::kNumSolveStatus; ++i) {
    const auto status = static_cast<control::SolveStatus>(i);
    if (s.count(status) > 0)
      by_name[std::string(control::ToString(status))] = s.count(status);
  }
  std::string counts;
  for (const auto& [name, n] : by_name)
    counts += (counts.empty() ? "" : ", ") + name + " " + Format(json(n));
  return counts;
}

// The force loop's verdict and growth rate; empty for a run without one.
std::string ForceLoopCell(const std::optional<ForceStabilityMetrics>& f) {
  if (!f) return "";
  return Escape(std::string(ToString(f->verdict))) + " (" +
         Format(json(f->growth_rate_per_s)) + ")";
}

void WriteRunsTable(const std::string& case_name, const json& cs,
                    const CaseResults& runs, std::ostream& out) {
  out << "<div class=\"wide\"><table><tr><th>run</th><th>status</th>"
         "<th>steady ‖τ‖ [N m]</th>"
         "<th>mean ‖τ‖ [N m]</th><th>J<sub>τ</sub> [N m s]</th>"
         "<th>max position error [m]</th><th>max force error [N]</th>"
         "<th>same since first contact [m], [N]</th>"
         "<th>first contact [s]</th><th>contact losses (time lost [s])</th>"
         "<th>force loop (growth [1/s])</th><th>violations q / q̇ / τ "
         "[ticks]</th>"
         "<th>RNN–exact gap [rad/s]</th><th>KKT residual</th>"
         "<th>settled TV of ω [rad/s²]</th><th>solver ticks</th>"
         "<th>wall [s]</th><th>files</th></tr>\n";
  for (const std::string& name : RunOrder(cs)) {
    const json& run = cs.at("runs").at(name);
    const RunResult& r = runs.at(name);
    const RunMetrics& m = r.metrics;
    std::string status = Escape(std::string(ToString(r.status)));
    if (!r.reasons.empty())
      status +=
          " <a href=\"#" + Escape(case_name + "/" + name) + "\">(why)</a>";
    const std::optional<ErrorMaxima>& since = m.since_contact;
    const ViolationTicks& v = m.violations;
    out << "<tr><td>" << RunCell(name, run)
        << "</td><td style=\"text-align:left\">" << status << "</td><td>"
        << Format(json(m.steady_tau_norm_Nm)) << "</td><td>"
        << Format(json(m.mean_tau_norm_Nm)) << "</td><td>"
        << Format(json(m.J_tau_Nms)) << "</td><td>"
        << Format(json(m.settled.position_m)) << "</td><td>"
        << Format(json(m.settled.force_N)) << "</td><td>"
        << Format(since ? json(since->position_m) : json()) << ", "
        << Format(since ? json(since->force_N) : json()) << "</td><td>"
        << Format(GetScalarMetric(m, ScalarMetric::kFirstContact))
        << "</td><td>" << Format(json(m.contact.losses)) << " ("
        << Format(json(m.contact.lost_s)) << ")</td><td>"
        << ForceLoopCell(m.force_stability) << "</td><td>"
        << Format(json(v.joint_position)) << " / "
        << Format(json(v.joint_velocity)) << " / "
        << Format(json(v.joint_torque)) << "</td><td>" << Format(m.rnn_gap_max)
        << "</td><td>" << Format(json(m.kkt_residual_max)) << "</td><td>"
        << Format(json(m.chattering.settled_total_variation_rad_per_s2))
        << "</td><td>" << Escape(StatusCounts(r.solver)) << "</td><td>"
        << Format(json(m.wall_s)) << "</td><td>"
        << (run.value("csv", json()).is_string()
                ? "<a href=\"" + Escape(run["csv"]) + "\">csv</a> "
                : std::string())
        << "<a href=\"" << Escape(run.at("config"))
        << "\">config</a></td></tr>\n";
  }
  out << "</table></div>\n";
  // Why a run is not ok, under the table (a wide table's cell squeezed them
  // into a column a word wide).
  std::string why;
  for (const std::string& name : RunOrder(cs)) {
    const RunResult& r = runs.at(name);
    if (r.reasons.empty()) continue;
    why += "<li id=\"" + Escape(case_name + "/" + name) + "\"><b>" +
           Escape(name) + "</b> " + Escape(std::string(ToString(r.status))) +
           ":<ul>";
    for (const std::string& reason : r.reasons)
      why += "<li>" + Escape(reason) + "</li>";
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

}  // namespace

void WriteCase(const std::string& name, const json& cs, std::ostream& out) {
  out << "<section class=\"case\" id=\"" << Escape(name) << "\">\n<h2>"
      << Escape(name) << "</h2>\n";
  if (cs.contains("description"))
    out << "<p class=\"description\">" << Format(cs["description"]) << "</p>\n";
  if (cs.contains("comparison"))
    WritePaperTable(ComparisonRowsFromJson(cs["comparison"]), out);
  if (cs.contains("sweep_summary")) WriteSweep(name, cs, out);
  // A large sweep's table of every run is there to look things up in.
  const bool folded = cs.at("runs").size() > 12;
  if (folded)
    out << "<details><summary>Every run (" << cs.at("runs").size()
        << ")</summary>\n";
  const CaseResults results = ReadCaseResults(cs);
  WriteRunsTable(name, cs, results, out);
  if (folded) out << "</details>\n";
  if (!folded && HasKfSegments(results)) WriteKfSegments(cs, results, out);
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

}  // namespace mfstudy::study::page
