#include <stdexcept>

#include "control/rnn_solver.h"
#include "study/run/tick_controller.h"

namespace mfstudy::study {
namespace {

// The network's state, carried over; sized by the first tick's QP (the
// solvers resize a state that does not fit).
class RnnTickController : public TickController {
 public:
  RnnTickController(const ControllerConfig& c, int num_dofs)
      : config_(c), state_(control::RnnState::Zero(num_dofs, 0)) {}
  bool certifiable() const override { return true; }
  std::string name() const override {
    return "rnn_" + std::string(ToString(config_.mode));
  }

 protected:
  // The command and its duals from the network's state.
  TickControl Finish(const control::RnnSummary& summary) const {
    TickControl out;
    out.omega = state_.omega;
    out.status = summary.status;
    out.message = summary.message;
    out.kkt_residual = summary.kkt_residual;
    out.iterations = summary.iterations;
    out.bounds_repaired = summary.bounds_repaired;
    out.lambda1 = state_.lambda1;
    out.lambda2 = state_.lambda2;
    return out;
  }
  // `converged` only at the equilibrium: a network read mid-flow whose
  // steps all went as they should is `sampled`.
  void LabelMidFlow(double kkt_residual, control::SolveStatus* status) const {
    if (*status == control::SolveStatus::kConverged &&
        !(kkt_residual <= config_.rnn.kkt_tolerance))
      *status = control::SolveStatus::kSampled;
  }
  // The network starts at the first tick's equilibrium, as if it had been
  // running before the controller engaged: a run measures tracking, not the
  // network's start from rest.
  void StartAtEquilibrium(const control::VelocityQp& qp) {
    if (started_) return;
    control::RnnSummary ignored;
    control::SolveRnnEquilibrium(qp, config_.rnn, &workspace_, &state_,
                                 &ignored);
    started_ = true;
  }
  const ControllerConfig config_;
  control::RnnState state_;
  control::RnnWorkspace workspace_;
  bool started_{false};
};

// `converged`: the network's equilibrium, warm-started from the last tick.
class ConvergedRnn final : public RnnTickController {
 public:
  using RnnTickController::RnnTickController;
  TickControl Step(const control::VelocityQp& qp, double) override {
    control::RnnSummary summary;
    control::SolveRnnEquilibrium(qp, config_.rnn, &workspace_, &state_,
                                 &summary);
    return Finish(summary);
  }
};

// `sampled`: implicit network updates of Δt = tick/updates (μ = ε/Δt), the
// state carried over; the command is the network's ω after the last update.
class SampledRnn final : public RnnTickController {
 public:
  using RnnTickController::RnnTickController;
  TickControl Step(const control::VelocityQp& qp, double tick_s) override {
    StartAtEquilibrium(qp);
    control::RnnSummary total, step;
    const double mu = config_.eps_s / (tick_s / config_.updates_per_tick);
    for (int u = 0; u < config_.updates_per_tick; ++u) {
      control::StepRnnImplicit(qp, mu, config_.rnn, &workspace_, &state_,
                               &step);
      total.iterations += step.iterations;
      total.bounds_repaired |= step.bounds_repaired;
      total.status = step.status;
      total.message = step.message;
      total.kkt_residual = step.kkt_residual;
      if (step.status != control::SolveStatus::kConverged) break;
    }
    LabelMidFlow(total.kkt_residual, &total.status);
    return Finish(total);
  }
};

// `continuous`: the network's ODE integrated exactly over the tick; the held
// command is the tick's mean ω, which moves the joints by ∫ω dt.
class ContinuousRnn final : public RnnTickController {
 public:
  using RnnTickController::RnnTickController;
  TickControl Step(const control::VelocityQp& qp, double tick_s) override {
    StartAtEquilibrium(qp);
    const double substep =
        config_.max_substep_s > 0 ? config_.max_substep_s : tick_s;
    const control::RnnFlow flow = control::IntegrateRnnExactly(
        qp, state_, config_.eps_s, tick_s, substep);
    state_ = flow.state;
    TickControl out;
    out.omega = flow.omega_mean;
    out.status = flow.status;
    out.iterations = flow.region_changes;
    out.kkt_residual = control::CalcKktResidual(qp, flow.state);
    out.lambda1 = flow.state.lambda1;
    out.lambda2 = flow.state.lambda2;
    LabelMidFlow(out.kkt_residual, &out.status);
    return out;
  }
};

}  // namespace

std::unique_ptr<TickController> MakeRnnTickController(const ControllerConfig& c,
                                                      int num_dofs) {
  switch (c.mode) {
    case RnnMode::kConverged:
      return std::make_unique<ConvergedRnn>(c, num_dofs);
    case RnnMode::kSampled:
      return std::make_unique<SampledRnn>(c, num_dofs);
    case RnnMode::kContinuous:
      return std::make_unique<ContinuousRnn>(c, num_dofs);
  }
  throw std::invalid_argument("unknown RNN mode");
}

}  // namespace mfstudy::study
