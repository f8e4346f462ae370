// Contact-stiffness identification with Ceres; Ceres types stay in this file.
#include "study/identify/identify.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mfstudy::study {
namespace {

using model::ContactLaw;

// Magnitudes no contact log has: rejected so that the fit (and Ceres'
// covariance) never sees them.
constexpr double kMaxDepth_m = 1.0, kMaxForce_N = 1e7,
                 kMaxDepthRate_m_per_s = 1e3;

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

// The fitted parameters p = [log k, offset, p₂, n] and the law's own (k, c, n):
//   linear        p₂, n unused
//   kelvin_voigt  c = p₂
//   hunt_crossley c = k α with α = p₂
// (α keeps Hunt–Crossley's columns of the Jacobian within a few decades of
// each other; c itself is 10⁶ times k's scale, and the covariance's SVD would
// drop it as a null direction.)
using Params = std::array<double, 4>;
constexpr int kNumParams = 4;

template <typename T>
T LawDamping(ContactLaw law, const T& k, const T& p2) {
  switch (law) {
    case ContactLaw::kLinear:
      return T(0);
    case ContactLaw::kKelvinVoigt:
      return p2;
    case ContactLaw::kHuntCrossley:
      return k * p2;
  }
  return T(0);
}

// Which of p are held fixed for a law (its unused parameters).
bool IsFixed(ContactLaw law, int j) {
  switch (law) {
    case ContactLaw::kLinear:
      return j >= 2;
    case ContactLaw::kKelvinVoigt:
      return j == 3;
    case ContactLaw::kHuntCrossley:
      return false;
  }
  return false;
}

// F = law(δ, δ̇) with δ = depth − offset, through model::CalcLawForce.
struct ContactResidual {
  double depth, rate, force;
  ContactLaw law;
  template <typename T>
  bool operator()(const T* p, T* residual) const {
    const T k = exp(p[0]);
    const T n = law == ContactLaw::kHuntCrossley ? p[3] : T(1);
    residual[0] = model::CalcLawForce(law, k, LawDamping(law, k, p[2]), n,
                                      T(depth) - p[1], T(rate)) -
                  T(force);
    return true;
  }
};

double Evaluate(const Params& p, ContactLaw law, double depth, double rate) {
  double r = 0;
  ContactResidual{depth, rate, 0.0, law}(p.data(), &r);
  return r;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

int NumUnknowns(ContactLaw law) {
  int free = 0;
  for (int j = 0; j < kNumParams; ++j) free += !IsFixed(law, j);
  return free;
}

double RateAt(const ContactLog& log, ContactLaw law, int i) {
  return model::IsDamped(law) ? log.depth_rate_m_per_s[i] : 0.0;
}

// The median of the positive forces: a scale no single outlier moves.
double CalcTypicalForce(const ContactLog& log) {
  std::vector<double> positive;
  for (double f : log.force_N)
    if (f > 0) positive.push_back(f);
  return Median(positive);
}

// The samples in contact: positive depth (the log's depth is the
// penetration of the nominal surface; the fitted offset moves the contact
// point by a little). Found from depth, not force, so that neither an
// outlier nor sensor noise decides it; the robust loss handles both.
std::vector<int> FindContactSamples(const ContactLog& log) {
  std::vector<int> contact;
  for (int i = 0; i < static_cast<int>(log.depth_m.size()); ++i)
    if (log.depth_m[i] > 0) contact.push_back(i);
  return contact;
}

// A stiffness needs a range of depths in contact: too narrow a range (all
// depths equal, all zero) determines nothing, whatever the fit's covariance
// says.
void CheckExcitation(const ContactLog& log, const std::vector<int>& contact) {
  double lo = INFINITY, hi = -INFINITY;
  for (int i : contact) {
    lo = std::min(lo, log.depth_m[i]);
    hi = std::max(hi, log.depth_m[i]);
  }
  if (!(hi - lo >= 1e-7))
    Fail(log.source, "too little excitation to identify a law: over the " +
                         std::to_string(contact.size()) +
                         " contact samples the depth varies by " +
                         std::to_string(hi - lo) + " m (at least 1e-7 m)");
}

// Start: the line through the contact samples (k, offset), c = 0, n = 1.
Params CalcInitialGuess(const ContactLog& log,
                        const std::vector<int>& contact) {
  const double fmax = CalcTypicalForce(log);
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
  return {std::log(std::max(k0, 1e-9)), off0, 0.0, 1.0};
}

// One problem for the three stages; the shared loss is swapped between them.
struct FitProblem {
  explicit FitProblem(ceres::Problem::Options options) : problem(options) {}
  ceres::Problem problem;
  ceres::LossFunctionWrapper loss{nullptr, ceres::TAKE_OWNERSHIP};
};

std::unique_ptr<FitProblem> BuildProblem(const ContactLog& log, ContactLaw law,
                                         Params* p) {
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto fp = std::make_unique<FitProblem>(problem_options);
  for (int i = 0; i < static_cast<int>(log.force_N.size()); ++i) {
    fp->problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ContactResidual, 1, kNumParams>(
            new ContactResidual{log.depth_m[i], RateAt(log, law, i),
                                log.force_N[i], law}),
        &fp->loss, p->data());
  }
  std::vector<int> fixed;
  for (int j = 0; j < kNumParams; ++j)
    if (IsFixed(law, j)) fixed.push_back(j);
  if (!fixed.empty())
    fp->problem.SetManifold(p->data(),
                            new ceres::SubsetManifold(kNumParams, fixed));
  if (law == ContactLaw::kHuntCrossley) {
    fp->problem.SetParameterLowerBound(p->data(), 3,
                                       model::kMinHuntCrossleyExponent);
    fp->problem.SetParameterUpperBound(p->data(), 3,
                                       model::kMaxHuntCrossleyExponent);
  }
  return fp;
}

// Solves with a Huber loss of the given scale; (converged, Ceres' report).
std::pair<bool, std::string> SolveWithHuber(FitProblem* fp, double huber_scale,
                                            int max_iterations, bool verbose) {
  fp->loss.Reset(new ceres::HuberLoss(huber_scale), ceres::TAKE_OWNERSHIP);
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = max_iterations;
  o.logging_type = verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  o.minimizer_progress_to_stdout = verbose;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &fp->problem, &summary);
  return {summary.IsSolutionUsable() &&
              summary.termination_type == ceres::CONVERGENCE,
          summary.BriefReport()};
}

