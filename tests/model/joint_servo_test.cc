// Tests for model/joint_servo.h on the Simbody plant, against closed forms:
// each servo's response on a single inertia (sampled exactly, and in the
// fast-rate limit against the continuous loop), the friction it must hold,
// its torque limit, and the PI loop holding an arm against gravity.
#include "model/joint_servo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "model/plant.h"

namespace mfstudy::model {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kInertia = 0.01;  // [kg m²] about the joint's axis

// One link turning about the vertical z axis, its centre of mass on the axis:
// M = kInertia and no gravity torque, whatever the angle.
RobotModel OneJoint() {
  const std::string path = ::testing::TempDir() + "/one_joint.urdf";
  std::ofstream(path) << R"(<?xml version="1.0"?>
<robot name="one_joint">
  <link name="base"/>
  <joint name="j" type="continuous">
    <parent link="base"/><child link="rotor"/>
    <axis xyz="0 0 1"/><limit velocity="100" effort="100"/>
  </joint>
  <link name="rotor">
    <inertial><mass value="1"/><origin xyz="0 0 0"/>
      <inertia ixx="0.005" iyy="0.005" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="t" type="fixed">
    <parent link="rotor"/><child link="tool"/><origin xyz="0.1 0 0"/>
  </joint>
  <link name="tool"/>
</robot>)";
  return RobotModel::LoadUrdf(path, "tool", TaskSpace::kXYZ);
}

std::shared_ptr<const surfaces::Surface> FarFloor() {
  return surfaces::MakePlaneSurface(
      {Eigen::Vector3d(0, 0, -100), Eigen::Vector3d::UnitZ()});
}

// A servo plant integrated tightly (RungeKuttaMerson at 1e-10), so what is
// compared is the servo, not the integrator.
PlantOptions ServoPlant(ServoKind kind, double rate_hz) {
  PlantOptions o;
  o.tracking = Tracking::kServo;
  o.servo.kind = kind;
  o.servo.rate_hz = rate_hz;
  o.gravity_W.setZero();
  o.integrator = IntegratorKind::kRungeKuttaMerson;
  o.integrator_accuracy = 1e-10;
  return o;
}

Eigen::VectorXd One(double x) { return Eigen::VectorXd::Constant(1, x); }

// Rotor inertia A on the same inertia J: the servo scales its gains by
// J + A, so only the friction feels it, u_k+1 = u_k + h (K_p e_k + I_k) −
// h b u_k / (J + A) per semi-explicit Euler step, on either engine (Simbody
// applies the rotors' torque, MuJoCo has them in its mass matrix); without
// the rotors the same recursion is off by far more than the tolerance.
TEST(JointServoTest, ArmatureIsInertiaTheJointFrictionActsOn) {
  const double rate = 1000, h = 1 / rate, b = 0.2, w = 1.5, A = 0.03;
  for (Engine engine : kEngines) {
    if (!IsAvailable(engine)) continue;
    SCOPED_TRACE(std::string(ToString(engine)));
    PlantOptions o = ServoPlant(ServoKind::kPiVelocity, rate);
    o.engine = engine;
    o.integrator = IntegratorKind::kSemiExplicitEuler;
    o.servo.bandwidth_hz = 20;
    o.friction.viscous_Nms_per_rad = One(b);
    o.armature_kg_m2 = One(A);
    const auto run = StartPlant(OneJoint(), FarFloor(), o, One(0.0));
    run->SetCommand(One(w));
    const double k_p = kTwoPi * 20, k_i = k_p / o.servo.CalcIntegralTime();
    double u = 0, u_without = 0, integral = 0, worst = 0, apart = 0;
    for (int k = 0; k < 300; ++k) {
      const double e = w - u;
      integral += k_i * h * e;
      u_without = u + h * (k_p * e + integral) - h * b * u / kInertia;
      u += h * (k_p * e + integral) - h * b * u / (kInertia + A);
      run->AdvanceTo((k + 1) * h);
      const double dq = run->Sample().dq[0];
      worst = std::max(worst, std::abs(dq - u));
      apart = std::max(apart, std::abs(dq - u_without));
    }
    EXPECT_LT(worst, 1e-9 * w);
    EXPECT_GT(apart, 1e-5 * w);
  }
}

