#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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
/// force, no contact sample, all-zero force.
ContactLog LoadContactLog(const std::string& path);

enum class LawModel { kLinear, kKelvinVoigt, kHuntCrossley };
std::string ToString(LawModel law);

/// Options of a fit (Ceres Solver::Options in spirit: inputs only).
struct IdentifyOptions {
  int max_iterations{100};
  bool verbose{false};  ///< Ceres progress on stderr
};

/// Result of fitting one law (outputs only).
struct LawFit {
  LawModel law{LawModel::kLinear};
  enum class Status {
    kConverged,
    kNoConvergence
  } status{Status::kNoConvergence};
  std::string message;
  std::map<std::string, std::pair<double, double>>
      parameters;  ///< name → (value, stderr)
  double rms_N{}, aic{}, bic{};
  int samples{}, unknowns{};
};

/// Fits F = law(δ, δ̇), δ = depth − offset, F = 0 for δ ≤ 0, with Ceres
/// (automatic derivatives, Huber loss scaled from the data, k > 0 through
/// log k, n ∈ [0.5, 3]), standard errors from ceres::Covariance.
/// @throws std::invalid_argument when the log cannot determine the law
///         (fewer samples than unknowns, no depth rate for a damped law).
LawFit FitContactLaw(const ContactLog& log, LawModel law,
                     const IdentifyOptions& options);

/// `mfstudy identify`: fits one law or (auto) all three and picks the lowest
/// BIC; writes identify.json and identify_fit.png into out_dir atomically.
nlohmann::json RunIdentify(const std::string& log_path,
                           const std::string& model, const std::string& out_dir,
                           bool quiet);

}  // namespace mfstudy::study
