// Contact-stiffness identification with Ceres; Ceres types stay in this file.
#include "study/identify.h"

#include <ceres/ceres.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "report/plot.h"
#include "study/publish.h"

namespace mfstudy::study {
namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& rule) {
  throw std::invalid_argument(where + ": " + rule);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    cell.erase(0, cell.find_first_not_of(" \t\r"));
    cell.erase(cell.find_last_not_of(" \t\r") + 1);
    out.push_back(cell);
  }
  return out;
}

// Parameters: p = [log k, offset, p₂, n]. The model of each law:
//   linear        k δ
//   kelvin-voigt  max(0, k δ + c δ̇),         p₂ = c
//   hunt-crossley max(0, k δⁿ (1 + α δ̇)),    p₂ = α = c/k
// (α keeps Hunt–Crossley's columns of the Jacobian within a few decades of
// each other; c itself is 10⁶ times k's scale, and the covariance's SVD would
// drop it as a null direction.)
struct ContactResidual {
  double depth, rate, force;
  LawModel law;
  template <typename T>
  bool operator()(const T* p, T* residual) const {
    const T delta = T(depth) - p[1];
    T model = T(0);
    if (delta > T(0)) {
      const T k = exp(p[0]);
      if (law == LawModel::kLinear) {
        model = k * delta;
      } else if (law == LawModel::kKelvinVoigt) {
        model = k * delta + p[2] * T(rate);
      } else {
        model = k * pow(delta, p[3]) * (T(1) + p[2] * T(rate));
      }
      if (model < T(0)) model = T(0);
    }
    residual[0] = model - T(force);
    return true;
  }
};

double Evaluate(const std::array<double, 4>& p, LawModel law, double depth,
                double rate) {
  double r = 0;
  ContactResidual{depth, rate, 0.0, law}(p.data(), &r);
  return r;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

std::string ToString(LawModel law) {
  switch (law) {
    case LawModel::kLinear:
      return "linear";
    case LawModel::kKelvinVoigt:
      return "kelvin-voigt";
    case LawModel::kHuntCrossley:
      return "hunt-crossley";
  }
  return "?";
}

ContactLog LoadContactLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open log file");
  std::string line;
  if (!std::getline(in, line))
    Fail(path, "empty file (a header row is required)");
  const std::vector<std::string> header = SplitCsv(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int c_depth = column("depth"), c_force = column("force");
  const int c_rate = column("depth_rate"), c_t = column("t");
  if (c_depth < 0) Fail(path, "missing column \"depth\" (m)");
  if (c_force < 0)
    Fail(path, "missing column \"force\" (N, normal force magnitude)");
  ContactLog log;
  log.source = path;
  int row = 1;
  auto number = [&](const std::vector<std::string>& cells, int c,
                    const std::string& name) {
    if (c >= static_cast<int>(cells.size()))
      Fail(path + ": row " + std::to_string(row),
           "column \"" + name + "\" is missing");
    char* end = nullptr;
    const double v = std::strtod(cells[c].c_str(), &end);
    if (cells[c].empty() || *end != '\0' || !std::isfinite(v))
      Fail(path + ": row " + std::to_string(row),
           "column \"" + name + "\" = \"" + cells[c] +
               "\" is not a finite number");
    return v;
  };
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    log.depth_m.push_back(number(cells, c_depth, "depth"));
    const double f = number(cells, c_force, "force");
    if (f < 0)
      Fail(path + ": row " + std::to_string(row),
           "force must be >= 0 (the normal force magnitude)");
    log.force_N.push_back(f);
    if (c_rate >= 0)
      log.depth_rate_m_per_s.push_back(number(cells, c_rate, "depth_rate"));
    if (c_t >= 0) log.t_s.push_back(number(cells, c_t, "t"));
  }
  if (log.force_N.empty()) Fail(path, "no samples");
  if (std::all_of(log.force_N.begin(), log.force_N.end(),
                  [](double f) { return f == 0; }))
    Fail(path, "the force is zero everywhere: no contact to identify");
  // A depth rate from the time column when the log has none.
  if (log.depth_rate_m_per_s.empty() && log.t_s.size() == log.depth_m.size() &&
      log.t_s.size() > 2) {
    const size_t N = log.t_s.size();
    log.depth_rate_m_per_s.resize(N);
    for (size_t i = 0; i < N; ++i) {
      const size_t a = i == 0 ? 0 : i - 1, b = i + 1 == N ? i : i + 1;
      const double dt = log.t_s[b] - log.t_s[a];
      if (!(dt > 0)) Fail(path, "column \"t\" must increase strictly");
      log.depth_rate_m_per_s[i] = (log.depth_m[b] - log.depth_m[a]) / dt;
    }
  }
  return log;
}

