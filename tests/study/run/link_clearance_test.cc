// Tests for study/run/link_clearance.h and the whole-arm check of a run: the
// capsules come from the URDF's collision shapes (or the joint-to-joint
// segments), and a link through the surface makes the run not ok, by name.
#include "study/run/link_clearance.h"

#include <gtest/gtest.h>

#include "model/kinematics.h"
#include "study/config/config.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"
#include "tests/study/run/log_replay.h"

namespace mfstudy::study {
namespace {

const std::string kRobots = std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/";

TEST(LinkClearanceTest, CapsulesFromUrdfShapesOrJointSegments) {
  const model::RobotModel ur5 = model::RobotModel::LoadUrdf(
      kRobots + "ur5_like.urdf", "tool", model::TaskSpace::kXYZ);
  std::vector<std::string> links;
  for (const model::LinkCapsule& c : ur5.link_capsules())
    links.push_back(c.link + (c.from_urdf ? "(urdf)" : ""));
  // wrist_3 carries the tool: not checked.
  EXPECT_EQ(links,
            (std::vector<std::string>{"shoulder", "upper_arm(urdf)",
                                      "forearm(urdf)", "wrist_1", "wrist_2"}));
  const model::LinkCapsule& forearm = ur5.link_capsules()[2];
  EXPECT_EQ(forearm.body, 2);
  EXPECT_TRUE(forearm.a_B.isApprox(Eigen::Vector3d(0, 0, 0), 1e-12));
  EXPECT_TRUE(forearm.b_B.isApprox(Eigen::Vector3d(0, 0, 0.392), 1e-12));
  EXPECT_DOUBLE_EQ(forearm.radius_m, 0.05);
  // The shoulder's segment ends at the next joint.
  EXPECT_TRUE(
      ur5.link_capsules()[0].b_B.isApprox(Eigen::Vector3d(0, 0.136, 0), 1e-12));
}

// Elbow down through a table at z = 0: with the shoulder lifted by 2 rad and
// the elbow at −2.2 rad, the elbow sits at z = 0.089 − 0.425 sin(2 − π/2) ≈
// −0.088 m, so the upper arm and the forearm (cylinders of 6 and 5 cm) both
// reach into the table; the tool, above it, never touches.
TEST(LinkClearanceTest, AForearmThroughThePlaneIsReported) {
  const nlohmann::json study = {
      {"study", "ur5"},
      {"cases",
       {{{"name", "table"},
         {"robot",
          {{"urdf", "../robots/ur5_like.urdf"}, {"tool_link", "tool"}}},
         {"surface", {{"type", "plane"}, {"normal", {0, 0, 1}}}},
         {"reference",
          {{"type", "fixed_point"}, {"x_d", {0.3, 0.1, 0.3}}, {"force_N", 5}}},
         {"q0", {0, 2.0, -2.2, 0, 0, 0}},
         {"plant", {{"stiffness_N_per_m", 5000}}},
         {"duration_s", 0.05},
         {"runs", {{{"name", "rnn"}}}}}}}};
  const StudyConfig s = ParseStudy(
      study.dump(), std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/ur5.json");
  const RunConfig& cfg = s.runs.at(0);
  const model::ChainPose pose = model::CalcChainPose(cfg.robot_model(), cfg.q0);
  ASSERT_GT(pose.X_WT.translation().z(), 0.05);  // the tool is above the table
  const Eigen::VectorXd depths = CalcLinkDepths(cfg.robot_model(), cfg.q0, pose,
                                                *MakeSurface(cfg.surface), 0.0);
  // The elbow point is the deepest of both cylinders' axes.
  const double elbow_z =
      model::CalcBodyPoses(cfg.robot_model(), cfg.q0)[2].translation().z();
  ASSERT_LT(elbow_z, -0.05);
  EXPECT_NEAR(depths[2], 0.05 - elbow_z, 1e-4);  // forearm
  EXPECT_GT(depths[1], 0.06 - elbow_z - 0.03);   // upper arm, beyond its end
  EXPECT_EQ(depths[0], 0.0);                     // the shoulder is clear

  const RunOutcome out = SimulateRun(cfg, {});
  EXPECT_NE(out.status, RunStatus::kOk);
  bool named = false;
  for (const std::string& reason : out.reasons)
    named |= reason.rfind("link forearm went up to", 0) == 0;
  EXPECT_TRUE(named) << ::testing::PrintToString(out.reasons);
  const RunMetrics m = CalcRunMetrics(cfg, out);
  ASSERT_EQ(m.link_penetrations.size(), 2u);
  for (const LinkPenetration& p : m.link_penetrations) {
    EXPECT_TRUE(p.link == "forearm" || p.link == "upper_arm") << p.link;
    EXPECT_EQ(p.ticks, static_cast<long>(out.log.ticks.size()));
  }
}

// The paper's iiwa pressing on its table keeps every link clear.
TEST(LinkClearanceTest, ThePaperIiwaKeepsItsLinksClear) {
  const StudyConfig s =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  for (const RunConfig& cfg : s.runs) {
    if (cfg.case_name != "iiwa_set_point" || cfg.run_name != "rnn") continue;
    RunConfig shorter = cfg;
    shorter.duration_s = 2;
    shorter.settle_s = 1;
    const RunOutcome out = SimulateRun(shorter, {});
    EXPECT_TRUE(CalcRunMetrics(shorter, out).link_penetrations.empty());
  }
}

}  // namespace
}  // namespace mfstudy::study
