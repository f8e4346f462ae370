#pragma once

// A run's log made by hand for the report's tests: the arm at rest.

#include <Eigen/Core>

#include "model/kinematics.h"
#include "study/config/config.h"
#include "study/run/runner.h"

namespace mfstudy::testing {

/// A log of `ticks` records of the arm at rest at q0, one control period
/// apart, `f_W` on the tool.
inline study::RunOutcome StillLog(
    const study::RunConfig& cfg, int ticks,
    const Eigen::Vector3d& f_W = Eigen::Vector3d::Zero()) {
  const int n = cfg.robot_model().num_dofs();
  study::RunOutcome out;
  out.log.num_dofs = n;
  for (int k = 0; k < ticks; ++k) {
    study::TickRecord r;
    r.t_s = k / cfg.control_rate_hz;
    r.q = cfg.q0;
    r.omega = r.dq = r.tau = r.motor = Eigen::VectorXd::Zero(n);
    r.p_W = model::CalcChainPose(cfg.robot_model(), cfg.q0).X_WT.translation();
    r.f_W = f_W;
    out.log.ticks.push_back(r);
  }
  return out;
}

}  // namespace mfstudy::testing
