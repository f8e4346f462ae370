#pragma once

// The controllers a run can use, behind one interface: the run loop asks a
// TickController for each tick's command and never which controller it is.
// Adding a controller is a new run/<name>_tick_controller.cc implementing this
// interface plus its case in MakeTickController (docs/architecture.md).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>

#include "control/motion_force_qp.h"
#include "control/rnn_solver.h"
#include "study/config/config.h"

namespace mfstudy::study {

/// What one controller tick produced.
struct TickControl {
  /// The held joint velocity command [rad/s].
  Eigen::VectorXd omega;
  control::SolveStatus status{control::SolveStatus::kMaxIterations};
  std::string message;
  double kkt_residual{};
  int iterations{};
  bool bounds_repaired{false};
  /// JMPI's λ² (0 for the RNN).
  double damping{};
  /// The duals of (20b) and (20c) the command comes with (the network's λ₁,
  /// λ₂; empty for a controller without them): the primal-dual certificate.
  Eigen::VectorXd lambda1, lambda2;
};

class TickController {
 public:
  virtual ~TickController() = default;
  /// The command for this tick's QP, held for tick_s seconds; the controller
  /// carries its own state (the network's neurons) from tick to tick.
  virtual TickControl Step(const control::VelocityQp& qp, double tick_s) = 0;
  /// Whether the command solves the QP (20), so that the exact solver can
  /// certify it and g(ω) ≤ 0 is its claim.
  virtual bool certifiable() const = 0;
  /// The `solver` name in results.json, e.g. "rnn_converged", "jmpi".
  virtual std::string name() const = 0;
};

/// The controller of a run's `controller` block, for an arm of `num_dofs`
/// joints.
std::unique_ptr<TickController> MakeTickController(
    const ControllerConfig& config, int num_dofs);

/// The RNN in one of its modes (rnn_tick_controller.cc).
std::unique_ptr<TickController> MakeRnnTickController(
    const ControllerConfig& config, int num_dofs);

/// The JMPI baseline (jmpi_tick_controller.cc).
std::unique_ptr<TickController> MakeJmpiTickController(
    const ControllerConfig& config);

}  // namespace mfstudy::study
