#pragma once

#include <Eigen/Dense>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "model/contact_law.h"

namespace mfstudy::study {

/// A contact log: normal force magnitude against depth, optionally with the
/// depth rate and time.
struct ContactLog {
  std::vector<double> depth_m, force_N, depth_rate_m_per_s, t_s;
  std::string source;
};

/// Reads a CSV with a header; uses the columns `depth`, `force` and, if
/// present, `depth_rate` and `t` (other columns are ignored, so run logs of
/// `mfstudy run` qualify). @throws std::invalid_argument naming the file, the
/// column or row, and the rule: missing columns, non-numbers or NaN, negative
/// force, no contact sample, all-zero force (a bad input: exit code 2).
ContactLog LoadContactLog(const std::string& path);

/// The same from a stream; `source` names it in messages.
ContactLog ParseContactLog(std::istream& in, const std::string& source);

/// Options of a fit (Ceres Solver::Options in spirit: inputs only).
struct IdentifyOptions {
  int max_iterations{100};
  bool verbose{false};  ///< Ceres progress on stderr
};

/// Result of fitting one law (outputs only).
struct LawFit {
  /// kUnidentifiable: the log does not determine the law's parameters (see
  /// `message`); the values are Ceres' answer, the standard errors NaN.
  enum class Status { kNotSolved, kConverged, kNoConvergence, kUnidentifiable };
  model::ContactLaw law{model::ContactLaw::kLinear};
  Status status{Status::kNotSolved};
  std::string message{"FitContactLaw was not called"};
  /// name → (value, standard error): k, offset, and c, n where the law has them.
  std::map<std::string, std::pair<double, double>> parameters;
  /// The covariance of the parameters named in `covariance_names` (in that
  /// order, the fit's free parameters), from which the standard errors
  /// are: empty where Ceres could not compute it.
  std::vector<std::string> covariance_names;
  Eigen::MatrixXd covariance;
  double rms_N{}, aic{}, bic{};
  /// Rows of the log, rows in contact (depth > 0), free parameters.
  int samples{}, contact_samples{}, unknowns{};
};

/// How much lower a more complex law's BIC must be to be chosen over a
/// simpler one ("very strong" evidence on Kass and Raftery's scale).
inline constexpr double kBicMargin = 10.0;

/// `auto`: of `fits`, ordered from the simplest law up, the simplest
/// converged fit unless a more complex converged one lowers the BIC of the
/// choice so far by more than kBicMargin; the first fit if none converged.
const LawFit& ChooseContactLaw(const std::vector<LawFit>& fits);

/// `not_solved`, `converged`, `no_convergence`, `unidentifiable`.
const char* ToString(LawFit::Status status);

/// Fits F = law(δ, δ̇), δ = depth − offset, F = 0 for δ ≤ 0, with Ceres
/// (automatic derivatives, Huber loss scaled from the data, k > 0 through
/// log k, n ∈ [0.5, 3]), standard errors from ceres::Covariance.
/// @throws std::invalid_argument when the log cannot determine the law
///         (fewer samples than unknowns, no depth rate for a damped law).
LawFit FitContactLaw(const ContactLog& log, model::ContactLaw law,
                     const IdentifyOptions& options);

/// The fitted law's force at depth δ [m] and rate δ̇ [m/s] (0 where the log
/// has no rate), with the fit's parameter values.
double CalcFittedForce(const LawFit& fit, double depth_m,
                       double depth_rate_m_per_s);

}  // namespace mfstudy::study