LawFit FitContactLaw(const ContactLog& log, LawModel law,
                     const IdentifyOptions& options) {
  LawFit fit;
  fit.law = law;
  const int N = static_cast<int>(log.force_N.size());
  fit.samples = N;
  fit.unknowns = law == LawModel::kLinear        ? 2
                 : law == LawModel::kKelvinVoigt ? 3
                                                 : 4;
  const bool damped = law != LawModel::kLinear;
  if (damped && log.depth_rate_m_per_s.size() != log.force_N.size())
    Fail(log.source,
         ToString(law) +
             " needs a \"depth_rate\" column (or \"t\" to derive it)");
  // Contact samples determine the fit; fewer than the unknowns cannot.
  const double fmax = *std::max_element(log.force_N.begin(), log.force_N.end());
  std::vector<int> contact;
  for (int i = 0; i < N; ++i)
    if (log.force_N[i] > 0.02 * fmax) contact.push_back(i);
  if (static_cast<int>(contact.size()) < fit.unknowns + 1)
    Fail(log.source, std::to_string(contact.size()) + " contact samples for " +
                         std::to_string(fit.unknowns) + " unknowns of " +
                         ToString(law) +
                         ": need more samples in contact than unknowns");
  // Start: the line through the contact samples (k, offset), c = 0, n = 1.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i : contact) {
    sx += log.depth_m[i];
    sy += log.force_N[i];
    sxx += log.depth_m[i] * log.depth_m[i];
    sxy += log.depth_m[i] * log.force_N[i];
  }
  const double M = contact.size(), den = M * sxx - sx * sx;
  double k0 =
      den > 0 ? (M * sxy - sx * sy) / den : fmax / std::max(1e-9, sx / M);
  if (!(k0 > 0))
    k0 = fmax / std::max(1e-9, *std::max_element(log.depth_m.begin(),
                                                 log.depth_m.end()));
  const double off0 = den > 0 && k0 > 0 ? (sx - sy / k0) / M : 0.0;
  std::array<double, 4> p = {std::log(std::max(k0, 1e-9)), off0, 0.0, 1.0};

  // One problem for the three stages; the shared loss is swapped between them.
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::LossFunctionWrapper loss(nullptr, ceres::TAKE_OWNERSHIP);
  for (int i = 0; i < N; ++i) {
    const double rate = damped ? log.depth_rate_m_per_s[i] : 0.0;
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ContactResidual, 1, 4>(
            new ContactResidual{log.depth_m[i], rate, log.force_N[i], law}),
        &loss, p.data());
  }
  std::vector<int> free, fixed;
  for (int j = 0; j < 4; ++j) {
    const bool is_fixed = (law == LawModel::kLinear && j >= 2) ||
                          (law == LawModel::kKelvinVoigt && j == 3);
    (is_fixed ? fixed : free).push_back(j);
  }
  if (!fixed.empty())
    problem.SetManifold(p.data(), new ceres::SubsetManifold(4, fixed));
  if (law == LawModel::kHuntCrossley) {
    problem.SetParameterLowerBound(p.data(), 3, 0.5);
    problem.SetParameterUpperBound(p.data(), 3, 3.0);
  }
  auto solve = [&](double huber_scale, int max_iterations) {
    loss.Reset(new ceres::HuberLoss(huber_scale), ceres::TAKE_OWNERSHIP);
    ceres::Solver::Options o;
    o.linear_solver_type = ceres::DENSE_QR;
    o.max_num_iterations = max_iterations;
    o.logging_type =
        options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
    o.minimizer_progress_to_stdout = options.verbose;
    ceres::Solver::Summary summary;
    ceres::Solve(o, &problem, &summary);
    return std::make_pair(summary.IsSolutionUsable() &&
                              summary.termination_type == ceres::CONVERGENCE,
                          summary.BriefReport());
  };
  // Huber scale from the data: first 5 % of the median contact force, then
  // 1.345 σ̂ with σ̂ the residuals' MAD-based deviation (95 % Gaussian
  // efficiency).
  std::vector<double> fc;
  for (int i : contact) fc.push_back(log.force_N[i]);
  solve(std::max(1e-9, 0.05 * Median(fc)), 20);
  std::vector<double> abs_res(N);
  for (int i = 0; i < N; ++i)
    abs_res[i] = std::abs(Evaluate(p, law, log.depth_m[i],
                                   damped ? log.depth_rate_m_per_s[i] : 0.0) -
                          log.force_N[i]);
  const double sigma = std::max(1e-12, 1.4826 * Median(abs_res));
  const auto [ok, report] = solve(1.345 * sigma, options.max_iterations);
  fit.status = ok ? LawFit::Status::kConverged : LawFit::Status::kNoConvergence;
  fit.message = report;

  double rss = 0;
  for (int i = 0; i < N; ++i) {
    const double r = Evaluate(p, law, log.depth_m[i],
                              damped ? log.depth_rate_m_per_s[i] : 0.0) -
                     log.force_N[i];
    rss += r * r;
  }
  fit.rms_N = std::sqrt(rss / N);
  fit.aic = N * std::log(std::max(rss, 1e-300) / N) + 2.0 * fit.unknowns;
  fit.bic = N * std::log(std::max(rss, 1e-300) / N) +
            fit.unknowns * std::log(double(N));

  // Standard errors: the Gauss–Newton covariance at the optimum (plain squared
  // loss), scaled by the residual variance RSS/(N − p): the residuals are in
  // newtons, not whitened.
  loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);
  std::array<double, 4> se = {NAN, NAN, NAN, NAN};
  {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {
        {p.data(), p.data()}};
    double cov_logk_alpha = 0;
    if (cov.Compute(blocks, &problem)) {
      const int d = static_cast<int>(free.size());
      std::vector<double> C(d * d);
      cov.GetCovarianceBlockInTangentSpace(p.data(), p.data(), C.data());
      const double s2 = rss / std::max(1, N - fit.unknowns);
      for (int a = 0; a < d; ++a)
        se[free[a]] = std::sqrt(std::max(0.0, C[a * d + a] * s2));
      if (law == LawModel::kHuntCrossley) cov_logk_alpha = C[0 * d + 2] * s2;
    }
    const double k = std::exp(p[0]);
    fit.parameters["k"] = {k, k * se[0]};  // SE(log k) is the relative SE of k
    fit.parameters["offset"] = {p[1], se[1]};
    if (law == LawModel::kKelvinVoigt) fit.parameters["c"] = {p[2], se[2]};
    if (law == LawModel::kHuntCrossley) {
      // c = k α: the delta method with ∂c/∂log k = c, ∂c/∂α = k.
      const double c = k * p[2];
      const double var = c * c * se[0] * se[0] + k * k * se[2] * se[2] +
                         2 * c * k * cov_logk_alpha;
      fit.parameters["c"] = {c, std::sqrt(std::max(0.0, var))};
      fit.parameters["n"] = {p[3], se[3]};
    }
  }
  return fit;
}

