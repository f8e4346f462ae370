#include "control/jmpi_controller.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mfstudy::control {

bool JmpiParams::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(kappa >= 0) || !(kappa <= 1e9))
    return fail("kappa: must be >= 0 and <= 1e9");
  if (!(lambda_max >= 0) || !(lambda_max <= 1e3))
    return fail("lambda_max: must be >= 0 and <= 1e3");
  if (!(sigma_threshold > 0) || !std::isfinite(sigma_threshold))
    return fail("sigma_threshold: must be > 0 and finite");
  return true;
}

JmpiResult CalcJmpiCommand(const VelocityQp& qp, const JmpiParams& params) {
  if (std::string error; !params.IsValid(&error))
    throw std::invalid_argument("JmpiParams: " + error);
  JmpiResult out;
  const int n = qp.num_dofs(), p = qp.num_equalities();
  // σ_min(E) from the eigenvalues of the p × p matrix E Eᵀ (E has full row
  // rank or is near it; p ≤ n): cheaper than an SVD of E, to compile too.
  const Eigen::MatrixXd EEt0 = qp.E * qp.E.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(
      EEt0, Eigen::EigenvaluesOnly);
  out.sigma_min = std::sqrt(std::max(eig.eigenvalues().minCoeff(), 0.0));
  if (out.sigma_min < params.sigma_threshold) {
    const double r = out.sigma_min / params.sigma_threshold;
    out.damping = params.lambda_max * params.lambda_max * (1.0 - r * r);
  }
  const Eigen::MatrixXd EEt =
      EEt0 + out.damping * Eigen::MatrixXd::Identity(p, p);
  // E⁺ = Eᵀ (E Eᵀ + λ² I)⁻¹, solved, not inverted.
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(EEt);
  const Eigen::MatrixXd E_pinv =
      qp.E.transpose() * ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n) - E_pinv * qp.E;
  out.omega = E_pinv * qp.b - params.kappa * N * qp.c;
  return out;
}

}  // namespace mfstudy::control
