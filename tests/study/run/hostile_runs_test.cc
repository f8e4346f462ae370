// Tests for runs that go wrong (study/run/runner.h): each fails that run only,
// with the reason, and nothing crashes.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "tests/study/run/log_replay.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

RunConfig FixedPoint() {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  RunConfig cfg = testing::FindRun(study, "planar_fixed_point", "rnn");
  cfg.duration_s = 0.05;
  cfg.settle_s = 0.01;
  return cfg;
}

// Gains of 1e308 would overflow the QP (and trap the exact solver): the
// reader refuses them, and a run given them anyway fails, naming the rule.
TEST(HostileRunsTest, OverflowingGainsFailTheRunNotTheProgram) {
  RunConfig cfg = FixedPoint();
  ASSERT_TRUE(cfg.controller.certify);
  cfg.gains.k = 1e308;
  const RunOutcome out = SimulateRun(cfg);
  EXPECT_EQ(out.status, RunStatus::kFailed);
  EXPECT_NE(out.message.find("k: must be > 0 and <= 1e6"), std::string::npos)
      << out.message;
}

// A log that would not fit in memory fails before it is reserved, naming
// the keys that size it.
TEST(HostileRunsTest, ALogTooLargeFailsTheRunBeforeAllocating) {
  RunConfig cfg = FixedPoint();
  cfg.duration_s = 3e4;  // 3e7 ticks at 1 kHz: about 15 GB of log
  const RunOutcome out = SimulateRun(cfg);
  EXPECT_EQ(out.status, RunStatus::kFailed);
  EXPECT_NE(out.message.find("duration_s * control_rate_hz"), std::string::npos)
      << out.message;
  EXPECT_TRUE(out.log.ticks.empty());
}

// A mesh of triangles 1e200 m across (the reader refuses it; given to the
// run directly) made CGAL's exact fallback trap in GMP (SIGFPE) at the
// plant's first contact query: now the run fails at its start, naming the
// rule, and the program goes on.
TEST(HostileRunsTest, AnOverflowingMeshFailsTheRunNotTheProgram) {
  RunConfig cfg = FixedPoint();
  auto mesh = std::make_shared<surfaces::TriangleMesh>();
  const double big = 1e200;
  mesh->vertices = {
      {-big, 0, -big}, {big, 0, -big}, {big, 0, big}, {-big, 0, big}};
  mesh->faces = {{0, 2, 1}, {0, 3, 2}};
  cfg.surface.type = SurfaceType::kMesh;
  cfg.surface.mesh_path = "huge.off";
  cfg.surface.mesh = mesh;
  const RunOutcome out = SimulateRun(cfg);
  EXPECT_EQ(out.status, RunStatus::kFailed);
  EXPECT_NE(out.message.find("beyond 1e3 m"), std::string::npos) << out.message;
}

// The metrics a paper block may name are the scalar metrics a run has, each
// read by GetScalarMetric as results.json writes it.
TEST(HostileRunsTest, PaperMetricNamesAreTheRunsScalarMetrics) {
  RunConfig cfg = FixedPoint();
  cfg.orientation.enabled = true;  // its metric exists only with the task
  const RunMetrics metrics = CalcRunMetrics(cfg, SimulateRun(cfg));
  const nlohmann::json m = ToJson(metrics);
  std::set<std::string> scalars;
  for (const auto& item : m.items())
    if (item.value().is_number() || item.value().is_null())
      scalars.insert(item.key());
  std::set<std::string> names;
  for (const auto& [metric, name] : kScalarMetrics) {
    names.insert(std::string(name));
    const std::optional<double> v = GetScalarMetric(metrics, metric);
    const nlohmann::json& written = m.at(std::string(name));
    if (v)
      EXPECT_EQ(written.get<double>(), *v) << name;
    else
      EXPECT_TRUE(written.is_null()) << name;
  }
  EXPECT_EQ(scalars, names);
}

}  // namespace
}  // namespace mfstudy::study
