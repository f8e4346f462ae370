// Tests for the rules that make a run whose every tick was solved still not
// ok (study/run/metrics.h: CalcContactSummary, FindPhysicalReasons): on logs
// with known contact, and on the physically wrong runs a user can set up.
#include <gtest/gtest.h>

#include <memory>

#include "model/kinematics.h"
#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "surfaces/mesh_generators.h"
#include "tests/study/run/log_replay.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

// A log at 100 Hz whose depth is given per tick.
std::vector<TickRecord> LogWithDepths(const std::vector<double>& depths) {
  std::vector<TickRecord> ticks(depths.size());
  for (size_t k = 0; k < depths.size(); ++k) {
    ticks[k].t_s = 0.01 * k;
    ticks[k].depth_m = depths[k];
    ticks[k].q = ticks[k].dq = ticks[k].tau = Eigen::VectorXd::Zero(2);
  }
  return ticks;
}

TEST(ContactSummaryTest, IntervalsCountedFromTheFirstContact) {
  // Out, in at t = 0.02, out 0.04–0.06 (2 ticks), in, out from 0.08 to the
  // end (2 ticks, the last lasting one tick past the log).
  const ContactSummary c = CalcContactSummary(
      LogWithDepths({0, 0, 1e-4, 1e-4, 0, -1e-5, 1e-4, 1e-4, 0, 0}));
  EXPECT_DOUBLE_EQ(c.first_contact_s, 0.02);
  EXPECT_EQ(c.losses, 2);
  EXPECT_NEAR(c.lost_s, 0.04, 1e-12);
  EXPECT_NEAR(c.longest_loss_s, 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(c.first_loss_s, 0.04);
  const ContactSummary never = CalcContactSummary(LogWithDepths({0, -1, 0}));
  EXPECT_LT(never.first_contact_s, 0);
  EXPECT_EQ(never.losses, 0);
  EXPECT_LT(never.first_loss_s, 0);
}

class PhysicalChecksTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    study_ = std::make_unique<StudyConfig>(LoadStudy(
        std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json"));
  }
  // planar_fixed_point/rnn for `duration_s`, uncertified (certification is
  // tested on its own).
  static RunConfig FixedPoint(double duration_s) {
    RunConfig cfg = testing::FindRun(*study_, "planar_fixed_point", "rnn");
    cfg.duration_s = duration_s;
    cfg.settle_s = 0.5 * duration_s;
    cfg.controller.certify = false;
    return cfg;
  }
  static double ToolY(const RunConfig& cfg) {
    return model::CalcChainPose(cfg.robot_model(), cfg.q0)
        .X_WT.translation()
        .y();
  }
  // The run is degraded, and one of its reasons names `part`.
  static void ExpectReason(const RunConfig& cfg, const std::string& part) {
    const RunOutcome out = SimulateRun(cfg);
    EXPECT_EQ(out.status, RunStatus::kDegraded) << out.message;
    std::string all;
    for (const std::string& r : out.reasons) all += r + "; ";
    EXPECT_NE(all.find(part), std::string::npos)
        << "no reason names \"" << part << "\": " << all;
  }
  static inline std::unique_ptr<StudyConfig> study_;
};

// The fixed point's first contact is at 0.54 s: a 1 s run touches the
// surface, holds it and is ok; the same with the plane 0.5 m below never
// touches it.
TEST_F(PhysicalChecksTest, NeverTouchingIsNotOk) {
  const RunOutcome ok = SimulateRun(FixedPoint(1.0));
  EXPECT_EQ(ok.status, RunStatus::kOk) << ok.message;
  RunConfig cfg = FixedPoint(1.0);
  cfg.surface.plane.point_W.y() = -0.5;
  ExpectReason(cfg, "never touched the surface");
}

TEST_F(PhysicalChecksTest, StartingInsideIsNotOk) {
  RunConfig cfg = FixedPoint(0.2);
  cfg.surface.plane.point_W.y() = ToolY(cfg) + 0.04;  // 4 cm inside
  ExpectReason(cfg, "starts 0.04 m inside the surface");
}

// F_d with the sign the paper prints (the sensor's, +10 N along the normal)
// asks the tool to pull away from the surface.
TEST_F(PhysicalChecksTest, ThePrintedForceSignNeverTouches) {
  RunConfig cfg = FixedPoint(1.5);
  cfg.reference.force_N = -cfg.reference.force_N;
  ExpectReason(cfg, "never touched the surface");
}

// A torque bound below the static torque the desired force needs cannot be
// kept: the run is degraded and names the bound it left.
TEST_F(PhysicalChecksTest, LeavingATorqueBoundIsNotOk) {
  RunConfig cfg = FixedPoint(1.0);
  cfg.bounds.tau_max.setConstant(1.0);
  cfg.bounds.tau_min.setConstant(-1.0);
  ExpectReason(cfg, "joint torque beyond its bounds");
}

// A mesh plate for the plane y = 0 with its faces flipped: its outward
// normal points into the arm, so the tool starts deep "inside".
TEST_F(PhysicalChecksTest, AMeshWithFlippedNormalsStartsInside) {
  RunConfig cfg = FixedPoint(0.2);
  surfaces::TriangleMesh plate = surfaces::MakeHeightFieldPlate(
      {-1, -1}, {2, 2}, 4, 4, [](double, double) { return 0.0; });
  for (Eigen::Vector3d& v : plate.vertices)
    v = Eigen::Vector3d(v.x(), v.z(), v.y());
  // The swap of y and z mirrors the plate (normals now along −y); flipping
  // every face would restore +y: leave them, the mistake under test.
  cfg.surface.type = SurfaceType::kMesh;
  cfg.surface.mesh_path = "flipped.off";
  cfg.surface.mesh = std::make_shared<surfaces::TriangleMesh>(plate);
  ExpectReason(cfg, "inside the surface");
}

}  // namespace
}  // namespace mfstudy::study