// Huber scale from the data: first 5 % of the median contact force, then
// 1.345 σ̂ with σ̂ the residuals' MAD-based deviation (95 % Gaussian
// efficiency).
std::pair<bool, std::string> SolveTwoStageHuber(
    FitProblem* fp, const ContactLog& log, ContactLaw law,
    const std::vector<int>& contact, const Params& p,
    const IdentifyOptions& options) {
  std::vector<double> fc;
  for (int i : contact) fc.push_back(log.force_N[i]);
  SolveWithHuber(fp, std::max(1e-9, 0.05 * Median(fc)), 20, options.verbose);
  const int N = static_cast<int>(log.force_N.size());
  std::vector<double> abs_res(N);
  for (int i = 0; i < N; ++i)
    abs_res[i] = std::abs(
        Evaluate(p, law, log.depth_m[i], RateAt(log, law, i)) - log.force_N[i]);
  const double sigma = std::max(1e-12, 1.4826 * Median(abs_res));
  return SolveWithHuber(fp, 1.345 * sigma, options.max_iterations,
                        options.verbose);
}

// RMS, AIC and BIC of the fit over every sample; returns the RSS.
double CalcInformationCriteria(const ContactLog& log, const Params& p,
                               LawFit* fit) {
  const int N = static_cast<int>(log.force_N.size());
  double rss = 0;
  for (int i = 0; i < N; ++i) {
    const double r =
        Evaluate(p, fit->law, log.depth_m[i], RateAt(log, fit->law, i)) -
        log.force_N[i];
    rss += r * r;
  }
  fit->rms_N = std::sqrt(rss / N);
  // A fit closer than a billionth of the typical force is as good as exact:
  // below that the RSS is round-off, and comparing it between laws would
  // pick whichever rounds lower.
  const double floor = N * std::pow(1e-9 * CalcTypicalForce(log), 2);
  const double rss_used = std::max({rss, floor, 1e-300});
  fit->aic = N * std::log(rss_used / N) + 2.0 * fit->unknowns;
  fit->bic = N * std::log(rss_used / N) + fit->unknowns * std::log(double(N));
  return rss;
}

constexpr const char* kParamNames[kNumParams] = {"k", "offset", "c", "n"};

// The smallest singular value of the plain residuals' Jacobian at the optimum
// with every column scaled to unit norm (so units do not count), relative to
// the largest, below which the fit is said not to determine its parameters:
// a standard error then says nothing (a direction the data do not move).
constexpr double kMinReciprocalCondition = 1e-6;

