// Tests for the run loop's certification (study/run/runner.cc, Certify): the
// primal-dual bound on every tick against CGAL's exact optimum on the same
// tick, and which ticks the exact solver is asked for.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "study/config/config.h"
#include "study/run/runner.h"

namespace mfstudy::study {
namespace {

// The paper's planar fixed point, its first 0.8 s: the approach, then contact.
RunConfig FixedPoint(int exact_every) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  for (const RunConfig& cfg : study.runs) {
    if (cfg.case_name != "planar_fixed_point" || cfg.run_name != "rnn")
      continue;
    RunConfig c = cfg;
    c.duration_s = 0.8;
    c.settle_s = 0.0;
    c.controller.certify_exact_every_ticks = exact_every;
    return c;
  }
  throw std::runtime_error("no planar_fixed_point/rnn in paper.json");
}

// With the exact solve on every tick, every tick has both: the bound (on the
// 2-norm distance) is at least the exact gap (the ∞-norm), and both are
// small.
TEST(CertifiedRunTest, TheBoundHoldsAgainstTheExactOptimumOnEveryTick) {
  const RunOutcome out = SimulateRun(FixedPoint(1));
  ASSERT_EQ(out.status, RunStatus::kOk) << out.message;
  for (const TickRecord& r : out.log.ticks) {
    ASSERT_FALSE(std::isnan(r.rnn_gap)) << "t = " << r.t_s;
    ASSERT_FALSE(std::isnan(r.rnn_gap_bound)) << "t = " << r.t_s;
    EXPECT_LE(r.rnn_gap, r.rnn_gap_bound) << "t = " << r.t_s;
    EXPECT_LT(r.rnn_gap_bound, 1e-7) << "t = " << r.t_s;
  }
  const long ticks = static_cast<long>(out.log.ticks.size());
  ASSERT_TRUE(out.solver.certificate);
  EXPECT_EQ(out.solver.certificate->exact_ticks, ticks);
  EXPECT_EQ(out.solver.certificate->certificate_failed_ticks, 0);
  EXPECT_LE(out.solver.certificate->rnn_gap_max,
            out.solver.certificate->rnn_gap_bound_max);
}

// By default the exact solver sees tick 0 and every 100th (all bounds pass
// here), and the logged commands are those of the run certified every tick.
TEST(CertifiedRunTest, TheExactSolverSeesTheSampleWhereBoundsPass) {
  const RunOutcome sampled = SimulateRun(FixedPoint(100));
  const RunOutcome every = SimulateRun(FixedPoint(1));
  ASSERT_EQ(sampled.status, RunStatus::kOk) << sampled.message;
  const long ticks = static_cast<long>(sampled.log.ticks.size());  // 801
  ASSERT_TRUE(sampled.solver.certificate);
  EXPECT_EQ(sampled.solver.certificate->exact_ticks, (ticks + 99) / 100);
  for (long k = 0; k < ticks; ++k) {
    const TickRecord& r = sampled.log.ticks[k];
    EXPECT_EQ(std::isnan(r.rnn_gap), k % 100 != 0) << "tick " << k;
    EXPECT_EQ(r.omega, every.log.ticks[k].omega) << "tick " << k;
  }
}

}  // namespace
}  // namespace mfstudy::study
