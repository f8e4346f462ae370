#include "study/experiments.h"

#include <cmath>

#include "study/json_reader.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

LawModel ParseLaw(const std::string& s) {
  return s == "kelvin-voigt"    ? LawModel::kKelvinVoigt
         : s == "hunt-crossley" ? LawModel::kHuntCrossley
                                : LawModel::kLinear;
}

// Force RMS error (normal force, t ≥ settle_s) and settling time (the last
// instant the normal force is more than 5 % of |F_d| off).
json ForceFigures(const RunConfig& cfg, const RunOutcome& out) {
  double sum2 = 0, settle = 0;
  long count = 0;
  for (const TickRecord& r : out.log.ticks) {
    const double err = r.normal_force_error_N;
    if (r.t_s >= cfg.settle_s) {
      sum2 += err * err;
      ++count;
    }
    if (err > 0.05 * std::abs(r.force_desired_N)) settle = r.t_s;
  }
  return {{"force_rms_error_N", count ? std::sqrt(sum2 / count) : 0.0},
          {"settling_s", settle},
          {"status", out.status},
          {"g_max", out.solver.value("g_max", 0.0)},
          {"command_outside_bounds_ticks",
           out.solver.value("command_outside_bounds_ticks", 0L)}};
}

}  // namespace

ContactLog MakeContactLog(const RunOutcome& out, const std::string& source) {
  ContactLog log;
  log.source = source;
  for (const TickRecord& r : out.log.ticks) {
    log.t_s.push_back(r.t_s);
    log.depth_m.push_back(r.depth_m);
    log.force_N.push_back(std::max(0.0, r.force_N));
    log.depth_rate_m_per_s.push_back(r.depth_rate_m_per_s);
  }
  return log;
}

void ValidateExperiment(const json& spec, const std::string& file,
                        const std::string& where) {
  internal::Reader r(spec, file, where + ".experiment");
  const std::string type =
      r.String("type", std::nullopt,
               {"identify_then_control", "identification_accuracy"});
  r.String("model", "linear", {"linear", "kelvin-voigt", "hunt-crossley"});
  if (type == "identify_then_control") {
    const json& f = r.Get("factors");
    if (!f.is_array() || f.empty())
      r.Fail("factors", "must be a non-empty array of numbers > 0");
    for (const json& x : f)
      if (!x.is_number() || !(x.get<double>() > 0))
        r.Fail("factors", "entries must be numbers > 0");
  } else {
    const json& levels = r.Get("noise_levels_N");
    if (!levels.is_array() || levels.empty())
      r.Fail("noise_levels_N", "must be a non-empty array");
    for (const json& x : levels)
      if (!x.is_number() || x.get<double>() < 0)
        r.Fail("noise_levels_N", "entries must be numbers >= 0");
    if (r.Has("excitations")) {
      const json& ex = r.Get("excitations");
      if (!ex.is_array() || ex.empty())
        r.Fail("excitations", "must be a non-empty array");
      for (const json& x : ex)
        if (x != "constant" && x != "sinusoidal")
          r.Fail("excitations",
                 "entries must be \"constant\" or \"sinusoidal\"");
    }
    r.Integer("trials", 0, 2);
    if (!r.Has("trials")) r.Fail("trials", "required key is missing");
    r.NonNegative("force_amplitude", 0.3);
    r.NonNegative("force_omega_rad_per_s", 2 * M_PI);
  }
  r.Finish();
}

json RunExperiment(const RunConfig& base_in, const json& spec) {
  RunConfig base = base_in;
  base.controller.certify = false;  // the certificate is not what these measure
  const LawModel law = ParseLaw(spec.value("model", "linear"));
  const double k_true = base.plant.contact.stiffness_N_per_m;
  json out = {{"type", spec["type"]},
              {"model", ToString(law)},
              {"k_true_N_per_m", k_true}};
  if (spec["type"] == "identify_then_control") {
    RunConfig truth = base;
    truth.controller.k_f_N_per_m = k_true;
    out["true_k"] = ForceFigures(truth, ExecuteRun(truth));
    for (const json& f : spec["factors"]) {
      const double factor = f;
      RunConfig before = base;
      before.controller.k_f_N_per_m = factor * k_true;
      const RunOutcome run_before = ExecuteRun(before);
      json row = {{"factor", factor},
                  {"k_hat_N_per_m", factor * k_true},
                  {"before", ForceFigures(before, run_before)}};
      try {
        const LawFit fit = FitContactLaw(
            MakeContactLog(run_before, base.case_name), law, IdentifyOptions{});
        const double k_id = fit.parameters.at("k").first;
        row["identified_k_N_per_m"] = k_id;
        row["identified_k_stderr_N_per_m"] = fit.parameters.at("k").second;
        RunConfig after = base;
        after.controller.k_f_N_per_m = k_id;
        row["after"] = ForceFigures(after, ExecuteRun(after));
      } catch (const std::invalid_argument& e) {
        row["identification_error"] = e.what();  // e.g. the run never touched
      }
      out["factors"].push_back(row);
    }
    return out;
  }
  // identification_accuracy
  const int trials = spec["trials"];
  const double amp = spec.value("force_amplitude", 0.3),
               w = spec.value("force_omega_rad_per_s", 2 * M_PI);
  std::vector<std::string> excitations = {"constant", "sinusoidal"};
  if (spec.contains("excitations"))
    excitations = spec["excitations"].get<std::vector<std::string>>();
  for (const double noise : spec["noise_levels_N"].get<std::vector<double>>()) {
    for (const std::string& excitation : excitations) {
      std::vector<double> k_hat;
      int covered = 0, failed = 0;
      for (int i = 0; i < trials; ++i) {
        RunConfig cfg = base;
        cfg.seed = base.seed + static_cast<std::uint64_t>(i);
        cfg.sensors.force_noise_N = noise;
        if (excitation == "sinusoidal") {
          cfg.reference.force_amplitude = amp;
          cfg.reference.force_omega_rad_per_s = w;
        }
        try {
          const LawFit fit =
              FitContactLaw(MakeContactLog(ExecuteRun(cfg), base.case_name),
                            law, IdentifyOptions{});
          const auto [k, se] = fit.parameters.at("k");
          k_hat.push_back(k);
          covered += std::abs(k - k_true) <= 2 * se;
        } catch (const std::invalid_argument&) {
          ++failed;
        }
      }
      double mean = 0, var = 0;
      for (double k : k_hat) mean += k / k_hat.size();
      for (double k : k_hat)
        var += (k - mean) * (k - mean) / std::max<size_t>(1, k_hat.size() - 1);
      out["points"].push_back(
          {{"force_noise_N", noise},
           {"excitation", excitation},
           {"trials", trials},
           {"failed", failed},
           {"bias_rel",
            k_hat.empty() ? json() : json((mean - k_true) / k_true)},
           {"spread_rel",
            k_hat.empty() ? json() : json(std::sqrt(var) / k_true)},
           {"coverage_2sigma",
            k_hat.empty() ? json() : json(double(covered) / k_hat.size())}});
    }
  }
  return out;
}

}  // namespace mfstudy::study
