#include "study/case_report/sweep_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "report/plot.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The metrics a sweep's figures show, from a run's results entry: a scalar
// metric, or (none) the torque reduction against its partner run.
struct Measure {
  const char* key;    // in the figures' file names
  const char* label;  // gnuplot enhanced text
  const char* caption;
  bool log;
  std::optional<ScalarMetric> metric;
};
const Measure kForceMeasure = {"max_normal_force_error_N",
                               "max normal force error after settle [N]",
                               "largest normal force error after settle_s",
                               true, ScalarMetric::kMaxNormalForceError};
const Measure kPositionMeasure = {"max_position_error_m",
                                  "max position error after settle [m]",
                                  "largest position error after settle_s", true,
                                  ScalarMetric::kMaxPositionError};
const Measure kReductionMeasure = {
    "torque_reduction",
    "torque reduction 1 - J_{/Symbol t}/J_{/Symbol t,no opt}",
    "torque reduction against the run without the "
    "τ term",
    false, std::nullopt};

bool IsRnnWithTerm(const RunConfig& c) {
  return IsRnn(c.controller.variant) && c.controller.formulation.optimise;
}
bool IsRnnWithoutTerm(const RunConfig& c) {
  return IsRnn(c.controller.variant) && !c.controller.formulation.optimise;
}

// The study file's runs of the case in order, each with its generated runs.
std::vector<std::pair<std::string, std::vector<const RunConfig*>>> Groups(
    const std::vector<const RunConfig*>& configs) {
  std::vector<std::pair<std::string, std::vector<const RunConfig*>>> groups;
  for (const RunConfig* c : configs) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const auto& g) {
      return g.first == c->study_run_name;
    });
    if (it == groups.end()) {
      groups.push_back({c->study_run_name, {}});
      it = groups.end() - 1;
    }
    it->second.push_back(c);
  }
  return groups;
}

// Torque reductions by the name of the run with the τ term: the first group
// with the term against the first without it, runs paired by swept values.
std::map<std::string, double> CalcReductions(
    const std::vector<const RunConfig*>& configs, const CaseResults& runs) {
  const auto groups = Groups(configs);
  const std::vector<const RunConfig*>* with = nullptr;
  const std::vector<const RunConfig*>* without = nullptr;
  for (const auto& [name, members] : groups) {
    if (!with && IsRnnWithTerm(*members.front())) with = &members;
    if (!without && IsRnnWithoutTerm(*members.front())) without = &members;
  }
  std::map<std::string, double> reductions;
  if (!with || !without) return reductions;
  std::map<std::string, const RunConfig*> by_values;
  for (const RunConfig* c : *without) by_values[c->sweep_values.dump()] = c;
  for (const RunConfig* c : *with) {
    const auto partner = by_values.find(c->sweep_values.dump());
    if (partner == by_values.end()) continue;
    const double a = runs.at(c->run_name).metrics.J_tau_Nms;
    const double b = runs.at(partner->second->run_name).metrics.J_tau_Nms;
    if (b > 0) reductions[c->run_name] = 1.0 - a / b;
  }
  return reductions;
}

// The largest amount by which the run's joint angles left their bounds
// [rad], from its limit events.
double MaxPositionOvershoot(const RunConfig& c, const RunResult& r) {
  double worst = 0;
  for (const LimitEvent& e : r.limit_events) {
    if (e.kind != LimitEventKind::kExceeded) continue;
    const int j = e.joint - 1;
    if (j < 0 || j >= c.bounds.q_max.size()) continue;
    if (e.bound == JointBound::kQMax)
      worst = std::max(worst, e.extreme - c.bounds.q_max[j]);
    if (e.bound == JointBound::kQMin)
      worst = std::max(worst, c.bounds.q_min[j] - e.extreme);
  }
  return worst;
}

// The value a figure shows for one run (nullopt: none, e.g. never settled).
std::optional<double> ValueOf(const Measure& m, const RunConfig& c,
                              const CaseResults& runs,
                              const std::map<std::string, double>& reductions) {
  if (!m.metric) {
    const auto it = reductions.find(c.run_name);
    if (it == reductions.end()) return std::nullopt;
    return it->second;
  }
  const std::optional<double> v =
      GetScalarMetric(runs.at(c.run_name).metrics, *m.metric);
  if (v && m.log && !(*v > 0)) return std::nullopt;  // no place on a log axis
  return v;
}

