// Tests for data/studies/paper.json as a whole: every case's
// comparison the paper makes, and the controller invariants in every run.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "report/osmesa_renderer.h"
#include "study/case_report/case_frames.h"
#include "study/case_report/paper_comparison.h"
#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "tests/study/run/log_replay.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

struct PaperRun {
  RunConfig config;
  RunOutcome outcome;
  RunMetrics metrics;
  std::vector<LimitEvent> events;
};

class PaperStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    StudyConfig study =
        LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
    std::vector<PaperRun> results(study.runs.size());
    for (size_t i = 0; i < study.runs.size(); ++i) {
      results[i].config = study.runs[i];
      results[i].config.controller.certify =
          false;  // certified in qp_certificate_test
    }
    auto work = [&](size_t first) {
      for (size_t i = first; i < results.size(); i += 2) {
        results[i].outcome = SimulateRun(results[i].config);
        results[i].metrics =
            CalcRunMetrics(results[i].config, results[i].outcome);
        results[i].events =
            CalcLimitEvents(results[i].config, results[i].outcome);
      }
    };
    std::thread other(work, 1);
    work(0);
    other.join();
    for (PaperRun& r : results)
      runs_[r.config.case_name + "/" + r.config.run_name] = std::move(r);
  }
  static const PaperRun& Get(const std::string& key) { return runs_.at(key); }
  static double M(const std::string& key, const std::string& metric) {
    return GetScalarMetric(Get(key).metrics, ParseScalarMetric(metric).value())
        .value();
  }
  static bool Exceeds(const std::string& key) {
    for (const LimitEvent& e : Get(key).events)
      if (e.kind == LimitEventKind::kExceeded &&
          (e.bound == JointBound::kQMin || e.bound == JointBound::kQMax))
        return true;
    return false;
  }
  static inline std::map<std::string, PaperRun> runs_;
};

// A cell: yes/no, text, or a number printed with `format` after scaling.
std::string FormatCell(const nlohmann::json& v, const char* format,
                       double scale = 1.0) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_string()) return v.get<std::string>();
  char buf[32];
  std::snprintf(buf, sizeof buf, format, scale * v.get<double>());
  return buf;
}

// A status figure's status with its reasons, as the page shows it.
std::string WithReasons(const nlohmann::json& row, const char* value,
                        const char* reasons) {
  std::string text = FormatCell(row[value], "%.4g"), kinds;
  for (const nlohmann::json& k : row.value(reasons, nlohmann::json::array()))
    kinds += (kinds.empty() ? "" : ", ") + k.get<std::string>();
  return kinds.empty() ? text : text + " (" + kinds + ")";
}

// A case's comparison as docs/paper_cases.md shows it.
std::string RenderComparison(const nlohmann::json& rows) {
  std::string out =
      "| figure | paper | ours | deviation | band | verdict | in the paper |\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const nlohmann::json& r : rows) {
    out += "| " + r["figure"].get<std::string>() + " | " +
           WithReasons(r, "paper", "paper_reasons") + " | " +
           WithReasons(r, "ours", "ours_reasons") + " | " +
           FormatCell(r["deviation"], "%+.1f %%", 100) + " | " +
           FormatCell(r["band"], "±%.0f %%", 100) + " | " +
           r["verdict"].get<std::string>() + " | " +
           r["source"].get<std::string>() + " |\n";
  }
  return out;
}

// The numbers docs/paper_cases.md quotes are the runs': each case's table
// between `<!-- results: CASE -->` and `<!-- end results -->` must be what the
// paper block gives on these runs (the failure prints the table to paste).
TEST_F(PaperStudyTest, DocumentedTablesAreTheResults) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  std::map<std::string, CaseResults> case_runs;
  std::map<std::string, const PaperSpec*> specs;
  for (const RunConfig& cfg : study.runs) {
    const PaperRun& r = Get(cfg.case_name + "/" + cfg.run_name);
    RunResult& result = case_runs[cfg.case_name][cfg.run_name];
    result = r.outcome;
    result.metrics = r.metrics;
    result.limit_events = r.events;
    specs[cfg.case_name] = &cfg.paper;
  }
  for (const auto& [name, spec] : specs) {
    if (spec->empty()) continue;
    const std::string expected =
        RenderComparison(ToJson(ComparePaper(*spec, case_runs[name])));
    testing::ExpectDocumentedTable("docs/paper_cases.md", name, expected);
  }
}

