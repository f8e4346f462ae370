// How k̂_f and the force fared after each change of the material, run by
// run (results.json `metrics.k_f_estimate.segments`): first a line per run
// counting the changes it recovered from, then a table per segment.

#include <algorithm>
#include <string>
#include <vector>

#include "study/page/page_parts.h"

namespace mfstudy::study::page {
namespace {

using nlohmann::json;

const std::vector<StiffnessSegment>& SegmentsOf(const CaseResults& runs,
                                                const std::string& name) {
  return runs.at(name).metrics.k_f_estimate.segments;
}

void WriteIntroduction(const KfEstimateMetrics& first, std::ostream& out) {
  out << "<h3>Online estimation of k<sub>f</sub></h3>\n<p>Each change of "
         "the material starts a segment; the first starts at the first "
         "contact. <em>Recovered</em>: the normal force error came within "
      << Format(json(first.recovery_band_N)) << " N within "
      << Format(json(first.recovery_s))
      << " s of the change's end and stayed there to the next change. The "
         "offline fit is the plant's contact law fitted with Ceres to the "
         "same run's log over the segment.</p>\n";
}

// Per run: the changes it recovered from, the slowest recovery, and whether
// it recovered after the first contact.
void WriteRecoveryTable(const json& cs, const CaseResults& runs,
                        const std::vector<std::string>& order,
                        std::ostream& out) {
  out << "<table><tr><th>run</th><th>changes recovered from</th>"
         "<th>slowest recovery [s]</th><th>after the first contact</th>"
         "</tr>\n";
  for (const std::string& name : order) {
    const std::vector<StiffnessSegment>& segs = SegmentsOf(runs, name);
    int changes = 0, recovered = 0;
    double slowest = 0;
    bool never = false;
    for (size_t i = 1; i < segs.size(); ++i) {
      ++changes;
      recovered += segs[i].recovered;
      if (segs[i].force_within_band_after_s)
        slowest = std::max(slowest, *segs[i].force_within_band_after_s);
      else
        never = true;
    }
    std::string first_contact = "–";
    if (!segs.empty())
      first_contact = segs[0].recovered ? "recovered" : "not recovered";
    const json& run = cs.at("runs").at(name);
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
}

// Segment i of every run that has one, headed by the first such run's.
void WriteSegmentTable(size_t i, const CaseResults& runs,
                       const std::vector<std::string>& order,
                       std::ostream& out) {
  const StiffnessSegment* head = nullptr;
  for (const std::string& name : order)
    if (i < SegmentsOf(runs, name).size()) {
      head = &SegmentsOf(runs, name)[i];
      break;
    }
  out << "<h4>";
  if (i == 0)
    out << "From the first contact (t = " << Format(json(head->start_s))
        << " s)";
  else
    out << "Change " << i << " at t = " << Format(json(head->start_s))
        << " s: material " << Format(head->from_k_material) << " → "
        << Format(json(head->to_k_material));
  out << "</h4>\n<div class=\"wide\"><table><tr><th>run</th>"
         "<th>force in band after [s]</th><th>recovered</th>"
         "<th>k̂ within 5 % after [s]</th><th>max force error [N]</th>"
         "<th>RMS error, transient / after [N]</th>"
         "<th>ticks past a bound</th><th>k̂ at the end [N/m]</th>"
         "<th>claimed σ [N/m]</th><th>true k<sub>f</sub> [N/m]</th>"
         "<th>±2σ covered</th><th>offline fit [N/m] (error)</th></tr>\n";
  for (const std::string& name : order) {
    const std::vector<StiffnessSegment>& segs = SegmentsOf(runs, name);
    if (i >= segs.size()) continue;
    const StiffnessSegment& s = segs[i];
    const std::optional<OfflineFit::Values>& fit = s.offline_fit.values;
    out << "<tr><td>" << Escape(name) << "</td><td>"
        << Format(s.force_within_band_after_s) << "</td><td>"
        << (s.recovered ? "yes" : "no") << "</td><td>"
        << Format(s.k_f_within_5pct_after_s) << "</td><td>"
        << Format(json(s.max_normal_force_error_N)) << "</td><td>"
        << Format(s.transient_rms_N) << " / " << Format(s.after_rms_N)
        << "</td><td>" << Format(json(s.beyond_bound_ticks)) << "</td><td>"
        << Format(s.final_k_f_hat_N_per_m) << "</td><td>"
        << Format(s.final_k_f_hat_sd_N_per_m) << "</td><td>"
        << Format(s.final_k_f_true_N_per_m) << "</td><td>"
        << Format(s.within_2sd_fraction) << "</td><td>"
        << Format(fit ? fit->k_f_N_per_m : std::nullopt) << " ("
        << Format(fit ? fit->relative_error : std::nullopt) << ", "
        << Format(json(s.offline_fit.status)) << ")</td></tr>\n";
  }
  out << "</table></div>\n";
}

}  // namespace

bool HasKfSegments(const CaseResults& runs) {
  for (const auto& [name, run] : runs)
    if (!run.metrics.k_f_estimate.segments.empty()) return true;
  return false;
}

void WriteKfSegments(const json& cs, const CaseResults& runs,
                     std::ostream& out) {
  const std::vector<std::string> order = RunOrder(cs);
  WriteIntroduction(runs.at(order.front()).metrics.k_f_estimate, out);
  WriteRecoveryTable(cs, runs, order, out);
  size_t most = 0;
  for (const std::string& name : order)
    most = std::max(most, SegmentsOf(runs, name).size());
  for (size_t i = 0; i < most; ++i) WriteSegmentTable(i, runs, order, out);
}

}  // namespace mfstudy::study::page
