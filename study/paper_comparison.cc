#include "study/paper_comparison.h"

#include <cmath>
#include <regex>

#include "study/json_reader.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

struct Expr {
  std::string fn;                 // "", "reduction", "exceeds", "keeps_bounds"
  std::vector<std::string> args;  // run.metric paths, or run/joint/bound
};

bool ParseExpr(const std::string& s, Expr* e) {
  static const std::regex call(R"(^\s*(\w+)\s*\((.*)\)\s*$)");
  static const std::regex path(R"(^\s*([\w-]+)\.(\w+)\s*$)");
  std::smatch m;
  if (std::regex_match(s, m, call)) {
    e->fn = m[1];
    std::string rest = m[2];
    e->args.clear();
    size_t start = 0;
    for (size_t i = 0; i <= rest.size(); ++i) {
      if (i == rest.size() || rest[i] == ',') {
        std::string a = rest.substr(start, i - start);
        a.erase(0, a.find_first_not_of(' '));
        a.erase(a.find_last_not_of(' ') + 1);
        e->args.push_back(a);
        start = i + 1;
      }
    }
    if (e->fn == "reduction") return e->args.size() == 2;
    if (e->fn == "exceeds" || e->fn == "reaches") return e->args.size() == 3;
    if (e->fn == "keeps_bounds") return e->args.size() == 1;
    return false;
  }
  if (std::regex_match(s, m, path)) {
    e->fn = "";
    e->args = {s};
    return true;
  }
  return false;
}

std::vector<std::string> RunsOf(const Expr& e) {
  std::vector<std::string> runs;
  if (e.fn == "" || e.fn == "reduction") {
    for (const std::string& a : e.args)
      runs.push_back(a.substr(0, a.find('.')));
  } else {
    runs.push_back(e.args[0]);
  }
  return runs;
}

json Metric(const json& runs, const std::string& path) {
  const std::string run = path.substr(0, path.find('.'));
  const std::string key = path.substr(path.find('.') + 1);
  const json& m = runs.at(run).at("metrics");
  return m.contains(key) ? m.at(key) : json();
}

json Evaluate(const Expr& e, const json& runs) {
  if (e.fn == "") return Metric(runs, e.args[0]);
  if (e.fn == "reduction") {
    const json a = Metric(runs, e.args[0]), b = Metric(runs, e.args[1]);
    if (!a.is_number() || !b.is_number() || a.get<double>() == 0) return json();
    return (a.get<double>() - b.get<double>()) / a.get<double>();
  }
  const json& run = runs.at(e.args[0]);
  if (e.fn == "keeps_bounds") {
    const json& v = run.at("metrics").at("violations");
    return v.at("joint_position") == 0 && v.at("joint_velocity") == 0 &&
           v.at("joint_torque") == 0;
  }
  const int joint = std::stoi(e.args[1]);
  for (const json& ev : run.at("limit_events")) {
    if (ev.at("joint") != joint || ev.at("bound") != e.args[2]) continue;
    if (e.fn == "reaches" || ev.at("kind") == "exceeded") return true;
  }
  return false;
}

}  // namespace

