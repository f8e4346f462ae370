// Tests for model/kinematics.h and model/robot_model.h: f, J and H against
// central finite differences and against Simbody's own station Jacobian.
#include "model/kinematics.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <random>

#include "model/plant.h"
#include "tests/test_utilities.h"

namespace mfstudy::model {
namespace {

struct RobotCase {
  const char* urdf;
  TaskSpace task;
};

RobotModel Load(const RobotCase& c) {
  return RobotModel::LoadUrdf(
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/" + c.urdf, "tool",
      c.task);
}

Eigen::VectorXd RandomConfiguration(const RobotModel& robot,
                                    std::mt19937* rng) {
  Eigen::VectorXd q(robot.num_dofs());
  for (int i = 0; i < robot.num_dofs(); ++i) {
    const JointLimits& l = robot.joints()[i].limits;
    q[i] =
        std::uniform_real_distribution<double>(l.q_min_rad, l.q_max_rad)(*rng);
  }
  return q;
}

class KinematicsTest : public ::testing::TestWithParam<RobotCase> {};

// Central differences with h = 1e-6 rad: truncation ≈ h²/6·|f'''| ≈ 1e-13 m for
// links under 1.5 m; round-off ≈ 1e-16/h ≈ 1e-10. So 1e-9 is a safe bound.
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-9;

TEST_P(KinematicsTest, JacobianMatchesFiniteDifferences) {
  const RobotModel robot = Load(GetParam());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
    const Eigen::MatrixXd J = CalcToolJacobian(robot, q);
    for (int i = 0; i < robot.num_dofs(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += kFdStep;
      qm[i] -= kFdStep;
      const Eigen::VectorXd fd =
          (CalcToolPosition(robot, qp) - CalcToolPosition(robot, qm)) /
          (2 * kFdStep);
      EXPECT_LT((J.col(i) - fd).norm(), kFdTol) << "joint " << i;
    }
  }
}

TEST_P(KinematicsTest, TorqueHessianMatchesFiniteDifferences) {
  const RobotModel robot = Load(GetParam());
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 10.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
    Eigen::VectorXd F(robot.task_dim());
    for (int k = 0; k < F.size(); ++k) F[k] = normal(rng);
    const Eigen::MatrixXd H = CalcTorqueHessian(robot, q, F);
    for (int i = 0; i < robot.num_dofs(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += kFdStep;
      qm[i] -= kFdStep;
      const Eigen::VectorXd fd = (CalcToolJacobian(robot, qp).transpose() * F -
                                  CalcToolJacobian(robot, qm).transpose() * F) /
                                 (2 * kFdStep);
      // |F| ≈ 10-30 N scales the round-off: 1e-9 per newton.
      EXPECT_LT((H.col(i) - fd).norm(), kFdTol * F.norm()) << "joint " << i;
    }
  }
}

TEST_P(KinematicsTest, MatchesSimbodyStationJacobian) {
  const RobotModel robot = Load(GetParam());
  auto surface =
      std::shared_ptr<const surfaces::Surface>(surfaces::MakePlaneSurface(
          {Eigen::Vector3d(0, 0, -10), Eigen::Vector3d::UnitZ()}));
  const Plant plant(robot, surface, PlantOptions{});
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
    const ChainPose pose = CalcChainPose(robot, q);
    // Two independent routes through the same transforms: 1e-12 m is round-off.
    EXPECT_LT(
        (pose.X_WT.translation() - plant.CalcSimbodyToolPosition(q)).norm(),
        1e-12);
    EXPECT_LT(
        (CalcToolJacobian3(pose) - plant.CalcSimbodyStationJacobian(q)).norm(),
        1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Robots, KinematicsTest,
    ::testing::Values(RobotCase{"planar4.urdf", TaskSpace::kXY},
                      RobotCase{"iiwa7.urdf", TaskSpace::kXYZ}),
    [](const auto& test_info) {
      return std::string(test_info.param.task == TaskSpace::kXY ? "planar4"
                                                                : "iiwa7");
    });

TEST(KinematicsTest, PlanarArmMatchesClosedForm) {
  const RobotModel robot = Load({"planar4.urdf", TaskSpace::kXY});
  const Eigen::Vector4d q(1.57, -1.26, -0.52, -0.52);
  double phi = 0, x = 0, y = 0;
  for (int i = 0; i < 4; ++i) {
    phi += q[i];
    x += 0.1 * std::cos(phi);
    y += 0.1 * std::sin(phi);
  }
  EXPECT_NEAR(CalcToolPosition(robot, q)[0], x, 1e-15);
  EXPECT_NEAR(CalcToolPosition(robot, q)[1], y, 1e-15);
}

// Sec. VI: x0 = [0.56, −0.068, 0.046] m at the paper's θ0, printed to 1 mm.
TEST(KinematicsTest, IiwaToolTipAtPaperInitialPose) {
  const RobotModel robot = Load({"iiwa7.urdf", TaskSpace::kXYZ});
  Eigen::VectorXd q(7);
  q << -0.118, 0.736, -0.004, -1.574, 0.004, 0.831, -0.909;
  const Eigen::Vector3d p = CalcChainPose(robot, q).X_WT.translation();
  EXPECT_LT((p - Eigen::Vector3d(0.56, -0.068, 0.046)).norm(), 1e-3)
      << p.transpose();
  // The tool points straight down there (the experiment's vertical tool).
  const Eigen::Vector3d z_tool = CalcChainPose(robot, q).X_WT.linear().col(2);
  EXPECT_GT(-z_tool.z(), 0.999);
}

TEST(RobotModelTest, RejectsUnknownToolLink) {
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      [] {
        RobotModel::LoadUrdf(
            std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/planar4.urdf",
            "nope", TaskSpace::kXY);
      },
      {"planar4.urdf", "\"nope\""}));
}

TEST(RobotModelTest, RejectsMissingFile) {
  EXPECT_THROW(
      RobotModel::LoadUrdf("/nonexistent.urdf", "tool", TaskSpace::kXY),
      std::invalid_argument);
}

// A URDF's physics is checked when it is read: each bad link is refused by
// name, and mass off the tool's chain (out of the dynamics) too.
TEST(RobotModelTest, RejectsUnphysicalLinks) {
  std::ifstream in(std::string(MFSTUDY_SOURCE_DIR) +
                   "/data/robots/planar4.urdf");
  const std::string urdf((std::istreambuf_iterator<char>(in)), {});
  const std::string mass = "<mass value=\"0.2\"/>";
  ASSERT_NE(urdf.find(mass), std::string::npos);
  auto load = [&](const std::string& from, const std::string& to) {
    std::string text = urdf;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const std::string path = ::testing::TempDir() + "bad.urdf";
    std::ofstream(path) << text;
    return [path] { RobotModel::LoadUrdf(path, "tool", TaskSpace::kXY); };
  };
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      load(mass, "<mass value=\"nan\"/>"), {"bad.urdf", "urdfdom", "mass"}));
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      load(mass, "<mass value=\"-1\"/>"), {"link \"", "mass"}));
  const size_t ixx = urdf.find("ixx=\"");
  ASSERT_NE(ixx, std::string::npos);
  const std::string ixx_attr =
      urdf.substr(ixx, urdf.find('"', ixx + 5) - ixx + 1);
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      load(ixx_attr, "ixx=\"-1\""), {"inertia", "principal moments"}));
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      load(ixx_attr, "ixx=\"100\""), {"inertia", "triangle inequality"}));
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      load("</robot>",
           "<link name=\"side\"><inertial><mass value=\"50\"/>"
           "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" "
           "iyz=\"0\"/></inertial></link><joint name=\"to_side\" "
           "type=\"fixed\"><parent link=\"link1\"/><child link=\"side\"/>"
           "</joint></robot>"),
      {"link \"side\"", "not on the chain"}));
  // Inertia without mass (Simbody's "internal bug" under a dynamic plant),
  // and a mass beside which the chain's other inertias are round-off (its
  // triangle-inequality error named neither file nor link).
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      load(mass, "<mass value=\"0\"/>"),
      {"bad.urdf", "link \"link1\"", "inertia has mass"}));
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      load(mass, "<mass value=\"1e300\"/>"),
      {"bad.urdf", "link \"link1\"", "mass = 1e+300", "<= 1e6 kg"}));
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      load(mass, "<mass value=\"1e-9\"/>"),
      {"link \"link1\"", "at most the mass times (10 m)^2"}));
  // A link with neither mass nor inertia is a frame: allowed.
  const size_t at = urdf.find(mass);
  const std::string mass_and_inertia =
      urdf.substr(at, urdf.find("/>", urdf.find("<inertia", at)) + 2 - at);
  EXPECT_NO_THROW(load(mass_and_inertia,
                       "<mass value=\"0\"/><inertia ixx=\"0\" ixy=\"0\" "
                       "ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>")());
}

