// Tests for the RNN's `continuous` and `sampled` modes in closed loop
// (study/run/runner.h) on the paper's planar fixed point.
#include <gtest/gtest.h>

#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "tests/study/run/log_replay.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

RunConfig FixedPointRun(const std::string& mode) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  RunConfig cfg = testing::FindRun(study, "planar_fixed_point", "rnn");
  cfg.controller.mode =
      mode == "continuous" ? RnnMode::kContinuous : RnnMode::kSampled;
  cfg.controller.certify = false;
  return cfg;
}

// The network's flow is integrated exactly between active-set switches, so
// halving the substep may only move switch times (located to 1e-12 T): the
// logged trajectory must agree far below 1e-6 rad.
TEST(RnnModesTest, ContinuousModeIsIndependentOfTheSubstep) {
  RunConfig a = FixedPointRun("continuous");
  a.controller.max_substep_s = 1.0 / a.control_rate_hz;
  RunConfig b = a;
  b.controller.max_substep_s = 0.5 / a.control_rate_hz;
  const RunOutcome ra = SimulateRun(a), rb = SimulateRun(b);
  ASSERT_EQ(ra.log.ticks.size(), rb.log.ticks.size());
  double dq = 0, dw = 0;
  for (size_t k = 0; k < ra.log.ticks.size(); ++k) {
    dq = std::max(
        dq, (ra.log.ticks[k].q - rb.log.ticks[k].q).lpNorm<Eigen::Infinity>());
    dw = std::max(dw, (ra.log.ticks[k].omega - rb.log.ticks[k].omega)
                          .lpNorm<Eigen::Infinity>());
  }
  RecordProperty("max_q_difference_rad", std::to_string(dq));
  RecordProperty("wall_s", std::to_string(ra.wall_s));
  EXPECT_LT(dq, 1e-6);
  EXPECT_LT(dw, 1e-6);
}

TEST(RnnModesTest, ContinuousAndSampledModesTrackAndPress) {
  for (const char* mode : {"continuous", "sampled"}) {
    const RunConfig cfg = FixedPointRun(mode);
    const RunOutcome out = SimulateRun(cfg);
    ASSERT_EQ(out.status, RunStatus::kOk) << mode << ": " << out.message;
    const RunMetrics m = CalcRunMetrics(cfg, out);
    EXPECT_LT(m.settled.force_N, 0.05) << mode;
    EXPECT_LT(m.settled.position_m, 1e-4) << mode;
    EXPECT_EQ(m.violations.joint_position, 0) << mode;
    EXPECT_EQ(m.violations.joint_velocity, 0) << mode;
    EXPECT_EQ(out.solver.command_outside_bounds_ticks, 0) << mode;
    EXPECT_LE(out.solver.g_max.value(), 1e-9) << mode;
    // `converged` only at the equilibrium; the network read mid-flow is
    // `sampled` (it was logged `converged` at residuals up to 2.7).
    long sampled = 0;
    for (const TickRecord& r : out.log.ticks) {
      if (r.solver_status == control::SolveStatus::kConverged) {
        EXPECT_LE(r.kkt_residual, cfg.controller.rnn.kkt_tolerance)
            << mode << " at t = " << r.t_s;
      }
      sampled += r.solver_status == control::SolveStatus::kSampled;
    }
    EXPECT_GT(sampled, 0) << mode;
  }
}

}  // namespace
}  // namespace mfstudy::study
