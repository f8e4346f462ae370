// Tests for study/runner.h on the paper's planar fixed point (Sec. V-B): the
// closed-loop run must track, press with the desired force, and reach the
// lowest joint torque any admissible configuration can give, computed here
// independently over the arm's self-motion manifold.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>

#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "tests/study/run/log_replay.h"

namespace mfstudy::study {
namespace {

// ‖Jᵀ F‖ of the planar 4R arm (links 0.1 m) at the configuration whose first
// two joints are (a, b) and whose tool is at p, by closed-form 2R inverse
// kinematics for the last two joints; +inf where p is out of reach or a joint
// leaves [−2, 2]. For F = (0, F_y) each τ_i = F_y (p_x − x_i), x_i the joint
// abscissae.
double TorqueNormOnManifold(double a, double b, double px, double py, double fy,
                            int elbow) {
  constexpr double kL = 0.1, kLim = 2.0;
  const double x3 = kL * std::cos(a) + kL * std::cos(a + b);
  const double y3 = kL * std::sin(a) + kL * std::sin(a + b);
  const double dx = px - x3, dy = py - y3, d2 = dx * dx + dy * dy;
  const double c4 = (d2 - 2 * kL * kL) / (2 * kL * kL);
  if (c4 < -1 || c4 > 1) return std::numeric_limits<double>::infinity();
  const double q4 = elbow * std::acos(c4);
  const double phi3 = std::atan2(dy, dx) -
                      std::atan2(kL * std::sin(q4), kL + kL * std::cos(q4));
  const double q3 = std::remainder(phi3 - (a + b), 2 * M_PI);
  if (std::abs(a) > kLim || std::abs(b) > kLim || std::abs(q3) > kLim ||
      std::abs(q4) > kLim)
    return std::numeric_limits<double>::infinity();
  const double x2 = kL * std::cos(a), x4 = x3 + kL * std::cos(phi3);
  const double xs[4] = {0.0, x2, x3, x4};
  double s = 0;
  for (double x : xs) s += (fy * (px - x)) * (fy * (px - x));
  return std::sqrt(s);
}

// Dense grid over (a, b) ∈ [−2, 2]², both elbows, then a shrinking pattern
// search around the best cell.
double LowestTorqueNorm(double px, double py, double fy) {
  double best = std::numeric_limits<double>::infinity(), ba = 0, bb = 0;
  int be = 1;
  const int N = 800;
  for (int elbow : {-1, 1})
    for (int i = 0; i <= N; ++i)
      for (int j = 0; j <= N; ++j) {
        const double a = -2 + 4.0 * i / N, b = -2 + 4.0 * j / N;
        const double v = TorqueNormOnManifold(a, b, px, py, fy, elbow);
        if (v < best) best = v, ba = a, bb = b, be = elbow;
      }
  for (double h = 4.0 / N; h > 1e-12; h *= 0.5) {
    for (bool improved = true; improved;) {
      improved = false;
      // 64 directions: the minimum lies on a joint-limit curve, along which
      // an axis-aligned search would stall.
      for (int k = 0; k < 64; ++k) {
        const double da = h * std::cos(k * M_PI / 32),
                     db = h * std::sin(k * M_PI / 32);
        const double v = TorqueNormOnManifold(ba + da, bb + db, px, py, fy, be);
        if (v < best) best = v, ba += da, bb += db, improved = true;
      }
    }
  }
  return best;
}

class PlanarFixedPointTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const StudyConfig study =
        LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
    for (const RunConfig& cfg : study.runs) {
      if (cfg.case_name != "planar_fixed_point") continue;
      configs_.push_back(cfg);
      outcomes_.push_back(SimulateRun(cfg));
    }
  }
  static const RunOutcome& Outcome(const std::string& run) {
    for (size_t i = 0; i < configs_.size(); ++i)
      if (configs_[i].run_name == run) return outcomes_[i];
    throw std::logic_error("no run " + run);
  }
  static nlohmann::json Metrics(const std::string& run) {
    for (size_t i = 0; i < configs_.size(); ++i)
      if (configs_[i].run_name == run)
        return ToJson(CalcRunMetrics(configs_[i], outcomes_[i]));
    throw std::logic_error("no run " + run);
  }
  static inline std::vector<RunConfig> configs_;
  static inline std::vector<RunOutcome> outcomes_;
};

