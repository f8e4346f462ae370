// Tests for model/mujoco_plant.h against Simbody and against MuJoCo's own
// URDF importer: the generated model's mass matrix is Simbody's and MuJoCo's
// reading of the same URDF, and with the study's contact law the two engines
// integrate the same servo plant to the same trajectory (both step
// semi-explicit Euler), friction and rotor inertia included (MuJoCo's
// armature against Simbody's rotor torque); the prescribed plant's motor
// torques are Simbody's inverse dynamics.
#include "model/mujoco_plant.h"

#include <gtest/gtest.h>

#include <random>

#include "model/kinematics.h"
#include "surfaces/mesh_generators.h"

namespace mfstudy::model {
namespace {

std::string RobotPath(const std::string& name) {
  return std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/" + name + ".urdf";
}

RobotModel Load(const std::string& name) {
  return RobotModel::LoadUrdf(RobotPath(name), "tool", TaskSpace::kXYZ);
}

std::shared_ptr<const surfaces::Surface> FarFloor() {
  return surfaces::MakePlaneSurface(
      {Eigen::Vector3d(0, 0, -10), Eigen::Vector3d::UnitZ()});
}

double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

class MujocoRobotTest : public ::testing::TestWithParam<const char*> {};

// Simbody's M(q) (checked against KDL elsewhere), MuJoCo's of the generated
// MJCF, and MuJoCo's of the URDF through its own importer agree at 200
// random poses: the model the MuJoCo plant builds is the URDF's arm.
TEST_P(MujocoRobotTest, MassMatrixIsSimbodysAndMujocosUrdfImports) {
  const RobotModel robot = Load(GetParam());
  const PlantOptions options;
  const Plant simbody(robot, FarFloor(), options);
  const std::string xml = MakeMujocoModelXml(robot, *FarFloor(), options);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  double vs_simbody = 0, vs_import = 0;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(robot.num_dofs());
    for (int i = 0; i < q.size(); ++i) q[i] = angle(rng);
    const Eigen::MatrixXd M = CalcMujocoMassMatrix(xml, false, q);
    vs_simbody =
        std::max(vs_simbody, RelativeError(M, simbody.CalcMassMatrix(q)));
    vs_import = std::max(
        vs_import,
        RelativeError(M, CalcMujocoMassMatrix(RobotPath(GetParam()), true, q)));
  }
  EXPECT_LT(vs_simbody, 1e-9);
  EXPECT_LT(vs_import, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, MujocoRobotTest,
                         ::testing::Values("planar4", "iiwa7", "ur5_like"));

// A model with 1 % more mass in one link is told apart: the comparison above
// can fail.
TEST(MujocoPlantTest, PerturbedMassIsToldApart) {
  const RobotModel robot = Load("iiwa7");
  const PlantOptions options;
  const Plant simbody(robot, FarFloor(), options);
  std::string xml = MakeMujocoModelXml(robot, *FarFloor(), options);
  const std::string key = "mass=\"";
  const size_t at = xml.find(key, xml.find("mass=\"") + 1) + key.size();
  const double mass = std::stod(xml.substr(at));
  xml.replace(at, xml.find('"', at) - at, std::to_string(mass * 1.01));
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  EXPECT_GT(RelativeError(CalcMujocoMassMatrix(xml, false, q),
                          simbody.CalcMassMatrix(q)),
            1e-6);  // a thousand times the tolerance above
}

struct Trajectory {
  std::vector<Eigen::VectorXd> q;
  std::vector<Eigen::Vector3d> f;
  std::vector<Eigen::VectorXd> tau;
};

// 0.4 s of the plant at 100 Hz control ticks from a start 5 mm inside a
// floor, under a command that moves every joint.
Trajectory Simulate(PlantSimulation* sim, int n) {
  Trajectory t;
  Eigen::VectorXd omega(n);
  for (int i = 0; i < n; ++i) omega[i] = 0.3 * std::cos(1.0 + i);
  for (int k = 0; k <= 40; ++k) {
    const PlantSample s = sim->Sample();
    t.q.push_back(s.q);
    t.f.push_back(s.f_W);
    t.tau.push_back(s.motor_Nm);
    sim->SetCommand(omega * std::cos(0.05 * k));
    sim->AdvanceTo(0.01 * (k + 1));
  }
  return t;
}

struct EngineCase {
  const char* robot;
  Tracking tracking;
  bool friction;
  bool armature;
};

class EnginesAgreeTest : public ::testing::TestWithParam<EngineCase> {};

TEST_P(EnginesAgreeTest, SameTrajectoryForcesAndTorques) {
  const EngineCase c = GetParam();
  const RobotModel robot = Load(c.robot);
  const int n = robot.num_dofs();
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(n, 0.4);
  // The planar arm moves in x-y: its floor faces +y.
  const Eigen::Vector3d up = robot.num_dofs() == 4 ? Eigen::Vector3d::UnitY()
                                                   : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d p = CalcChainPose(robot, q0).X_WT.translation();
  const std::shared_ptr<const surfaces::Surface> floor =
      surfaces::MakePlaneSurface({p + 0.005 * up, up});
  PlantOptions o;
  o.tracking = c.tracking;
  o.contact.law = ContactLaw::kKelvinVoigt;
  o.contact.stiffness_N_per_m = 5000;
  o.contact.damping_Ns_per_m = 20;
  o.contact.friction_coefficient = 0.3;
  if (c.friction) {
    o.friction.viscous_Nms_per_rad = Eigen::VectorXd::Constant(n, 0.2);
    o.friction.coulomb_Nm = Eigen::VectorXd::Constant(n, 0.1);
  }
  if (c.armature) o.armature_kg_m2 = Eigen::VectorXd::LinSpaced(n, 0.5, 0.05);
  PlantOptions on_mujoco = o;
  on_mujoco.engine = Engine::kMujoco;
  const auto simbody = StartPlant(robot, floor, o, q0);
  const auto mujoco = StartPlant(robot, floor, on_mujoco, q0);
  const Trajectory a = Simulate(simbody.get(), n);
  const Trajectory b = Simulate(mujoco.get(), n);
  double dq = 0, df = 0, dtau = 0, f_max = 0, tau_max = 0;
  for (size_t k = 0; k < a.q.size(); ++k) {
    dq = std::max(dq, (a.q[k] - b.q[k]).cwiseAbs().maxCoeff());
    df = std::max(df, (a.f[k] - b.f[k]).norm());
    dtau = std::max(dtau, (a.tau[k] - b.tau[k]).cwiseAbs().maxCoeff());
    f_max = std::max(f_max, a.f[k].norm());
    tau_max = std::max(tau_max, a.tau[k].cwiseAbs().maxCoeff());
  }
  ASSERT_GT(f_max, 1.0);  // the tool pressed on the floor
  EXPECT_LT(dq, 1e-9);
  EXPECT_LT(df, 1e-7 * f_max);
  EXPECT_LT(dtau, 1e-7 * tau_max);
}

INSTANTIATE_TEST_SUITE_P(
    Plants, EnginesAgreeTest,
    ::testing::Values(EngineCase{"planar4", Tracking::kServo, false, false},
                      EngineCase{"iiwa7", Tracking::kServo, false, false},
                      EngineCase{"iiwa7", Tracking::kServo, true, false},
                      EngineCase{"iiwa7", Tracking::kServo, true, true},
                      EngineCase{"iiwa7", Tracking::kPrescribed, true, true}));

// The default servo plant on MuJoCo's own contact, a Kelvin–Voigt material
// of 3000 N/m and 30 N s/m.
PlantOptions NativeServoPlant() {
  PlantOptions o;
  o.engine = Engine::kMujoco;
  o.mujoco_contact = MujocoContact::kNative;
  o.tracking = Tracking::kServo;
  o.contact.law = ContactLaw::kKelvinVoigt;
  o.contact.stiffness_N_per_m = 3000;
  o.contact.damping_Ns_per_m = 30;
  return o;
}

// MuJoCo's own contact, mapped from the study's stiffness, holds the tool
// pressed 5 mm into a floor by the force k δ of that stiffness, at poses
// whose effective masses along the normal differ: the mapping needs no
// pose. The force pushes the tool out. A mapping through the pose's
// effective mass Λ(q) instead would be off by Â Λ(q), more than 5 % at
// one of the poses at least.
TEST(MujocoPlantTest, NativeContactHasTheStudysStaticStiffness) {
  for (const char* name : {"planar4", "iiwa7"}) {
    const RobotModel robot = Load(name);
    const int n = robot.num_dofs();
    const Eigen::Vector3d up =
        n == 4 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    double worst_pose_mapping = 0;
    for (double angle : {0.3, 0.9}) {
      const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(n, angle);
      const Eigen::Vector3d p = CalcChainPose(robot, q0).X_WT.translation();
      const PlantOptions o = NativeServoPlant();
      const std::shared_ptr<const surfaces::Surface> floor =
          surfaces::MakePlaneSurface({p + 0.005 * up, up});
      const auto sim = StartPlant(robot, floor, o, q0);
      sim->SetCommand(Eigen::VectorXd::Zero(n));
      sim->AdvanceTo(2.0);
      const PlantSample s = sim->Sample();
      SCOPED_TRACE(std::string(name) + " at " + std::to_string(angle));
      ASSERT_GT(s.depth_m, 0.001);
      EXPECT_NEAR(s.f_W.dot(up) / s.depth_m, 3000, 3)
          << "depth " << s.depth_m << " m, force " << s.f_W.transpose();
      EXPECT_LT((s.f_W - s.f_W.dot(up) * up).norm(), 1e-9);
      // 1/Λ(q) = nᵀ J M⁻¹ Jᵀ n at the pose held, against MuJoCo's Â.
      const Plant simbody(robot, floor, o);
      const Eigen::VectorXd Jn =
          simbody.CalcSimbodyStationJacobian(s.q).transpose() * up;
      const double inverse_mass =
          Jn.dot(simbody.CalcMassMatrix(s.q).ldlt().solve(Jn));
      const double a_hat =
          CalcMujocoToolInverseWeight(MakeMujocoModelXml(robot, *floor, o));
      worst_pose_mapping =
          std::max(worst_pose_mapping, std::abs(a_hat / inverse_mass - 1));
    }
    EXPECT_GT(worst_pose_mapping, 0.05) << name;
  }
}

// The same on a mesh that is a height map, a ramp rising along x and
// falling along y (a mirrored or transposed height field would put the
// floor elsewhere): MuJoCo's height field of the surface moved in by the
// tool's radius gives F/δ = k and the surface's normal, within the field's
// sampling (0.5 %).
TEST(MujocoPlantTest, NativeContactOnAHeightMap) {
  const RobotModel robot = Load("iiwa7");
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(7, 0.3);
  const Eigen::Vector3d p = CalcChainPose(robot, q0).X_WT.translation();
  const auto ramp = [&](double x, double y) {
    return p.z() + 0.004 + 0.2 * (x - p.x()) - 0.1 * (y - p.y());
  };
  const std::shared_ptr<const surfaces::Surface> surface =
      surfaces::MakeMeshSurface(
          surfaces::MakeHeightFieldPlate({p.x() - 0.2, p.y() - 0.3}, {0.5, 0.4},
                                         10, 8, ramp),
          "ramp");
  const PlantOptions o = NativeServoPlant();
  const auto sim = StartPlant(robot, surface, o, q0);
  sim->SetCommand(Eigen::VectorXd::Zero(7));
  sim->AdvanceTo(2.0);
  const PlantSample s = sim->Sample();
  ASSERT_GT(s.depth_m, 0.001);
  const Eigen::Vector3d n = Eigen::Vector3d(-0.2, 0.1, 1).normalized();
  EXPECT_LT((s.n_W - n).norm(), 1e-9);
  EXPECT_NEAR(s.f_W.dot(n) / s.depth_m, 3000, 15)
      << "depth " << s.depth_m << " m, force " << s.f_W.transpose();
  EXPECT_LT((s.f_W - s.f_W.dot(n) * n).norm(), 5e-3 * s.f_W.norm());
}

TEST(MujocoPlantTest, RefusesWhatItCannotRun) {
  PlantOptions o;
  o.engine = Engine::kMujoco;
  o.tracking = Tracking::kServo;
  o.integrator = IntegratorKind::kRungeKuttaMerson;
  std::string why;
  EXPECT_FALSE(o.IsValid(7, &why));
  EXPECT_NE(why.find("integrator"), std::string::npos) << why;
  o.integrator = IntegratorKind::kSemiExplicitEuler;
  o.tracking = Tracking::kPrescribed;
  o.mujoco_contact = MujocoContact::kNative;
  EXPECT_FALSE(o.IsValid(7, &why));
  EXPECT_NE(why.find("mujoco.contact"), std::string::npos) << why;
}

}  // namespace
}  // namespace mfstudy::model