// A chain of parents that loops (urdfdom lets one through) is refused, not
// walked forever (found by tests/fuzz/urdf_fuzz.cc).
TEST(RobotModelTest, RejectsACycleOfLinks) {
  const std::string path = ::testing::TempDir() + "cycle.urdf";
  std::ofstream(path) << R"(<robot name="cycle">
  <link name="base"/><link name="tool"/><link name="x"/>
  <joint name="a" type="fixed"><parent link="tool"/><child link="x"/></joint>
  <joint name="b" type="fixed"><parent link="x"/><child link="tool"/></joint>
</robot>)";
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      [&] { RobotModel::LoadUrdf(path, "tool", TaskSpace::kXYZ); },
      {"cycle.urdf", "cycle"}));
}

// Continuous joints turn without position limits (their velocity and effort
// still from the URDF); mimic and prismatic joints are refused by name.
TEST(RobotModelTest, ContinuousJointsAndRefusedKinds) {
  std::ifstream in(std::string(MFSTUDY_SOURCE_DIR) +
                   "/data/robots/planar4.urdf");
  const std::string urdf((std::istreambuf_iterator<char>(in)), {});
  const std::string joint2 = "<joint name=\"joint2\" type=\"revolute\">";
  ASSERT_NE(urdf.find(joint2), std::string::npos);
  auto with = [&](const std::string& to) {
    std::string text = urdf;
    text.replace(text.find(joint2), joint2.size(), to);
    const std::string path = ::testing::TempDir() + "kinds.urdf";
    std::ofstream(path) << text;
    return path;
  };
  const RobotModel reference = RobotModel::LoadUrdf(
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/planar4.urdf", "tool",
      TaskSpace::kXY);
  const RobotModel model =
      RobotModel::LoadUrdf(with("<joint name=\"joint2\" type=\"continuous\">"),
                           "tool", TaskSpace::kXY);
  const JointLimits& l = model.joints()[1].limits;
  EXPECT_EQ(l.q_min_rad, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(l.q_max_rad, std::numeric_limits<double>::infinity());
  EXPECT_EQ(l.dq_max_rad_per_s, reference.joints()[1].limits.dq_max_rad_per_s);
  EXPECT_EQ(l.tau_max_Nm, reference.joints()[1].limits.tau_max_Nm);
  const Eigen::Vector4d q(0.3, 7.0, -0.2, 0.1);  // beyond 2π on joint 2
  EXPECT_TRUE(CalcChainPose(model, q).X_WT.isApprox(
      CalcChainPose(reference, Eigen::Vector4d(0.3, 7.0 - 2 * M_PI, -0.2, 0.1))
          .X_WT,
      1e-12));
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      [&] {
        RobotModel::LoadUrdf(
            with(joint2 + "<mimic joint=\"joint1\" multiplier=\"1\"/>"), "tool",
            TaskSpace::kXY);
      },
      {"kinds.urdf", "joint \"joint2\" mimics \"joint1\"", "not supported"}));
  EXPECT_TRUE(testing::ThrowsContaining<std::invalid_argument>(
      [&] {
        RobotModel::LoadUrdf(with("<joint name=\"joint2\" type=\"prismatic\">"),
                             "tool", TaskSpace::kXY);
      },
      {"joint \"joint2\" is prismatic", "revolute, continuous and fixed"}));
}

}  // namespace
}  // namespace mfstudy::model