TEST_F(PaperStudyTest, EveryRnnRunKeepsItsCommandFeasible) {
  for (const auto& [key, r] : runs_) {
    if (r.config.controller.variant == Variant::kJmpi) continue;
    EXPECT_NE(r.outcome.status, RunStatus::kFailed)
        << key << ": " << r.outcome.message;
    EXPECT_EQ(r.outcome.solver.command_outside_bounds_ticks, 0) << key;
    EXPECT_LE(r.outcome.solver.g_max.value(), 1e-9) << key;
    EXPECT_EQ(r.metrics.violations.total(), 0) << key;
  }
}

// `converged` means at the equilibrium: no tick so labelled has a KKT
// residual above its tolerance, whatever the mode.
TEST_F(PaperStudyTest, EveryConvergedTickIsAtItsEquilibrium) {
  for (const auto& [key, r] : runs_) {
    if (r.config.controller.variant == Variant::kJmpi) continue;
    for (const TickRecord& t : r.outcome.log.ticks) {
      if (t.solver_status != control::SolveStatus::kConverged) continue;
      ASSERT_LE(t.kkt_residual, r.config.controller.rnn.kkt_tolerance)
          << key << " at t = " << t.t_s;
    }
  }
}

TEST_F(PaperStudyTest, FixedPointReduction) {
  const double opt = M("planar_fixed_point/rnn", "steady_tau_norm_Nm");
  const double no = M("planar_fixed_point/rnn_noopt", "steady_tau_norm_Nm");
  EXPECT_GE((no - opt) / no, 0.12);  // paper 16 %
}

TEST_F(PaperStudyTest, LineReductionWithErrorsAlike) {
  // planar_line_fd10 matches the paper's contact timing (first contact 0.58 s).
  const double opt = M("planar_line_fd10/rnn", "J_tau_Nms");
  const double no = M("planar_line_fd10/rnn_noopt", "J_tau_Nms");
  EXPECT_GE((no - opt) / no, 0.12);  // paper 16.2 %
  for (const char* c : {"planar_line", "planar_line_fd10"}) {
    for (const char* run : {"rnn", "rnn_noopt"}) {
      const std::string key = std::string(c) + "/" + run;
      EXPECT_LT(M(key, "max_position_error_m"), 1e-4) << key;
      EXPECT_LT(M(key, "max_force_error_N"), 0.01) << key;
    }
  }
  EXPECT_NEAR(M("planar_line_fd10/rnn", "first_contact_s"), 0.5, 0.1);
}

TEST_F(PaperStudyTest, ArcJmpiLeavesTheBoundsTheRnnKeeps) {
  bool joint3_below = false;
  for (const LimitEvent& e : Get("planar_arc/jmpi").events)
    joint3_below |= e.joint == 3 && e.bound == JointBound::kQMin &&
                    e.kind == LimitEventKind::kExceeded && e.t_start_s > 10.0;
  EXPECT_TRUE(
      joint3_below);  // paper: joint 3 below its lower bound for t > 10 s
  EXPECT_FALSE(Exceeds("planar_arc/rnn"));
  for (const char* run : {"planar_arc/rnn", "planar_arc/jmpi"}) {
    EXPECT_LT(M(run, "max_position_error_m"), 1e-3) << run;
    EXPECT_LT(M(run, "max_force_error_N"), 0.5) << run;
  }
  // The arc case: the RNN's normal force within 0.1 N, position within
  // 1 mm.
  EXPECT_LT(M("planar_arc/rnn", "max_normal_force_error_N"), 0.1);
  EXPECT_LT(M("planar_arc/rnn", "max_position_error_m"), 1e-3);
}