// The PI loop sampled at 1 kHz on an inertia with viscous friction b: between
// updates J u̇ = τ − b u with τ held, so u(t_k+1) = a u_k + (1 − a) τ_k / b,
// a = e^(−b h / J); the servo's own recursion gives τ_k. Simbody's speeds
// match that closed form at every update.
TEST(JointServoTest, PiLoopMatchesItsSampledClosedForm) {
  const double rate = 1000, h = 1 / rate, b = 0.02, w = 1.5;
  PlantOptions o = ServoPlant(ServoKind::kPiVelocity, rate);
  o.servo.bandwidth_hz = 20;
  o.friction.viscous_Nms_per_rad = One(b);
  const Plant plant(OneJoint(), FarFloor(), o);
  PlantRun run(plant, One(0.0));
  run.SetCommand(One(w));
  const double k_p = kTwoPi * 20, k_i = k_p / o.servo.CalcIntegralTime();
  const double a = std::exp(-b * h / kInertia);
  double u = 0, integral = 0, worst = 0;
  for (int k = 0; k < 300; ++k) {
    const double e = w - u;
    integral += k_i * h * e;
    const double tau = kInertia * (k_p * e + integral);
    u = a * u + (1 - a) * tau / b;
    run.AdvanceTo((k + 1) * h);
    worst = std::max(worst, std::abs(run.Sample().dq[0] - u));
  }
  EXPECT_LT(worst, 1e-7 * w);
  EXPECT_NEAR(u, w, 1e-3 * w) << "the closed form itself settles";
}

// Fast enough, the sampled PI loop is the continuous one. With T_i = 4/ω_b
// the integral z = ∫(ω − u) obeys z̈ + ω_b ż + ω_b²/4 z = 0, z(0) = 0,
// ż(0) = ω: u(t) = ω − ω e^(−ω_b t / 2) (1 − ω_b t / 2).
TEST(JointServoTest, PiLoopAtAFastRateIsTheContinuousLoop) {
  const double rate = 1e5, w = 1.0, f_b = 20, w_b = kTwoPi * f_b;
  PlantOptions o = ServoPlant(ServoKind::kPiVelocity, rate);
  o.servo.bandwidth_hz = f_b;
  const Plant plant(OneJoint(), FarFloor(), o);
  PlantRun run(plant, One(0.0));
  run.SetCommand(One(w));
  double worst = 0;
  for (int k = 1; k <= 100; ++k) {  // 0.1 s in 1 ms ticks
    const double t = 1e-3 * k;
    run.AdvanceTo(t);
    const double expected = w - w * std::exp(-w_b * t / 2) * (1 - w_b * t / 2);
    worst = std::max(worst, std::abs(run.Sample().dq[0] - expected));
  }
  // The sampling delays the loop by about half an update: an error of
  // order ω_b h.
  EXPECT_LT(worst, 2 * w_b / rate * w);
}

// With the setpoint weight 0 (an I-P loop) the proportional term acts on the
// speed alone: u obeys ü + ω_b u̇ + ω_b²/4 u = ω_b²/4 ω, u(0) = u̇(0) = 0, so
// u(t) = ω − ω e^(−ω_b t / 2)(1 + ω_b t / 2), which never overshoots.
TEST(JointServoTest, IpLoopAtAFastRateRisesWithoutOvershoot) {
  const double rate = 1e5, w = 1.0, f_b = 20, w_b = kTwoPi * f_b;
  PlantOptions o = ServoPlant(ServoKind::kPiVelocity, rate);
  o.servo.bandwidth_hz = f_b;
  o.servo.setpoint_weight = 0;
  const Plant plant(OneJoint(), FarFloor(), o);
  PlantRun run(plant, One(0.0));
  run.SetCommand(One(w));
  double worst = 0, fastest = 0;
  for (int k = 1; k <= 200; ++k) {
    const double t = 1e-3 * k;
    run.AdvanceTo(t);
    const double u = run.Sample().dq[0];
    worst = std::max(worst, std::abs(u - (w - w * std::exp(-w_b * t / 2) *
                                                  (1 + w_b * t / 2))));
    fastest = std::max(fastest, u);
  }
  EXPECT_LT(worst, 2 * w_b / rate * w);
  EXPECT_LE(fastest, w * (1 + 1e-9));
}

// The position loop on the integrated command q_c = ωt, critically damped:
// e = q_c − q obeys ë + 2ω_n ė + ω_n² e = 0, e(0) = 0, ė(0) = ω, so
// e(t) = ω t e^(−ω_n t).
TEST(JointServoTest, PositionLoopFollowsItsRampAsTheClosedForm) {
  const double rate = 1e5, w = 0.8, f_b = 10, w_n = kTwoPi * f_b;
  PlantOptions o = ServoPlant(ServoKind::kPosition, rate);
  o.servo.bandwidth_hz = f_b;
  const Plant plant(OneJoint(), FarFloor(), o);
  PlantRun run(plant, One(0.3));
  run.SetCommand(One(w));
  double worst = 0;
  for (int k = 1; k <= 200; ++k) {
    const double t = 1e-3 * k;
    run.AdvanceTo(t);
    const PlantSample s = run.Sample();
    EXPECT_NEAR(s.q_command[0], 0.3 + w * t, 1e-12);
    worst = std::max(worst, std::abs((s.q_command[0] - s.q[0]) -
                                     w * t * std::exp(-w_n * t)));
  }
  const double peak = w / (w_n * std::exp(1.0));  // e's largest value
  EXPECT_LT(worst, 2e-2 * peak);
}