// Empty when the log determines every free parameter; otherwise the reason,
// naming the parameter the data determine least.
std::string CheckIdentifiable(FitProblem* fp, ContactLaw law) {
  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = false;
  ceres::CRSMatrix crs;
  fp->problem.Evaluate(eo, nullptr, nullptr, nullptr, &crs);
  std::vector<int> free;
  for (int j = 0; j < kNumParams; ++j)
    if (!IsFixed(law, j)) free.push_back(j);
  const int d = static_cast<int>(free.size());
  if (crs.num_cols != d) return "";  // the manifold's tangent space, as built
  Eigen::MatrixXd JtJ = Eigen::MatrixXd::Zero(d, d);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int a = crs.rows[r]; a < crs.rows[r + 1]; ++a)
      for (int b = crs.rows[r]; b < crs.rows[r + 1]; ++b)
        JtJ(crs.cols[a], crs.cols[b]) += crs.values[a] * crs.values[b];
  Eigen::VectorXd scale(d);
  for (int j = 0; j < d; ++j) {
    if (!(JtJ(j, j) > 0))
      return "the log does not determine " + std::string(kParamNames[free[j]]) +
             " (the fit does not depend on it at any sample)";
    scale[j] = 1 / std::sqrt(JtJ(j, j));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      scale.asDiagonal() * JtJ * scale.asDiagonal());
  const double rcond =
      std::sqrt(std::max(0.0, eig.eigenvalues()[0]) / eig.eigenvalues()[d - 1]);
  if (rcond >= kMinReciprocalCondition) return "";
  int worst = 0;
  eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&worst);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", rcond);
  return "the log does not determine " + std::string(kParamNames[free[worst]]) +
         " apart from the other parameters (reciprocal condition " + buf +
         " of the scaled Jacobian, below " + "1e-6)";
}

// The covariance of the reported parameters (k, offset, c, n) from the
// solver's (log k, offset, c or α, n) by the delta method: k = e^(log k),
// and for Hunt–Crossley c = k α.
Eigen::MatrixXd CalcReportedCovariance(const Params& v, ContactLaw law,
                                       const std::vector<int>& free,
                                       const std::vector<double>& C,
                                       double s2) {
  const int d = static_cast<int>(free.size());
  const double k = std::exp(v[0]);
  Eigen::MatrixXd g = Eigen::MatrixXd::Identity(d, d);
  for (int a = 0; a < d; ++a) {
    if (free[a] == 0) g(a, a) = k;
    if (free[a] == 2 && law == ContactLaw::kHuntCrossley)
      for (int b = 0; b < d; ++b) {
        if (free[b] == 0) g(a, b) = k * v[2];  // ∂c/∂log k = c
        if (free[b] == 2) g(a, b) = k;         // ∂c/∂α = k
      }
  }
  const Eigen::MatrixXd solver =
      Eigen::Map<const Eigen::MatrixXd>(C.data(), d, d) * s2;
  return g * solver * g.transpose();
}

// Standard errors: the Gauss–Newton covariance at the optimum (plain squared
// loss), scaled by the residual variance RSS/(N − p): the residuals are in
// newtons, not whitened. Fills fit->parameters.
void CalcStandardErrors(FitProblem* fp, Params* p, double rss, LawFit* fit) {
  fp->loss.Reset(nullptr, ceres::TAKE_OWNERSHIP);
  Params se = {NAN, NAN, NAN, NAN};
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {
      {p->data(), p->data()}};
  double cov_logk_alpha = 0;
  std::vector<int> free;
  for (int j = 0; j < kNumParams; ++j)
    if (!IsFixed(fit->law, j)) free.push_back(j);
  if (cov.Compute(blocks, &fp->problem)) {
    const int d = static_cast<int>(free.size());
    std::vector<double> C(d * d);
    cov.GetCovarianceBlockInTangentSpace(p->data(), p->data(), C.data());
    const double s2 = rss / std::max(1, fit->samples - fit->unknowns);
    for (int a = 0; a < d; ++a)
      se[free[a]] = std::sqrt(std::max(0.0, C[a * d + a] * s2));
    if (fit->law == ContactLaw::kHuntCrossley)
      cov_logk_alpha = C[0 * d + 2] * s2;
    fit->covariance = CalcReportedCovariance(*p, fit->law, free, C, s2);
    for (int j : free) fit->covariance_names.push_back(kParamNames[j]);
  }
  const Params& v = *p;
  const double k = std::exp(v[0]);
  fit->parameters["k"] = {k, k * se[0]};  // SE(log k) is the relative SE of k
  fit->parameters["offset"] = {v[1], se[1]};
  switch (fit->law) {
    case ContactLaw::kLinear:
      break;
    case ContactLaw::kKelvinVoigt:
      fit->parameters["c"] = {v[2], se[2]};
      break;
    case ContactLaw::kHuntCrossley: {
      // c = k α: the delta method with ∂c/∂log k = c, ∂c/∂α = k.
      const double c = k * v[2];
      const double var = c * c * se[0] * se[0] + k * k * se[2] * se[2] +
                         2 * c * k * cov_logk_alpha;
      fit->parameters["c"] = {c, std::sqrt(std::max(0.0, var))};
      fit->parameters["n"] = {v[3], se[3]};
      break;
    }
  }
}

}  // namespace