// y = fraction of the values ≤ x: the whole distribution, no bins to choose.
report::Series Ecdf(const std::string& label, std::vector<double> values) {
  std::sort(values.begin(), values.end());
  report::Series s;
  s.label = label;
  for (size_t i = 0; i < values.size(); ++i) {
    s.x.push_back(values[i]);
    s.y.push_back(static_cast<double>(i + 1) / values.size());
  }
  return s;
}

// A file-name-safe form of a key path ("plant.stiffness_N_per_m").
std::string Stem(const std::string& key) {
  std::string s;
  for (char ch : key)
    s += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return s;
}

json ToJson(const StabilityRow& r) {
  auto value = [](const std::optional<double>& v) {
    return v ? json(*v) : json();
  };
  return {{"delay_ticks", r.delay_ticks},
          {"runs", r.runs},
          {"converging", r.converging},
          {"limit_cycle", r.limit_cycle},
          {"diverging", r.diverging},
          {"predicted_critical_ratio", value(r.predicted_critical_ratio)},
          {"last_converging_ratio", value(r.last_converging_ratio)},
          {"first_not_converging_ratio", value(r.first_not_converging_ratio)}};
}

// The colours of dots by how a run did: good, in between, bad.
constexpr const char* kGoodColor = "#2ca02c";
constexpr const char* kMiddleColor = "#ff7f0e";
constexpr const char* kBadColor = "#d62728";

// A series of dots in one colour, unless it has none.
void AddDots(report::Series s, const char* color, report::LinePlot* p) {
  if (s.x.empty()) return;
  p->series.push_back(std::move(s));
  p->points.push_back(true);
  p->point_colors.push_back(color);
}

// The stability map: each run a dot at its ratio and delay, coloured by
// verdict; the model's boundary dashed over it.
report::LinePlot MakeStabilityMap(const std::string& case_name,
                                  const std::vector<StabilityCell>& cells,
                                  const std::vector<StabilityRow>& rows) {
  report::LinePlot p;
  p.title = case_name + ": stability map";
  p.x_label = "k_f / estimated k_f";
  p.y_label = "delay [ticks]";
  p.log_x = true;
  const std::pair<StabilityVerdict, const char*> kColors[] = {
      {StabilityVerdict::kConverging, kGoodColor},
      {StabilityVerdict::kLimitCycle, kMiddleColor},
      {StabilityVerdict::kDiverging, kBadColor}};
  for (const auto& [verdict, color] : kColors) {
    report::Series s;
    s.label = std::string(ToString(verdict));
    for (const StabilityCell& c : cells) {
      if (c.verdict != verdict) continue;
      s.x.push_back(c.ratio);
      s.y.push_back(c.delay_ticks);
    }
    AddDots(std::move(s), color, &p);
  }
  report::Series boundary;
  boundary.label = "loop model's boundary";
  for (const StabilityRow& r : rows) {
    if (!r.predicted_critical_ratio ||
        !std::isfinite(*r.predicted_critical_ratio))
      continue;
    boundary.x.push_back(*r.predicted_critical_ratio);
    boundary.y.push_back(r.delay_ticks);
  }
  if (!boundary.x.empty()) {
    p.series.push_back(std::move(boundary));
    p.points.push_back(false);
    p.dashed_tail = 1;
  }
  // A margin round the cells, so the first and last rows and columns are not
  // drawn on the frame.
  double lo = INFINITY, hi = 0;
  int top = 0;
  for (const StabilityCell& c : cells) {
    lo = std::min(lo, c.ratio);
    hi = std::max(hi, c.ratio);
    top = std::max(top, c.delay_ticks);
  }
  p.axes_range = {lo / 1.5, hi * 1.5, -0.5, top + 0.5};
  return p;
}

}  // namespace