// The computed-torque servo on a single inertia, sampled: each update
// applies J K_v e_k for h, so e_(k+1) = (1 − K_v h) e_k exactly.
TEST(JointServoTest, ComputedTorqueSpeedErrorShrinksGeometrically) {
  const double rate = 1000, h = 1 / rate, k_v = 100, w = 2.0;
  PlantOptions o = ServoPlant(ServoKind::kComputedTorque, rate);
  o.servo.gain_per_s = k_v;
  const Plant plant(OneJoint(), FarFloor(), o);
  PlantRun run(plant, One(0.0));
  run.SetCommand(One(w));
  for (int k = 1; k <= 50; ++k) {
    run.AdvanceTo(k * h);
    EXPECT_NEAR(w - run.Sample().dq[0], w * std::pow(1 - k_v * h, k), 1e-9)
        << "update " << k;
  }
}

// Held at a constant speed ω against viscous and Coulomb friction, the PI
// loop's torque settles on what friction takes: b ω + F_c ω / √(ω² + v_s²).
TEST(JointServoTest, PiLoopSettlesOnTheFrictionTorque) {
  const double b = 0.02, f_c = 0.05, v_s = 0.01, w = 1.0;
  PlantOptions o = ServoPlant(ServoKind::kPiVelocity, 1000);
  o.friction.viscous_Nms_per_rad = One(b);
  o.friction.coulomb_Nm = One(f_c);
  o.friction.regularization_rad_per_s = v_s;
  const Plant plant(OneJoint(), FarFloor(), o);
  PlantRun run(plant, One(0.0));
  run.SetCommand(One(w));
  run.AdvanceTo(1.0);
  const PlantSample s = run.Sample();
  EXPECT_NEAR(s.dq[0], w, 1e-9);
  EXPECT_NEAR(s.motor_Nm[0], b * w + f_c * w / std::sqrt(w * w + v_s * v_s),
              1e-9);
}

// A motor limit far below what the step asks: the torque stays at the limit
// and the sample says so; once the speed is reached the integral, which did
// not wind up, lets it settle.
TEST(JointServoTest, PiLoopSaturatesWithoutWindingUp) {
  const double limit = 0.01, w = 1.0;
  PlantOptions o = ServoPlant(ServoKind::kPiVelocity, 1000);
  o.motor_limit_Nm = One(limit);
  const Plant plant(OneJoint(), FarFloor(), o);
  PlantRun run(plant, One(0.0));
  run.SetCommand(One(w));
  run.AdvanceTo(0.5);  // limit / J = 1 rad/s²: still accelerating
  PlantSample s = run.Sample();
  EXPECT_TRUE(s.servo_saturated);
  EXPECT_DOUBLE_EQ(s.motor_Nm[0], limit);
  EXPECT_NEAR(s.dq[0], limit / kInertia * 0.5, 2e-3);  // the limit's slope
  double overshoot = 0;
  for (int k = 1; k <= 3000; ++k) {
    run.AdvanceTo(0.5 + 1e-3 * k);
    overshoot = std::max(overshoot, run.Sample().dq[0] - w);
  }
  s = run.Sample();
  EXPECT_FALSE(s.servo_saturated);
  EXPECT_NEAR(s.dq[0], w, 1e-6);
  // A wound-up integral would carry the speed far past ω; without windup
  // the overshoot is the unsaturated loop's (below 14 % of the step).
  EXPECT_LT(overshoot, 0.14 * w);
}

// The PI loop holds the planar arm against gravity with no speed error once
// the command stops: its integral takes up the gravity torque of the pose it
// stopped in. With no integral (T_i = 1e3 s) the arm keeps sagging.
TEST(JointServoTest, PiLoopHoldsTheArmAgainstGravity) {
  const RobotModel arm = RobotModel::LoadUrdf(
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/planar4.urdf", "tool",
      TaskSpace::kXY);
  auto settle = [&](double integral_time_s) {
    PlantOptions o;
    o.tracking = Tracking::kServo;
    o.gravity_W = Eigen::Vector3d(0, -9.81, 0);
    o.servo.integral_time_s = integral_time_s;
    const Plant plant(arm,
                      surfaces::MakePlaneSurface({Eigen::Vector3d(0, -100, 0),
                                                  Eigen::Vector3d::UnitY()}),
                      o);
    PlantRun run(plant, Eigen::Vector4d(0.3, 0.5, -0.4, 0.2));
    run.SetCommand(Eigen::Vector4d::Constant(0.5));
    run.AdvanceTo(0.3);
    run.SetCommand(Eigen::Vector4d::Zero());
    run.AdvanceTo(3.0);
    return run.Sample().dq.lpNorm<Eigen::Infinity>();
  };
  EXPECT_LT(settle(0.0), 1e-6);
  EXPECT_GT(settle(1e3), 1e-3);
}

TEST(JointServoTest, OptionsAreChecked) {
  ServoOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.bandwidth_hz = 1000;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_EQ(error.rfind("bandwidth_hz:", 0), 0u) << error;
  EXPECT_THROW(MakeJointServo(o, Eigen::VectorXd()), std::invalid_argument);
}

}  // namespace
}  // namespace mfstudy::model
