#include "study/experiments/experiments.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "study/run/runner.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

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
          {"status", ToString(out.status)},
          {"g_max", out.solver.g_max.value_or(0.0)},
          {"command_outside_bounds_ticks",
           out.solver.command_outside_bounds_ticks}};
}

}  // namespace

ContactLog MakeContactLog(const RunOutcome& out, const std::string& source) {
  ContactLog log;
  log.source = source;
  for (const TickRecord& r : out.log.ticks) {
    log.t_s.push_back(r.t_s);
    log.depth_m.push_back(r.depth_m);
    log.force_N.push_back(r.force_N);  // noise below zero is data too
    log.depth_rate_m_per_s.push_back(r.depth_rate_m_per_s);
  }
  return log;
}

namespace {

// Each factor: the run with k̂_f = factor·k_f, k_f identified from its log,
// and the run again with the identified value.
json RunIdentifyThenControl(const RunConfig& base, const ExperimentSpec& spec,
                            json out) {
  const double k_true = base.plant.contact.stiffness_N_per_m;
  RunConfig truth = base;
  truth.controller.k_f_N_per_m = k_true;
  out["true_k"] = ForceFigures(truth, SimulateRun(truth));
  for (const double factor : spec.factors) {
    RunConfig before = base;
    before.controller.k_f_N_per_m = factor * k_true;
    const RunOutcome run_before = SimulateRun(before);
    json row = {{"factor", factor},
                {"k_hat_N_per_m", factor * k_true},
                {"before", ForceFigures(before, run_before)}};
    try {
      const LawFit fit =
          FitContactLaw(MakeContactLog(run_before, base.case_name), spec.law,
                        IdentifyOptions{});
      const double k_id = fit.parameters.at("k").first;
      row["identified_k_N_per_m"] = k_id;
      row["identified_k_stderr_N_per_m"] = fit.parameters.at("k").second;
      RunConfig after = base;
      after.controller.k_f_N_per_m = k_id;
      row["after"] = ForceFigures(after, SimulateRun(after));
    } catch (const std::invalid_argument& e) {
      row["identification_error"] = e.what();  // e.g. the run never touched
    }
    out["factors"].push_back(row);
  }
  return out;
}

// One point: `trials` seeded runs at one noise level and excitation, each
// identified: bias and spread of k̂ and the coverage of its ±2σ interval.
json RunAccuracyPoint(const RunConfig& base, const ExperimentSpec& spec,
                      double noise, Excitation excitation) {
  const double k_true = base.plant.contact.stiffness_N_per_m;
  std::vector<double> k_hat;
  int covered = 0, failed = 0;
  for (int i = 0; i < spec.trials; ++i) {
    RunConfig cfg = base;
    cfg.seed = base.seed + static_cast<std::uint64_t>(i);
    cfg.sensors.force_noise_N = noise;
    if (excitation == Excitation::kSinusoidal) {
      cfg.reference.force_amplitude = spec.force_amplitude;
      cfg.reference.force_omega_rad_per_s = spec.force_omega_rad_per_s;
    }
    try {
      const LawFit fit =
          FitContactLaw(MakeContactLog(SimulateRun(cfg), base.case_name),
                        spec.law, IdentifyOptions{});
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
  return {
      {"force_noise_N", noise},
      {"excitation", ToString(excitation)},
      {"trials", spec.trials},
      {"failed", failed},
      {"bias_rel", k_hat.empty() ? json() : json((mean - k_true) / k_true)},
      {"spread_rel", k_hat.empty() ? json() : json(std::sqrt(var) / k_true)},
      {"coverage_2sigma",
       k_hat.empty() ? json() : json(double(covered) / k_hat.size())}};
}

}  // namespace

json RunExperiment(const RunConfig& base_in, const ExperimentSpec& spec) {
  RunConfig base = base_in;
  base.controller.certify = false;  // the certificate is not what these measure
  json out = {{"type", ToString(spec.type)},
              {"model", model::ToString(spec.law)},
              {"k_true_N_per_m", base.plant.contact.stiffness_N_per_m}};
  switch (spec.type) {
    case ExperimentType::kIdentifyThenControl:
      return RunIdentifyThenControl(base, spec, out);
    case ExperimentType::kIdentificationAccuracy:
      for (const double noise : spec.noise_levels_N)
        for (const Excitation excitation : spec.excitations)
          out["points"].push_back(
              RunAccuracyPoint(base, spec, noise, excitation));
      return out;
  }
  return out;
}

}  // namespace mfstudy::study
