#pragma once

// The literal transcription of the network (23) that the solver's tests and
// benchmarks measure the solver against: one explicit-Euler step.

#include "control/rnn_solver.h"

namespace mfstudy::control {

/// One explicit-Euler step of (23) with step Δt.
inline RnnState StepRnnExplicit(const VelocityQp& qp, const RnnState& xi,
                                double eps, double dt) {
  const RnnState d = CalcRnnDerivative(qp, xi, eps);
  return {xi.omega + dt * d.omega, xi.lambda1 + dt * d.lambda1,
          xi.lambda2 + dt * d.lambda2};
}

}  // namespace mfstudy::control
