#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mfstudy::study {

/// Everything logged at one control tick (one CSV row).
struct TickRecord {
  double t_s{};
  Eigen::VectorXd q, w,
      dq;  ///< [rad], commanded ω [rad/s], plant speeds [rad/s]
  Eigen::Vector3d p_W, f_W;  ///< tool point [m], contact force on the tool [N]
  double depth_m{};
  double force_N{};  ///< normal force magnitude nᵀ f (identify's `force`)
  double force_desired_N{};  ///< −nᵀ F_d, the desired normal force
  double depth_rate_m_per_s{};
  Eigen::VectorXd tau,
      motor;  ///< contact torque Jᵀ F [N m], motor torques [N m]
  double position_error_m{};      ///< ‖S_tᵀ Σ̄_f S_t (f(θ) − x_d)‖
  double force_error_N{};         ///< ‖F − F_d‖
  double normal_force_error_N{};  ///< |nᵀF − nᵀF_d|, n the normal at the tool
  double tau_norm_Nm{};           ///< ‖Jᵀ F‖
  double orientation_error_rad{};  ///< angle of the tool axis from z_d (0
                                   ///< without the task)
  std::string solver_status;
  double kkt_residual{};
  int iterations{};
  double rnn_gap{};  ///< ‖ω − ω_exact‖∞ against CGAL's exact optimum (NaN if
                     ///< not certified)
  double g_max{};    ///< max g(ω) of (18) at the command
  double damping{};  ///< JMPI's λ² (0 for the RNN)
};

struct RunLog {
  int num_dofs{};
  std::vector<TickRecord> ticks;
};

/// Writes one header row and one row per tick; columns are documented in
/// docs/outputs.md.
void WriteRunCsv(const RunLog& log, const std::string& path);

}  // namespace mfstudy::study