nlohmann::json RunIdentify(const std::string& log_path,
                           const std::string& model, const std::string& out_dir,
                           bool quiet) {
  namespace fs = std::filesystem;
  const ContactLog log = LoadContactLog(log_path);
  std::vector<LawModel> laws;
  if (model == "linear")
    laws = {LawModel::kLinear};
  else if (model == "kelvin-voigt")
    laws = {LawModel::kKelvinVoigt};
  else if (model == "hunt-crossley")
    laws = {LawModel::kHuntCrossley};
  else
    laws = {LawModel::kLinear, LawModel::kKelvinVoigt, LawModel::kHuntCrossley};
  if (model == "auto" && log.depth_rate_m_per_s.empty())
    laws = {LawModel::kLinear};
  std::vector<LawFit> fits;
  for (LawModel law : laws) {
    if (!quiet)
      std::cerr << "mfstudy identify: fitting " << ToString(law) << " to "
                << log.force_N.size() << " samples\n";
    fits.push_back(FitContactLaw(log, law, IdentifyOptions{}));
    if (!quiet) std::cerr << "  " << fits.back().message << "\n";
  }
  const auto best = std::min_element(
      fits.begin(), fits.end(),
      [](const LawFit& a, const LawFit& b) { return a.bic < b.bic; });
  nlohmann::json out;
  out["source"] = log_path;
  out["model"] = ToString(best->law);
  out["status"] = best->status == LawFit::Status::kConverged ? "converged"
                                                             : "no_convergence";
  for (const auto& [name, vs] : best->parameters)
    out["parameters"][name] = {{"value", vs.first}, {"stderr", vs.second}};
  out["rms_N"] = best->rms_N;
  out["samples"] = best->samples;
  if (model == "auto") {
    for (const LawFit& f : fits)
      out["models"][ToString(f.law)] = {
          {"aic", f.aic}, {"bic", f.bic}, {"rms_N", f.rms_N}};
  }
  // Publish identify.json and the figure atomically.
  const fs::path target = fs::absolute(out_dir).lexically_normal();
  const fs::path tmp = MakeStagingDirectory(target);
  try {
    report::LinePlot plot;
    plot.title = "identify: " + out["model"].get<std::string>() + " fit of " +
                 fs::path(log_path).filename().string();
    plot.x_label = "depth [m]";
    plot.y_label = "normal force [N]";
    report::Series data{"log", {}, {}},
        fitted{"fit (" + out["model"].get<std::string>() + ")", {}, {}};
    const size_t N = log.force_N.size(), stride = std::max<size_t>(1, N / 5000);
    const double k = best->parameters.at("k").first;
    const double c =
        best->parameters.count("c") ? best->parameters.at("c").first : 0.0;
    std::array<double, 4> p = {
        std::log(k), best->parameters.at("offset").first,
        best->law == LawModel::kHuntCrossley ? c / k : c,
        best->parameters.count("n") ? best->parameters.at("n").first : 1.0};
    for (size_t i = 0; i < N; i += stride) {
      data.x.push_back(log.depth_m[i]);
      data.y.push_back(log.force_N[i]);
      fitted.x.push_back(log.depth_m[i]);
      fitted.y.push_back(Evaluate(
          p, best->law, log.depth_m[i],
          log.depth_rate_m_per_s.empty() ? 0.0 : log.depth_rate_m_per_s[i]));
    }
    plot.series = {data, fitted};
    plot.points = {true, false};
    report::WriteLinePlot(plot, tmp.string(), "identify_fit");
    std::ofstream(tmp / "identify.json") << out.dump(2) << "\n";
    PublishDirectory(tmp, target);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  if (!quiet) {
    std::cerr << "mfstudy identify: " << out["model"].get<std::string>()
              << ", k = " << best->parameters.at("k").first << " ± "
              << best->parameters.at("k").second << ", rms " << best->rms_N
              << " N; wrote " << (target / "identify.json").string() << "\n";
  }
  return out;
}

}  // namespace mfstudy::study