TEST_F(PlanarFixedPointTest, TracksPositionAndForceAfterThreeSeconds) {
  for (const char* run : {"rnn", "rnn_noopt"}) {
    const RunOutcome& out = Outcome(run);
    ASSERT_EQ(out.status, RunStatus::kOk) << out.message;
    for (const TickRecord& r : out.log.ticks) {
      if (r.t_s < 3.0) continue;
      EXPECT_LT(r.force_error_N, 0.05) << run << " t = " << r.t_s;
      EXPECT_LT(r.position_error_m, 1e-4) << run << " t = " << r.t_s;
    }
  }
}

TEST_F(PlanarFixedPointTest, SteadyTorqueReachesTheLowestAdmissible) {
  const double steady = Metrics("rnn")["steady_tau_norm_Nm"];
  // The bound at x_d = [0.3, 0] (the case's target) and at the contact
  // point the run really settles at, 10 mm deep (F/k_f): both within 1 %.
  const double bound_xd = LowestTorqueNorm(0.3, 0.0, -10.0);
  const double y_end = Outcome("rnn").log.ticks.back().p_W.y();
  const double bound_here = LowestTorqueNorm(0.3, y_end, -10.0);
  RecordProperty("bound_at_x_d_Nm", std::to_string(bound_xd));
  RecordProperty("steady_tau_norm_Nm", std::to_string(steady));
  EXPECT_NEAR(steady, bound_xd, 0.01 * bound_xd);
  EXPECT_NEAR(steady, bound_here, 0.01 * bound_here);
  // No admissible configuration beats the bound; the run's ‖τ‖ is measured
  // with F a few 1e-8 N off F_d, hence the 1e-6 relative slack.
  EXPECT_GE(steady, bound_here * (1 - 1e-6))
      << std::setprecision(12) << steady << " vs " << bound_here
      << " (x_d: " << bound_xd << ")";
}

TEST_F(PlanarFixedPointTest, OptimisationLowersTheSteadyTorque) {
  const double opt = Metrics("rnn")["steady_tau_norm_Nm"];
  const double noopt = Metrics("rnn_noopt")["steady_tau_norm_Nm"];
  // Paper: 4.3 -> 3.7 N m (16 %); "clearly higher" read as at least 10 %.
  EXPECT_GT(noopt, 1.10 * opt) << opt << " vs " << noopt;
}

TEST_F(PlanarFixedPointTest, FirstContactNearHalfASecondAndNoViolation) {
  for (const char* run : {"rnn", "rnn_noopt"}) {
    const nlohmann::json m = Metrics(run);
    // Paper: "at t = 0.5 s"; NOTES: 0.54 s for 0.1 m links and k_f = 1000 N/m.
    EXPECT_NEAR(m["first_contact_s"].get<double>(), 0.54, 0.05) << run;
    EXPECT_EQ(m["violations"]["joint_position"], 0) << run;
    EXPECT_EQ(m["violations"]["joint_velocity"], 0) << run;
    EXPECT_EQ(m["violations"]["joint_torque"], 0) << run;
  }
}

TEST_F(PlanarFixedPointTest, CommandStaysInsideTheFeasibleSetEveryTick) {
  for (const char* run : {"rnn", "rnn_noopt"}) {
    const RunOutcome& out = Outcome(run);
    for (const TickRecord& r : out.log.ticks) {
      EXPECT_LE(r.g_max, 1e-9) << run << " t = " << r.t_s;
      EXPECT_EQ(r.solver_status, control::SolveStatus::kConverged)
          << run << " t = " << r.t_s;
    }
    EXPECT_EQ(out.solver.command_outside_bounds_ticks, 0)
        << run;  // ω ∈ Ω every tick
    // The KKT stop (1e-10) over the Hessian's smallest eigenvalue ρ = 0.05
    // bounds the distance to CGAL's exact optimum by ~2e-9; 1e-8 leaves
    // round-off room.
    ASSERT_TRUE(out.solver.certificate) << run;
    EXPECT_LT(out.solver.certificate->rnn_gap_max, 1e-8) << run;
    EXPECT_EQ(out.solver.certificate->exact_infeasible_ticks, 0) << run;
  }
}

}  // namespace
}  // namespace mfstudy::study
