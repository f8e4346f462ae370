#pragma once

// The Jacobian-matrix-pseudo-inverse (JMPI) baseline of Sec. V-D, as
// reconstructed in docs/controller.md:
//
//   ω = E⁺ b − κ (I − E⁺ E) Hᵀ Jᵀ F_d
//
// with E ω = b the task rows of (20b) and E⁺ the damped least-squares inverse
//   E⁺ = Eᵀ (E Eᵀ + λ² I)⁻¹,   λ² = λ_max² (1 − (σ_min/σ₀)²) if σ_min < σ₀, else 0,
// σ_min the smallest singular value of E (Maciejewski–Klein damping). It has no
// inequality handling: joint, speed and torque limits are not enforced; the
// study counts their violations.

#include <Eigen/Core>
#include <string>

#include "control/motion_force_qp.h"

namespace mfstudy::control {

struct JmpiParams {
  double kappa{1.0};        ///< null-space gain κ [rad²/((N m)² s)]
  double lambda_max{0.01};  ///< largest damping λ_max [m/rad]
  /// σ₀: damping starts below this σ_min [m/rad].
  double sigma_threshold{0.02};

  /// Ceres-style check, used by the study reader and by CalcJmpiCommand.
  bool IsValid(std::string* error) const;
};

struct JmpiResult {
  Eigen::VectorXd omega;  ///< n [rad/s]
  double damping{0.0};    ///< λ² used this tick
  /// Smallest singular value of E, from the eigenvalues of E Eᵀ (so to about
  /// 1e-8 ‖E‖ near a singularity; the damping needs it to σ₀ = 0.02).
  double sigma_min{0.0};
};

/// One JMPI command from the tick's QP data (uses E, b and c = Hᵀ Jᵀ F_d).
/// @throws std::invalid_argument for invalid params.
JmpiResult CalcJmpiCommand(const VelocityQp& qp, const JmpiParams& params);

}  // namespace mfstudy::control
