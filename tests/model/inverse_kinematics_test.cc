// Tests for model/inverse_kinematics.h against forward kinematics: targets
// made from known poses are reached, limits are kept, and a target beyond
// reach is reported, not returned as a pose.
#include "model/inverse_kinematics.h"

#include <gtest/gtest.h>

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
  for (const auto& [urdf, task] :
       {std::pair{"planar4.urdf", TaskSpace::kXY},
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
      CalcChainPose(robot, Eigen::VectorXd::Constant(4, 0.5)).X_WT.translation();
  ToolPoseRequest side;
  side.p_W = reach_all;
  s = SolveToolPose(robot, side, Limits(robot, 0.1));
  EXPECT_EQ(s.status, InverseKinematicsSummary::Status::kUnreachable);
  EXPECT_TRUE((s.q.array().abs() <= 0.1).all());
  InverseKinematicsOptions outside = Limits(robot, 0.1);
  outside.seed[2] = 0.2;
  EXPECT_THROW(SolveToolPose(robot, side, outside), std::invalid_argument);
}

}  // namespace
}  // namespace mfstudy::model
