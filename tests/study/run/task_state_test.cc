// Tests for study/run/task_state.h: the midpoint Jacobians against the
// exact displacement of a command held for one tick (forward kinematics).
#include "study/run/task_state.h"

#include <gtest/gtest.h>

#include <random>

#include "model/kinematics.h"
#include "model/robot_model.h"
#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

// With ω held over Δt the joints move by Δt ω exactly, so the tool moves by
// f(θ + Δt ω) − f(θ). J(θ) ω Δt misses it by O(Δt²); J(θ + ½Δt ω) ω Δt by
// O(Δt³): halving Δt divides its error by about 8.
TEST(TaskStateTest, MidpointJacobianGivesTheHeldCommandsDisplacement) {
  const model::RobotModel robot = model::RobotModel::LoadUrdf(
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/iiwa7.urdf", "tool",
      model::TaskSpace::kXYZ);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-1.5, 1.5), speed(-2, 2);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(7), w(7);
    for (int i = 0; i < 7; ++i) q[i] = angle(rng), w[i] = speed(rng);
    auto errors = [&](double dt) {
      const Eigen::Vector3d dx =
          model::CalcChainPose(robot, q + dt * w).X_WT.translation() -
          model::CalcChainPose(robot, q).X_WT.translation();
      control::TaskState task = MakeTaskState(
          robot, q, model::CalcChainPose(robot, q), Eigen::Vector3d::Zero(),
          Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), true);
      const double start = (task.J * w * dt - dx).norm();
      UseMidpointJacobians(robot, w, dt, &task);
      return std::make_pair(start, (task.J * w * dt - dx).norm());
    };
    const auto [start, mid] = errors(0.01);
    const auto [start_half, mid_half] = errors(0.005);
    EXPECT_LT(mid, 0.05 * start) << trial;
    EXPECT_NEAR(start / start_half, 4.0, 0.6) << trial;
    EXPECT_NEAR(mid / mid_half, 8.0, 1.2) << trial;
  }
}

// The cause it cures: with the Jacobian of the tick's start, the optimised
// iiwa set point (100 Hz, the null-space motion near its speed bound) lifts
// off the surface within its first 1.5 s; with the midpoint it keeps contact.
TEST(TaskStateTest, TickStartJacobianLiftsTheIiwaOffItsSurface) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  RunConfig cfg = testing::FindRun(study, "iiwa_set_point", "rnn");
  cfg.duration_s = 1.5;
  cfg.settle_s = 1.0;
  cfg.controller.certify = false;
  ASSERT_TRUE(cfg.controller.midpoint_jacobian);
  const RunOutcome mid = SimulateRun(cfg);
  EXPECT_EQ(CalcContactSummary(mid.log.ticks).losses, 0);
  cfg.controller.midpoint_jacobian = false;
  const RunOutcome start = SimulateRun(cfg);
  EXPECT_GE(CalcContactSummary(start.log.ticks).losses, 1);
  EXPECT_EQ(start.status, RunStatus::kDegraded);
}

}  // namespace
}  // namespace mfstudy::study
