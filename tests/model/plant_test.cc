// Tests for model/plant.h against closed forms: prescribed speeds integrate
// exactly, the penalty force is k·depth, the static motor torques balance
// gravity and contact, and an unforced arm conserves energy.
#include "model/plant.h"

#include <gtest/gtest.h>

#include <sstream>

#include "model/kinematics.h"

namespace mfstudy::model {
namespace {

RobotModel Planar() {
  return RobotModel::LoadUrdf(
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/planar4.urdf", "tool",
      TaskSpace::kXY);
}

std::shared_ptr<const surfaces::Surface> Floor(double y) {
  return surfaces::MakePlaneSurface(
      {Eigen::Vector3d(0, y, 0), Eigen::Vector3d::UnitY()});
}

TEST(PlantTest, PrescribedSpeedsIntegrateExactly) {
  const Plant plant(Planar(), Floor(-1.0), PlantOptions{});
  const Eigen::Vector4d q0(0.1, 0.2, -0.3, 0.4), w(0.5, -1.0, 2.0, 0.25);
  PlantRun run(plant, q0);
  run.SetCommand(w);
  run.AdvanceTo(0.3);
  const PlantSample s = run.Sample();
  // q = q0 + w t is the exact solution; the integrator's error on a linear q(t)
  // is round-off.
  EXPECT_LT((s.q - (q0 + 0.3 * w)).norm(), 1e-9);
  EXPECT_LT((s.dq - w).norm(), 1e-12);
  EXPECT_NEAR(s.t_s, 0.3, 1e-12);
}

// Arm straight down-right with the tool 4 mm below a floor: F = k δ along +y,
// and the motors hold gravity plus the reaction, τ = −Jᵀ f − g(q) computed by
// hand.
TEST(PlantTest, StaticContactForceAndMotorTorques) {
  const RobotModel robot = Planar();
  const Eigen::Vector4d q0(-0.2, 0.1, -0.3, 0.05);
  const Eigen::Vector3d p = CalcChainPose(robot, q0).X_WT.translation();
  const double depth = 0.004, k = 2500.0;
  PlantOptions options;
  options.contact.stiffness_N_per_m = k;
  options.gravity_W = Eigen::Vector3d(0, -9.81, 0);
  const Plant plant(robot, Floor(p.y() + depth), options);
  PlantRun run(plant, q0);
  const PlantSample s = run.Sample();
  EXPECT_NEAR(s.depth_m, depth, 1e-15);
  EXPECT_LT((s.f_W - Eigen::Vector3d(0, k * depth, 0)).norm(),
            1e-9);  // k δ to round-off
  // Gravity torque of link masses at their mid-points, by hand (links 0.1 m,
  // 0.2 kg).
  Eigen::Vector4d tau_g = Eigen::Vector4d::Zero();
  double phi = 0, x = 0;
  std::vector<double> x_joint, x_com;
  for (int i = 0; i < 4; ++i) {
    phi += q0[i];
    x_joint.push_back(x);
    x_com.push_back(x + 0.05 * std::cos(phi));
    x += 0.1 * std::cos(phi);
  }
  for (int j = 0; j < 4; ++j)
    for (int i = j; i < 4; ++i)
      tau_g[j] += -0.2 * 9.81 * (x_com[i] - x_joint[j]);
  const Eigen::MatrixXd J = CalcToolJacobian(robot, q0);
  const Eigen::Vector4d expected = -(tau_g + J.transpose() * s.f_W.head<2>());
  EXPECT_LT((s.motor_Nm - expected).norm(), 1e-9)
      << s.motor_Nm.transpose() << " vs " << expected.transpose();
}

TEST(PlantTest, ContactDampingAddsToTheSpring) {
  const RobotModel robot = Planar();
  const Eigen::Vector4d q0(-0.2, 0.1, -0.3, 0.05);
  const Eigen::Vector3d p = CalcChainPose(robot, q0).X_WT.translation();
  PlantOptions options;
  options.contact.stiffness_N_per_m = 1000.0;
  options.contact.damping_Ns_per_m = 20.0;
  options.gravity_W.setZero();
  const Plant plant(robot, Floor(p.y() + 0.01), options);
  PlantRun run(plant, q0);
  const Eigen::Vector4d w(0.3, 0.0, 0.0, 0.0);
  run.SetCommand(w);
  run.AdvanceTo(0.01);
  const PlantSample s = run.Sample();
  const double rate = -s.v_WT.y();
  EXPECT_NEAR(s.depth_rate_m_per_s, rate, 1e-12);
  EXPECT_NEAR(s.f_W.y(), 1000.0 * s.depth_m + 20.0 * rate, 1e-9);
}

// For each law, the plant's contact force equals the law at the measured depth
// and depth rate (one evaluation of the same numbers: round-off only).
TEST(PlantTest, ContactForceFollowsEachLaw) {
  const RobotModel robot = Planar();
  const Eigen::Vector4d q0(-0.2, 0.1, -0.3, 0.05);
  const Eigen::Vector3d p = CalcChainPose(robot, q0).X_WT.translation();
  for (ContactLaw law : {ContactLaw::kLinear, ContactLaw::kKelvinVoigt,
                         ContactLaw::kHuntCrossley}) {
    PlantOptions options;
    options.gravity_W.setZero();
    options.contact.law = law;
    options.contact.stiffness_N_per_m =
        law == ContactLaw::kHuntCrossley ? 2e5 : 1500.0;
    options.contact.damping_Ns_per_m = 30.0;
    options.contact.exponent = 1.5;
    options.contact.friction_coefficient = 0.3;
    const Plant plant(robot, Floor(p.y() + 0.008), options);
    PlantRun run(plant, q0);
    run.SetCommand(
        Eigen::Vector4d(0.4, -0.2, 0.1, 0.3));  // sliding and pressing
    for (double t : {0.005, 0.01, 0.02}) {
      run.AdvanceTo(t);
      const PlantSample s = run.Sample();
      ASSERT_GT(s.depth_m, 0);
      const double fn =
          CalcNormalForce(options.contact, options.contact.stiffness_N_per_m,
                          s.depth_m, s.depth_rate_m_per_s);
      EXPECT_NEAR(s.f_W.dot(s.n_W), fn, 1e-9)
          << static_cast<int>(law) << " t = " << t;
      // Coulomb: the tangential part opposes the sliding velocity, |F_t| = μ
      // F_n |v_t|/√(|v_t|²+v_ε²).
      const Eigen::Vector3d v_t = s.v_WT - s.v_WT.dot(s.n_W) * s.n_W;
      const Eigen::Vector3d f_t = s.f_W - s.f_W.dot(s.n_W) * s.n_W;
      const Eigen::Vector3d expected =
          -0.3 * fn / std::sqrt(v_t.squaredNorm() + 1e-6) * v_t;
      EXPECT_LT((f_t - expected).norm(), 1e-9);
    }
  }
  // Hunt–Crossley by hand, k δⁿ + c δⁿ δ̇ at δ = 1 mm, δ̇ = 0.1 m/s; nothing out
  // of contact.
  ContactParams hc;
  hc.law = ContactLaw::kHuntCrossley;
  hc.stiffness_N_per_m = 2e5;
  hc.damping_Ns_per_m = 30.0;
  hc.exponent = 1.5;
  EXPECT_NEAR(CalcNormalForce(hc, hc.stiffness_N_per_m, 1e-3, 0.1),
              2e5 * std::pow(1e-3, 1.5) + 30.0 * std::pow(1e-3, 1.5) * 0.1,
              1e-12);
  EXPECT_EQ(CalcNormalForce(hc, hc.stiffness_N_per_m, -1e-3, 0.1), 0.0);
}

TEST(PlantTest, RejectsBadInputs) {
  PlantOptions options;
  options.contact.stiffness_N_per_m = -1;
  EXPECT_THROW(Plant(Planar(), Floor(0), options), std::invalid_argument);
  const Plant plant(Planar(), Floor(-1), PlantOptions{});
  EXPECT_THROW(PlantRun(plant, Eigen::Vector3d::Zero()), std::invalid_argument);
}

// An unforced arm conserves energy: the motors limited to 1e-300 N m move
// nothing, the surface is far below, and the arm swings under gravity alone
// for 10 s from rest. Its energy, ½ θ̇ᵀ M(θ) θ̇ (Simbody's mass matrix,
// checked against KDL in kdl_dynamics_test) plus Σ m g·height of each centre
// of mass (our kinematics), drifts by at most 1e-6 of the potential energy
// it swings through.
TEST(PlantTest, AnUnforcedArmConservesEnergy) {
  struct Arm {
    const char* urdf;
    TaskSpace task;
    Eigen::Vector3d gravity;
    Eigen::Vector3d floor_point, floor_normal;
  };
  const Arm arms[] = {
      {"planar4.urdf", TaskSpace::kXY, {0, -9.81, 0}, {0, -100, 0}, {0, 1, 0}},
      {"iiwa7.urdf", TaskSpace::kXYZ, {0, 0, -9.81}, {0, 0, -100}, {0, 0, 1}}};
  for (const Arm& arm : arms) {
    SCOPED_TRACE(arm.urdf);
    const RobotModel robot = RobotModel::LoadUrdf(
        std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/" + arm.urdf, "tool",
        arm.task);
    const int n = robot.num_dofs();
    PlantOptions options;
    options.tracking = Tracking::kServo;
    options.motor_limit_Nm = Eigen::VectorXd::Constant(n, 1e-300);
    options.gravity_W = arm.gravity;
    options.integrator = IntegratorKind::kRungeKuttaMerson;
    options.integrator_accuracy = 1e-8;
    const Plant plant(
        robot, surfaces::MakePlaneSurface({arm.floor_point, arm.floor_normal}),
        options);
    auto energy = [&](const PlantSample& s) {
      double potential = 0;
      const std::vector<Eigen::Isometry3d> X = CalcBodyPoses(robot, s.q);
      for (int i = 0; i < n; ++i)
        potential -= robot.bodies()[i].mass_kg *
                     arm.gravity.dot(X[i] * robot.bodies()[i].p_com);
      return 0.5 * s.dq.dot(plant.CalcMassMatrix(s.q) * s.dq) + potential;
    };
    Eigen::VectorXd q0 = Eigen::VectorXd::Constant(n, 0.3);
    PlantRun run(plant, q0);
    run.SetCommand(Eigen::VectorXd::Zero(n));
    const PlantSample start = run.Sample();
    const double e0 = energy(start);
    double drift = 0, lowest = e0, fastest = 0;
    for (int k = 1; k <= 10000; ++k) {  // 10 s in 1 ms steps
      run.AdvanceTo(1e-3 * k);
      const PlantSample s = run.Sample();
      drift = std::max(drift, std::abs(energy(s) - e0));
      fastest = std::max(fastest, s.dq.norm());
      lowest = std::min(lowest,
                        e0 - 0.5 * s.dq.dot(plant.CalcMassMatrix(s.q) * s.dq));
    }
    const double swing = e0 - lowest;  // the kinetic energy it reached
    ASSERT_GT(fastest, 1.0) << "the arm did not swing";
    EXPECT_LE(drift, 1e-6 * swing) << "swing " << swing << " J";
    std::ostringstream ratio;
    ratio << drift / swing;
    RecordProperty(std::string(arm.urdf) + "_drift_per_swing", ratio.str());
  }
}

}  // namespace
}  // namespace mfstudy::model