json CalcLimitEvents(const RunConfig& cfg, const RunOutcome& out) {
  json events = json::array();
  const auto& ticks = out.log.ticks;
  if (ticks.empty()) return events;
  const int n = out.log.num_dofs;
  const control::JointBounds& b = cfg.bounds;
  struct Channel {
    const char* lo_name;
    const char* hi_name;
    const Eigen::VectorXd* lo;
    const Eigen::VectorXd* hi;
    int which;  // 0 q, 1 dq, 2 tau
  };
  const Channel channels[] = {
      {"q_min", "q_max", &b.q_min, &b.q_max, 0},
      {"dq_min", "dq_max", &b.dq_min, &b.dq_max, 1},
      {"tau_min", "tau_max", &b.tau_min, &b.tau_max, 2}};
  auto value = [&](const TickRecord& r, int which, int i) {
    return which == 0 ? r.q[i] : which == 1 ? r.dq[i] : r.tau[i];
  };
  for (const Channel& ch : channels) {
    for (int i = 0; i < n; ++i) {
      for (int side = 0; side < 2; ++side) {
        const double bound = side == 0 ? (*ch.lo)[i] : (*ch.hi)[i];
        const double sign =
            side == 0 ? -1.0 : 1.0;  // beyond = sign·(v − bound) > 0
        // 0: inside, 1: at the bound (within 1e-6), 2: beyond it by more than
        // 1e-9.
        auto state = [&](double v) {
          const double over = sign * (v - bound);
          return over > 1e-9 ? 2 : (over > -1e-6 ? 1 : 0);
        };
        int current = 0;
        double t0 = 0, extreme = 0;
        for (size_t k = 0; k <= ticks.size(); ++k) {
          const int s =
              k < ticks.size() ? state(value(ticks[k], ch.which, i)) : 0;
          if (s != current) {
            if (current != 0 && events.size() < 200) {
              events.push_back({{"joint", i + 1},
                                {"bound", side == 0 ? ch.lo_name : ch.hi_name},
                                {"kind", current == 2 ? "exceeded" : "reached"},
                                {"t_start_s", t0},
                                {"t_end_s", ticks[k - 1].t_s},
                                {"extreme", extreme}});
            }
            current = s;
            if (k < ticks.size()) {
              t0 = ticks[k].t_s;
              extreme = value(ticks[k], ch.which, i);
            }
          }
          if (k < ticks.size() && current != 0) {
            const double v = value(ticks[k], ch.which, i);
            extreme = sign > 0 ? std::max(extreme, v) : std::min(extreme, v);
          }
        }
      }
    }
  }
  return events;
}

void ValidatePaperSpec(const json& spec,
                       const std::vector<std::string>& run_names,
                       const std::string& file, const std::string& where) {
  if (!spec.is_array())
    throw ConfigError(file + ": " + where +
                      ".paper: must be an array of figures");
  static const std::vector<std::string> bounds = {
      "q_min", "q_max", "dq_min", "dq_max", "tau_min", "tau_max"};
  for (size_t i = 0; i < spec.size(); ++i) {
    internal::Reader r(spec[i], file,
                       where + ".paper[" + std::to_string(i) + "]");
    r.String("figure");
    const json& paper = r.Get("paper");
    if (!paper.is_number() && !paper.is_boolean())
      r.Fail("paper", "must be a number or true/false");
    const std::string ours = r.String("ours");
    r.NonNegative("tolerance", 0.2);
    r.String("note", "");
    r.Finish();
    Expr e;
    if (!ParseExpr(ours, &e))
      r.Fail("ours", "not an expression (docs/studies.md, the paper block)");
    if ((e.fn == "exceeds" || e.fn == "reaches") &&
        (std::find(bounds.begin(), bounds.end(), e.args[2]) == bounds.end() ||
         e.args[1].empty() ||
         e.args[1].find_first_not_of("0123456789") != std::string::npos)) {
      r.Fail("ours", "expects (RUN, JOINT number, BOUND)");
    }
    for (const std::string& run : RunsOf(e)) {
      if (std::find(run_names.begin(), run_names.end(), run) == run_names.end())
        r.Fail("ours", "no run named \"" + run + "\" in this case");
    }
  }
}

json ComparePaper(const json& spec, const json& runs) {
  json out = {{"paper", json::object()},
              {"ours", json::object()},
              {"deviation", json::object()},
              {"verdict", json::object()},
              {"notes", json::object()}};
  for (const json& f : spec) {
    const std::string name = f["figure"];
    Expr e;
    ParseExpr(f["ours"], &e);
    const json ours = Evaluate(e, runs);
    out["paper"][name] = f["paper"];
    out["ours"][name] = ours;
    std::string verdict = "deviates";
    if (f["paper"].is_boolean()) {
      out["deviation"][name] = ours == f["paper"] ? "none" : "opposite";
      if (ours == f["paper"]) verdict = "reproduced";
    } else if (ours.is_number()) {
      const double p = f["paper"], o = ours;
      const double dev = p != 0 ? (o - p) / std::abs(p) : o - p;
      out["deviation"][name] = dev;
      if (std::abs(dev) <= f.value("tolerance", 0.2)) verdict = "reproduced";
    } else {
      out["deviation"][name] = nullptr;
    }
    out["verdict"][name] = verdict;
    if (f.contains("note")) out["notes"][name] = f["note"];
  }
  return out;
}

}  // namespace mfstudy::study