TEST_F(PaperStudyTest, IiwaSetPoint) {
  const double opt = M("iiwa_set_point/rnn", "mean_tau_norm_Nm");
  const double no = M("iiwa_set_point/rnn_noopt", "mean_tau_norm_Nm");
  EXPECT_GE((no - opt) / no, 0.08);  // paper 12.5 %
  EXPECT_LT(M("iiwa_set_point/rnn", "max_position_error_m"), 1e-3);
  EXPECT_LT(M("iiwa_set_point/rnn", "max_orientation_error_rad"), 2e-3);
  EXPECT_LT(M("iiwa_set_point/rnn", "max_force_error_N"), 1.0);
}

TEST_F(PaperStudyTest, IiwaCircle) {
  const double opt = M("iiwa_circle/rnn", "J_tau_Nms");
  const double no = M("iiwa_circle/rnn_noopt", "J_tau_Nms");
  EXPECT_GE((no - opt) / no, 0.08);  // paper 10.8 %
  EXPECT_TRUE(Exceeds("iiwa_circle/jmpi"));
  EXPECT_FALSE(Exceeds("iiwa_circle/rnn"));
  EXPECT_EQ(Get("iiwa_circle/jmpi").outcome.status, RunStatus::kDegraded);
}

// The optimised iiwa runs keep contact at every tick after the first, and
// their errors over the whole run from first contact on stay within the
// paper's figures (about 1e-3 m, 1 N and 2e-3 rad); the run is ok.
TEST_F(PaperStudyTest, IiwaRunsKeepContactOverTheWholeRun) {
  for (const char* key :
       {"iiwa_set_point/rnn", "iiwa_circle/rnn", "iiwa_set_point/rnn_noopt",
        "iiwa_circle/rnn_noopt"}) {
    const PaperRun& r = Get(key);
    EXPECT_EQ(r.metrics.contact.losses, 0) << key;
    EXPECT_EQ(r.outcome.status, RunStatus::kOk)
        << key << ": " << r.outcome.message;
    EXPECT_LE(M(key, "max_position_error_since_contact_m"), 1e-3) << key;
    EXPECT_LE(M(key, "max_orientation_error_since_contact_rad"), 2e-3) << key;
    EXPECT_LE(M(key, "max_force_error_since_contact_N"), 1.0) << key;
  }
}

// In every still of every run of the paper study where the tool presses
// (|f| ≥ 0.5 N), the force arrow is seen along its length: a red pixel
// within 2 px of each of nine points along its projected shaft.
TEST_F(PaperStudyTest, EveryContactFrameShowsTheForceArrow) {
  report::OsMesaRenderer renderer(800, 600);
  int frames = 0;
  for (const auto& [key, r] : runs_) {
    const RunSceneParts parts = MakeRunSceneParts(r.config, r.outcome);
    for (const Still& still : CalcStills(r.config, r.outcome)) {
      if (r.outcome.log.ticks[still.tick].f_W.norm() < 0.5) continue;
      const report::Scene scene =
          MakeRunScene(r.config, parts, r.outcome, still.tick);
      const report::Image img = renderer.Render(scene);
      const report::Scene::Arrow& arrow = scene.arrows.at(0);
      ++frames;
      for (int k = 0; k <= 8; ++k) {
        const std::optional<Eigen::Vector2d> p = report::CalcPixel(
            scene.camera, 800, 600, arrow.base + 0.1 * k * arrow.vector);
        ASSERT_TRUE(p.has_value());
        bool red = false;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const int x = static_cast<int>(p->x()) + dx,
                      y = static_cast<int>(p->y()) + dy;
            if (x < 0 || y < 0 || x >= 800 || y >= 600) continue;
            const std::array<int, 3> c = img.At(x, y);
            red |= c[0] > 150 && c[1] < 80 && c[2] < 80;
          }
        EXPECT_TRUE(red) << key << " t = " << still.t_s << " s, point " << k;
      }
    }
  }
  EXPECT_GE(frames, 50);
}

}  // namespace
}  // namespace mfstudy::study
