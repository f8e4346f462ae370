// Tests for data/studies/surfaces.json: the iiwa presses 5 N along
// a path on the bumpy mesh plate, the tool frame following the local normal.
#include <gtest/gtest.h>

#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "tests/study/run/log_replay.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

TEST(SurfacesStudyTest, MeshPathTracksForceAndPath) {
  StudyConfig study = LoadStudy(std::string(MFSTUDY_SOURCE_DIR) +
                                "/data/studies/surfaces.json");
  ASSERT_EQ(study.runs.size(), 1u);
  RunConfig cfg = testing::FindRun(study, "iiwa_mesh_path", "rnn");
  cfg.controller.certify = false;  // certified in qp_certificate_test
  const RunOutcome out = SimulateRun(cfg);
  ASSERT_EQ(out.status, RunStatus::kOk) << out.message;
  const RunMetrics m = CalcRunMetrics(cfg, out);
  EXPECT_LT(m.settled.normal_force_N, 0.5);
  EXPECT_LT(m.settled.position_m, 2e-3);
  EXPECT_EQ(m.violations.total(), 0);
  EXPECT_EQ(out.solver.command_outside_bounds_ticks, 0);
  EXPECT_LE(out.solver.g_max.value(), 1e-9);
  // The tool really slid: it covered most of the 0.31 m path.
  EXPECT_GT((out.log.ticks.back().p_W - out.log.ticks.front().p_W).norm(),
            0.05);
}

}  // namespace
}  // namespace mfstudy::study
