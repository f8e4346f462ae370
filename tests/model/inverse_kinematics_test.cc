// Tests for model/inverse_kinematics.h against forward kinematics: targets
// made from known poses are reached, limits are kept, and a target beyond
// reach is reported, not returned as a pose.
#include "model/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "model/kinematics.h"

namespace mfstudy::model {
namespace {

RobotModel Load(const char* urdf, TaskSpace task) {
  return RobotModel::LoadUrdf(
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/" + urdf, "tool", task);
}

InverseKinematicsOptions Limits(const RobotModel& robot, double range) {
  const int n = robot.num_dofs();
  InverseKinematicsOptions o;
  o.q_min = Eigen::VectorXd::Constant(n, -range);
  o.q_max = Eigen::VectorXd::Constant(n, range);
  o.seed = Eigen::VectorXd::Zero(n);
  return o;
}

// Targets are forward kinematics of random poses; the seed is another pose.
TEST(InverseKinematicsTest, ReachesTargetsMadeFromKnownPoses) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (const auto& [urdf, task] : {std::pair{"planar4.urdf", TaskSpace::kXY},
                                   std::pair{"iiwa7.urdf", TaskSpace::kXYZ}}) {
    const RobotModel robot = Load(urdf, task);
    const int n = robot.num_dofs();
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(n), seed(n);
      for (int i = 0; i < n; ++i) {
        q[i] = angle(rng);
        seed[i] = std::clamp(q[i] + 0.3 * angle(rng), -2.0, 2.0);
      }
      const ChainPose pose = CalcChainPose(robot, q);
      ToolPoseRequest request;
      request.p_W = pose.X_WT.translation();
      if (task == TaskSpace::kXYZ) request.axis_W = pose.X_WT.linear().col(2);
      InverseKinematicsOptions options = Limits(robot, 2.0);
      options.seed = seed;
      const InverseKinematicsSummary s = SolveToolPose(robot, request, options);
      ASSERT_EQ(s.status, InverseKinematicsSummary::Status::kSolved)
          << urdf << " trial " << trial << ": " << s.message;
      const ChainPose got = CalcChainPose(robot, s.q);
      EXPECT_LT(WorldToTask(robot, Eigen::Vector3d(got.X_WT.translation() -
                                                   request.p_W))
                    .norm(),
                1e-9);
      if (request.axis_W) {
        EXPECT_LT((got.X_WT.linear().col(2) - *request.axis_W).norm(), 1e-8);
      }
      EXPECT_TRUE((s.q.array() >= -2.0).all() && (s.q.array() <= 2.0).all());
    }
  }
}

// The planar arm's links are 0.1 m: 0.5 m away is out of reach; with every
// joint held within ±0.1 rad of straight up, a point to the side is too.
TEST(InverseKinematicsTest, UnreachableTargetsAreReported) {
  const RobotModel robot = Load("planar4.urdf", TaskSpace::kXY);
  ToolPoseRequest far;
  far.p_W = Eigen::Vector3d(0.5, 0, 0);
  InverseKinematicsSummary s = SolveToolPose(robot, far, Limits(robot, 2.0));
  EXPECT_EQ(s.status, InverseKinematicsSummary::Status::kUnreachable);
  EXPECT_NEAR(s.position_error_m, 0.1, 1e-6);  // the arm stretched towards it
  const Eigen::VectorXd reach_all =
      CalcChainPose(robot, Eigen::VectorXd::Constant(4, 0.5))
          .X_WT.translation();
  ToolPoseRequest side;
  side.p_W = reach_all;
  s = SolveToolPose(robot, side, Limits(robot, 0.1));
  EXPECT_EQ(s.status, InverseKinematicsSummary::Status::kUnreachable);
  EXPECT_TRUE((s.q.array().abs() <= 0.1).all());
  InverseKinematicsOptions outside = Limits(robot, 0.1);
  outside.seed[2] = 0.2;
  EXPECT_THROW(SolveToolPose(robot, side, outside), std::invalid_argument);
}

// The default start a study gets without a seed (the middle of each joint's
// range, 0 without limits) solves, with its restarts, every target made by
// forward kinematics of a random pose inside the URDF's limits, position and
// tool axis, on every shipped robot; the planar arm's middle is its straight,
// singular pose, from which a local solve alone gets nowhere.
TEST(InverseKinematicsTest,
     TheDefaultStartReachesReachableTargetsOnEveryRobot) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& [urdf, task] :
       {std::pair{"planar4.urdf", TaskSpace::kXY},
        std::pair{"iiwa7.urdf", TaskSpace::kXYZ},
        std::pair{"ur5_like.urdf", TaskSpace::kXYZ}}) {
    const RobotModel robot = Load(urdf, task);
    const int n = robot.num_dofs();
    InverseKinematicsOptions options;
    options.q_min.resize(n);
    options.q_max.resize(n);
    options.seed.resize(n);
    for (int i = 0; i < n; ++i) {
      const JointLimits& l = robot.joints()[i].limits;
      options.q_min[i] = l.q_min_rad;
      options.q_max[i] = l.q_max_rad;
      options.seed[i] = std::isfinite(l.q_min_rad) && std::isfinite(l.q_max_rad)
                            ? 0.5 * (l.q_min_rad + l.q_max_rad)
                            : 0.0;
    }
    int from_seed = 0;
    for (int trial = 0; trial < 100; ++trial) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) {
        const double lo = std::max(options.q_min[i], -M_PI),
                     hi = std::min(options.q_max[i], M_PI);
        q[i] = lo + (hi - lo) * unit(rng);
      }
      const ChainPose pose = CalcChainPose(robot, q);
      ToolPoseRequest request;
      request.p_W = pose.X_WT.translation();
      if (task == TaskSpace::kXYZ) request.axis_W = pose.X_WT.linear().col(2);
      const InverseKinematicsSummary s = SolveToolPose(robot, request, options);
      ASSERT_EQ(s.status, InverseKinematicsSummary::Status::kSolved)
          << urdf << " trial " << trial << ": " << s.message;
      from_seed += s.message.find("restart") == std::string::npos;
      const ChainPose got = CalcChainPose(robot, s.q);
      EXPECT_LT(WorldToTask(robot, Eigen::Vector3d(got.X_WT.translation() -
                                                   request.p_W))
                    .norm(),
                1e-8);
      for (int i = 0; i < n; ++i) {
        EXPECT_GE(s.q[i], options.q_min[i]);
        EXPECT_LE(s.q[i], options.q_max[i]);
      }
    }
    std::cout << urdf << ": " << from_seed
              << " of 100 solved from the middle seed alone\n";
  }
}

// The restart seeds are inside the limits, the first the middle nudged off
// it, and a joint without limits is spread over [−π, π].
TEST(InverseKinematicsTest, RestartSeedsAreInsideTheLimitsAndSpread) {
  const Eigen::Vector3d lo(-1, 0.5, -INFINITY), hi(1, 0.5, INFINITY);
  const std::vector<Eigen::VectorXd> seeds = CalcRestartSeeds(lo, hi, 16);
  ASSERT_EQ(seeds.size(), 16u);
  EXPECT_NEAR(seeds[0][0], 0.3, 1e-15);
  EXPECT_EQ(seeds[0][1], 0.5);
  double min2 = INFINITY, max2 = -INFINITY;
  for (const Eigen::VectorXd& q : seeds) {
    EXPECT_GE(q[0], -1);
    EXPECT_LE(q[0], 1);
    EXPECT_EQ(q[1], 0.5);
    min2 = std::min(min2, q[2]);
    max2 = std::max(max2, q[2]);
  }
  EXPECT_LT(min2, -2.0);
  EXPECT_GT(max2, 2.0);
  EXPECT_TRUE(CalcRestartSeeds(lo, hi, 0).empty());
}

}  // namespace
}  // namespace mfstudy::model