std::vector<StabilityCell> CollectStabilityCells(
    const std::vector<const RunConfig*>& configs, const CaseResults& runs) {
  std::vector<StabilityCell> cells;
  for (const RunConfig* c : configs) {
    const std::optional<ForceStabilityMetrics>& f =
        runs.at(c->run_name).metrics.force_stability;
    if (!f) continue;
    StabilityCell cell;
    cell.ratio = c->plant.contact.stiffness_N_per_m / c->controller.k_f_N_per_m;
    cell.delay_ticks = c->delay.command_ticks + c->delay.measurement_ticks;
    cell.verdict = f->verdict;
    if (f->predicted) cell.critical_ratio = f->predicted->critical_ratio;
    cells.push_back(cell);
  }
  return cells;
}

std::vector<StabilityRow> CalcStabilityRows(
    const std::vector<StabilityCell>& cells) {
  std::set<double> ratios;
  std::map<int, std::vector<const StabilityCell*>> by_delay;
  for (const StabilityCell& c : cells) {
    ratios.insert(c.ratio);
    by_delay[c.delay_ticks].push_back(&c);
  }
  std::vector<StabilityRow> rows;
  if (ratios.size() < 2) return rows;
  for (auto& [delay, members] : by_delay) {
    std::sort(members.begin(), members.end(),
              [](const StabilityCell* a, const StabilityCell* b) {
                return a->ratio < b->ratio;
              });
    StabilityRow row;
    row.delay_ticks = delay;
    for (const StabilityCell* c : members) {
      ++row.runs;
      row.converging += c->verdict == StabilityVerdict::kConverging;
      row.limit_cycle += c->verdict == StabilityVerdict::kLimitCycle;
      row.diverging += c->verdict == StabilityVerdict::kDiverging;
      if (c->critical_ratio) row.predicted_critical_ratio = c->critical_ratio;
      if (row.first_not_converging_ratio) continue;
      if (c->verdict == StabilityVerdict::kConverging)
        row.last_converging_ratio = c->ratio;
      else
        row.first_not_converging_ratio = c->ratio;
    }
    rows.push_back(row);
  }
  return rows;
}

json ExplainLimitException(const RunConfig& c, const RunResult& r) {
  const ViolationTicks& v = r.metrics.violations;
  const long position = v.joint_position, speed = v.joint_velocity,
             torque = v.joint_torque;
  const long infeasible = r.solver.count(control::SolveStatus::kInfeasible);
  const SensorConfig& sn = c.sensors;
  const model::ContactParams& law = c.plant.contact;
  const double encoder_error = 4 * sn.encoder_noise_rad +
                               std::abs(sn.encoder_bias_rad) +
                               sn.encoder_quantization_rad;
  const double overshoot = MaxPositionOvershoot(c, r);
  char detail[400];
  json e = {{"run", c.run_name}};
  if (infeasible > 0) {
    std::snprintf(
        detail, sizeof detail,
        "the QP had no feasible point on %ld ticks (the least-squares "
        "command is used there)",
        infeasible);
    e["explanation"] = "infeasible";
  } else if (speed == 0 && torque == 0 && overshoot > 0 &&
             overshoot <= encoder_error) {
    std::snprintf(detail, sizeof detail,
                  "angles past their bounds by at most %.3g rad, within the "
                  "encoders' error %.3g rad (4 sigma + bias + quantum): the "
                  "bounds hold on the angles the controller reads",
                  overshoot, encoder_error);
    e["explanation"] = "encoder_error";
  } else if (position == 0 && speed == 0 &&
             (law.friction_coefficient > 0 || sn.force_noise_N > 0 ||
              sn.force_bias_N != 0 || law.law != model::ContactLaw::kLinear ||
              c.controller.k_f_N_per_m != law.stiffness_N_per_m)) {
    std::snprintf(detail, sizeof detail,
                  "the contact torque past its bound on %ld ticks: the "
                  "controller bounds the torque of its own contact model "
                  "(normal force k_f depth, no friction), and the plant's "
                  "force differs (friction %.2g, force noise %.2g N, bias "
                  "%.2g N, k_f estimate/k_f %.3g, law %s)",
                  torque, law.friction_coefficient, sn.force_noise_N,
                  sn.force_bias_N,
                  c.controller.k_f_N_per_m / law.stiffness_N_per_m,
                  std::string(model::ToString(law.law)).c_str());
    e["explanation"] = "force_model";
  } else {
    std::snprintf(detail, sizeof detail,
                  "%ld ticks past an angle bound (by up to %.3g rad), %ld past "
                  "a speed bound, %ld past a torque bound, with every tick "
                  "feasible",
                  position, overshoot, speed, torque);
    e["explanation"] = "unexplained";
  }
  e["detail"] = detail;
  return e;
}