ContactLog LoadContactLog(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    Fail(path, "is a folder, not a log file");
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open log file");
  return ParseContactLog(in, path);
}

ContactLog ParseContactLog(std::istream& in, const std::string& path) {
  std::string line;
  if (!std::getline(in, line))
    Fail(path, "empty file (a header row is required)");
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 BOM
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
    if (std::abs(log.depth_m.back()) > kMaxDepth_m)
      Fail(path + ": row " + std::to_string(row),
           "depth beyond ±1 m is not a contact depth");
    const double f = number(cells, c_force, "force");
    if (std::abs(f) > kMaxForce_N)
      Fail(path + ": row " + std::to_string(row),
           "force beyond ±1e7 N is not a contact force");
    log.force_N.push_back(f);
    if (c_rate >= 0) {
      log.depth_rate_m_per_s.push_back(number(cells, c_rate, "depth_rate"));
      if (std::abs(log.depth_rate_m_per_s.back()) > kMaxDepthRate_m_per_s)
        Fail(path + ": row " + std::to_string(row),
             "depth_rate beyond ±1e3 m/s is not a contact's");
    }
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

LawFit FitContactLaw(const ContactLog& log, ContactLaw law,
                     const IdentifyOptions& options) {
  LawFit fit;
  fit.law = law;
  fit.samples = static_cast<int>(log.force_N.size());
  fit.unknowns = NumUnknowns(law);
  const std::string name(model::ToString(law));
  if (log.force_N.empty() || log.depth_m.size() != log.force_N.size())
    Fail(log.source, "no samples (or depth and force of different lengths)");
  if (model::IsDamped(law) &&
      log.depth_rate_m_per_s.size() != log.force_N.size())
    Fail(log.source,
         name + " needs a \"depth_rate\" column (or \"t\" to derive it)");
  // Contact samples determine the fit; fewer than the unknowns cannot.
  const std::vector<int> contact = FindContactSamples(log);
  if (static_cast<int>(contact.size()) < fit.unknowns + 1)
    Fail(log.source, std::to_string(contact.size()) + " contact samples for " +
                         std::to_string(fit.unknowns) + " unknowns of " + name +
                         ": need more samples in contact (depth > 0) than "
                         "unknowns");
  fit.contact_samples = static_cast<int>(contact.size());
  CheckExcitation(log, contact);
  Params p = CalcInitialGuess(log, contact);
  const std::unique_ptr<FitProblem> problem = BuildProblem(log, law, &p);
  const auto [ok, report] =
      SolveTwoStageHuber(problem.get(), log, law, contact, p, options);
  fit.status = ok ? LawFit::Status::kConverged : LawFit::Status::kNoConvergence;
  fit.message = report;
  const double rss = CalcInformationCriteria(log, p, &fit);
  CalcStandardErrors(problem.get(), &p, rss, &fit);
  const std::string unidentifiable = CheckIdentifiable(problem.get(), law);
  if (!unidentifiable.empty()) {
    fit.status = LawFit::Status::kUnidentifiable;
    fit.message = unidentifiable;
    for (auto& parameter : fit.parameters) parameter.second.second = NAN;
  }
  return fit;
}

const LawFit& ChooseContactLaw(const std::vector<LawFit>& fits) {
  if (fits.empty()) throw std::invalid_argument("no fits to choose from");
  auto usable = [](const LawFit& f) {
    return f.status == LawFit::Status::kConverged;
  };
  const LawFit* choice = nullptr;
  for (const LawFit& f : fits) {
    if (!usable(f)) continue;
    if (!choice || f.bic < choice->bic - kBicMargin) choice = &f;
  }
  return choice ? *choice : fits.front();
}

const char* ToString(LawFit::Status status) {
  switch (status) {
    case LawFit::Status::kNotSolved:
      return "not_solved";
    case LawFit::Status::kConverged:
      return "converged";
    case LawFit::Status::kNoConvergence:
      return "no_convergence";
    case LawFit::Status::kUnidentifiable:
      return "unidentifiable";
  }
  return "?";
}

double CalcFittedForce(const LawFit& fit, double depth, double rate) {
  auto value = [&](const char* name, double fallback) {
    const auto it = fit.parameters.find(name);
    return it == fit.parameters.end() ? fallback : it->second.first;
  };
  const double k = value("k", 0.0);
  return model::CalcLawForce(fit.law, k, value("c", 0.0), value("n", 1.0),
                             depth - value("offset", 0.0), rate);
}

}  // namespace mfstudy::study