bool IsSwept(const std::vector<const RunConfig*>& configs) {
  return std::any_of(configs.begin(), configs.end(), [](const RunConfig* c) {
    return !c->sweep_values.empty();
  });
}

bool InLargeSweep(const RunConfig& c) {
  return !c.sweep_values.empty() && c.case_runs > kMaxOverlaidRuns;
}

bool ReportReadsLog(const RunConfig& c) {
  return !InLargeSweep(c) || c.report.run_figures || c.report.animation ||
         !c.frame_times_s || !c.frame_times_s->empty();
}

json SummarizeSweep(const std::vector<const RunConfig*>& configs,
                    const CaseResults& runs) {
  json summary;
  std::set<std::string> keys;
  json status_counts = {{"ok", 0}, {"degraded", 0}, {"failed", 0}};
  json failing = json::array();
  for (const RunConfig* c : configs) {
    for (const auto& item : c->sweep_values.items()) keys.insert(item.key());
    const RunResult& r = runs.at(c->run_name);
    const std::string status(ToString(r.status));
    status_counts[status] = status_counts[status].get<int>() + 1;
    if (r.status != RunStatus::kOk)
      failing.push_back(
          {{"run", c->run_name},
           {"status", status},
           {"reasons", r.reasons},
           {"message", r.message},
           {"config", "config/" + c->case_name + "/" + c->run_name + ".json"}});
  }
  summary["runs"] = configs.size();
  summary["status_counts"] = status_counts;
  summary["keys"] = keys;
  json groups = json::array();
  for (const auto& [name, members] : Groups(configs)) {
    int ok = 0, failed = 0, within = 0, force = 0, position = 0, contact = 0;
    json exceptions = json::array();
    json explained = {{"infeasible", 0},
                      {"encoder_error", 0},
                      {"force_model", 0},
                      {"unexplained", 0}};
    for (const RunConfig* c : members) {
      const RunResult& r = runs.at(c->run_name);
      const RunMetrics& m = r.metrics;
      ok += r.status == RunStatus::kOk;
      failed += r.status == RunStatus::kFailed;
      if (m.violations.total() == 0) {
        ++within;
      } else {
        exceptions.push_back(ExplainLimitException(*c, r));
        const std::string why = exceptions.back()["explanation"];
        explained[why] = explained[why].get<int>() + 1;
      }
      // A run that ended before settle_s (failed, or stopped diverging) has
      // no settled error to be within a band.
      const bool settled = m.simulated_s >= c->settle_s;
      force += settled && m.settled.normal_force_N <= c->report.force_band_N;
      position += settled && m.settled.position_m <= c->report.position_band_m;
      contact += m.contact.first_contact_s >= 0 && m.contact.losses == 0;
    }
    groups.push_back(
        {{"run", name},
         {"runs", members.size()},
         {"ok", ok},
         {"failed", failed},
         {"within_limits", within},
         {"limit_exceptions", exceptions},
         {"limit_exceptions_by_explanation", explained},
         {"force_within_band", force},
         {"position_within_band", position},
         {"kept_contact", contact},
         {"force_band_N", members.front()->report.force_band_N},
         {"position_band_m", members.front()->report.position_band_m}});
  }
  summary["groups"] = groups;
  const std::map<std::string, double> reductions =
      CalcReductions(configs, runs);
  json reduction = {{"pairs", reductions.size()}};
  if (!reductions.empty()) {
    std::vector<double> v;
    for (const auto& [run, value] : reductions) v.push_back(value);
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    reduction["min"] = v.front();
    reduction["max"] = v.back();
    reduction["median"] = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    reduction["by_run"] = reductions;
  }
  summary["torque_reduction"] = reduction;
  summary["failing"] = failing;
  const std::vector<StabilityRow> rows =
      CalcStabilityRows(CollectStabilityCells(configs, runs));
  if (!rows.empty()) {
    json j = json::array();
    for (const StabilityRow& r : rows) j.push_back(ToJson(r));
    summary["stability"] = {{"rows", j}};
  }
  return summary;
}

json WriteSweepFigures(const std::string& case_name,
                       const std::vector<const RunConfig*>& configs,
                       const CaseResults& runs, const json& summary,
                       const fs::path& dir) {
  const std::map<std::string, double> reductions =
      CalcReductions(configs, runs);
  const auto groups = Groups(configs);
  json figures = json::array();
  std::vector<std::string> stems;
  auto write = [&](const report::LinePlot& plot, const std::string& stem,
                   const std::string& caption) {
    for (const report::Series& s : plot.series)
      if (s.x.empty()) return;  // gnuplot refuses an empty data block
    if (plot.series.empty()) return;
    report::WritePlotFiles(plot, dir.string(), stem);
    stems.push_back(stem);
    figures.push_back(
        {{"src", "figures/" + stem + ".png"}, {"caption", caption}});
  };
  const std::vector<Measure> measures = {kForceMeasure, kPositionMeasure,
                                         kReductionMeasure};
  for (const Measure& m : measures) {
    report::LinePlot p;
    p.title = case_name + ": the sweep";
    p.x_label = m.label;
    p.y_label = "fraction of runs";
    p.log_x = m.log;
    for (const auto& [name, members] : groups) {
      std::vector<double> values;
      for (const RunConfig* c : members)
        if (const auto v = ValueOf(m, *c, runs, reductions))
          values.push_back(*v);
      if (!values.empty()) p.series.push_back(Ecdf(name, values));
    }
    write(p, case_name + "_sweep_" + m.key + "_cdf",
          std::string("Distribution of the ") + m.caption +
              " over the sweep (empirical CDF), per run of the study file");
  }
  for (const std::string key : summary["keys"]) {
    // Only keys whose every value is a number have an axis.
    bool numeric = true, positive = true;
    double lo = INFINITY, hi = -INFINITY;
    for (const RunConfig* c : configs) {
      const json v = c->sweep_values.value(key, json());
      if (!v.is_number()) {
        numeric = false;
        break;
      }
      const double x = v.get<double>();
      positive = positive && x > 0;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    if (!numeric) continue;
    for (const Measure& m : measures) {
      report::LinePlot p;
      p.title = case_name + ": the sweep";
      p.x_label = report::PlainText(key);
      p.y_label = m.label;
      p.log_x = positive && hi > 20 * lo;  // a range over decades
      p.log_y = m.log;
      const std::pair<RunStatus, const char*> kStatusColors[] = {
          {RunStatus::kOk, kGoodColor},
          {RunStatus::kDegraded, kMiddleColor},
          {RunStatus::kFailed, kBadColor}};
      for (const auto& [status, color] : kStatusColors) {
        report::Series s;
        s.label = ToString(status);
        for (const RunConfig* c : configs) {
          if (runs.at(c->run_name).status != status) continue;
          const auto v = ValueOf(m, *c, runs, reductions);
          if (!v) continue;
          s.x.push_back(c->sweep_values[key].get<double>());
          s.y.push_back(*v);
        }
        AddDots(std::move(s), color, &p);
      }
      write(p, case_name + "_sweep_" + m.key + "_vs_" + Stem(key),
            std::string("The ") + m.caption + " of each run against " + key +
                ", by status");
    }
  }
  const std::vector<StabilityCell> cells = CollectStabilityCells(configs, runs);
  const std::vector<StabilityRow> rows = CalcStabilityRows(cells);
  if (!rows.empty())
    write(MakeStabilityMap(case_name, cells, rows),
          case_name + "_sweep_stability_map",
          "Stability map: each run at its k_f / k̂_f and delay, green "
          "converging, orange limit cycle, red diverging; dashed, the loop "
          "model's boundary (docs/stability.md)");
  report::DrawPlots(dir.string(), stems);
  return figures;
}

}  // namespace mfstudy::study
