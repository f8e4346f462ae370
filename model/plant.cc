// Simbody plant: the robot's bodies and pins, gravity, the penalty contact
// against a surfaces::Surface, and the joint-velocity interface. Simbody
// types stay in this file.
#include "model/plant.h"

#include <Simbody.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/tool_contact.h"

namespace mfstudy::model {
// Inside our namespace only: SimTK's operator!= breaks Eigen globally. SimTK
// has a class Eigen too, so Eigen's namespace is written ::Eigen here.
using namespace SimTK;

namespace {

Vec3 ToSimTK(const ::Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
::Eigen::Vector3d ToEigen(const Vec3& v) { return {v[0], v[1], v[2]}; }
::Eigen::VectorXd ToEigen(const Vector& v) {
  ::Eigen::VectorXd out(v.size());
  for (int i = 0; i < v.size(); ++i) out[i] = v[i];
  return out;
}
::Eigen::MatrixXd ToEigen(const Matrix& m) {
  ::Eigen::MatrixXd out(m.nrow(), m.ncol());
  for (int r = 0; r < m.nrow(); ++r)
    for (int c = 0; c < m.ncol(); ++c) out(r, c) = m(r, c);
  return out;
}
Vector ToSimTK(const ::Eigen::VectorXd& v) {
  Vector out(static_cast<int>(v.size()));
  for (int i = 0; i < out.size(); ++i) out[i] = v[i];
  return out;
}
Rotation ToSimTK(const ::Eigen::Matrix3d& R) {
  Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
  return Rotation(m, true);
}
Transform ToSimTK(const ::Eigen::Isometry3d& X) {
  return Transform(ToSimTK(::Eigen::Matrix3d(X.linear())),
                   ToSimTK(::Eigen::Vector3d(X.translation())));
}

// Penalty contact on the tool point, evaluated whenever Simbody asks for
// forces.
class ContactForce : public Force::Custom::Implementation {
 public:
  ContactForce(const MobilizedBody& body, const Vec3& station,
               std::shared_ptr<const surfaces::Surface> surface,
               const ContactParams& params)
      : body_(body),
        station_(station),
        surface_(std::move(surface)),
        params_(params) {}

  ToolContact Read(const State& s) const {
    return CalcToolContact(
        params_, *surface_, s.getTime(),
        ToEigen(body_.findStationLocationInGround(s, station_)), [&] {
          return ToEigen(body_.findStationVelocityInGround(s, station_));
        });
  }

  void calcForce(const State& s, Vector_<SpatialVec>& body_forces,
                 Vector_<Vec3>&, Vector&) const override {
    const ToolContact r = Read(s);
    if (r.depth_m > 0)
      body_.applyForceToBodyPoint(s, station_, ToSimTK(r.force_W), body_forces);
  }

  Real calcPotentialEnergy(const State& s) const override {
    const ToolContact r = Read(s);
    if (r.depth_m <= 0) return 0;
    const double n =
        params_.law == ContactLaw::kHuntCrossley ? params_.exponent : 1.0;
    return r.stiffness_N_per_m * std::pow(r.depth_m, n + 1) / (n + 1);
  }

  bool dependsOnlyOnPositions() const override {
    return (params_.law == ContactLaw::kLinear ||
            params_.damping_Ns_per_m == 0) &&
           params_.friction_coefficient == 0 &&
           params_.stiffness_schedule.empty();  // else on time too
  }

 private:
  MobilizedBody body_;
  Vec3 station_;
  std::shared_ptr<const surfaces::Surface> surface_;
  ContactParams params_;
};

// Coulomb friction in each joint, τ_i = −F_c,i u_i / √(u_i² + v_s²): the
// sign function made smooth below v_s, so the integrator sees a force that
// is continuous in the speeds.
class CoulombFriction : public Force::Custom::Implementation {
 public:
  CoulombFriction(const ::Eigen::VectorXd& coulomb_Nm, double v_s)
      : coulomb_Nm_(coulomb_Nm), v_s_(v_s) {}

  void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                 Vector& mobility_forces) const override {
    const Vector& u = s.getU();
    for (int i = 0; i < u.size(); ++i)
      mobility_forces[i] -=
          coulomb_Nm_[i] * u[i] / std::sqrt(u[i] * u[i] + v_s_ * v_s_);
  }
  Real calcPotentialEnergy(const State&) const override { return 0; }

 private:
  ::Eigen::VectorXd coulomb_Nm_;
  double v_s_;
};

}  // namespace

JointFriction ResolveJointFriction(const JointFriction& friction,
                                   const RobotModel& robot) {
  JointFriction out = friction;
  const int n = robot.num_dofs();
  if (out.viscous_Nms_per_rad.size() == 0) {
    out.viscous_Nms_per_rad.resize(n);
    for (int i = 0; i < n; ++i)
      out.viscous_Nms_per_rad[i] =
          robot.joints()[i].dynamics.damping_Nms_per_rad;
  }
  if (out.coulomb_Nm.size() == 0) {
    out.coulomb_Nm.resize(n);
    for (int i = 0; i < n; ++i)
      out.coulomb_Nm[i] = robot.joints()[i].dynamics.friction_Nm;
  }
  return out;
}

std::string_view ToString(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kSemiExplicitEuler:
      return "semi_explicit_euler";
    case IntegratorKind::kRungeKuttaMerson:
      return "runge_kutta_merson";
  }
  return "unknown";
}

std::string_view ToString(Tracking tracking) {
  switch (tracking) {
    case Tracking::kPrescribed:
      return "prescribed";
    case Tracking::kServo:
      return "servo";
  }
  return "unknown";
}

bool PlantOptions::IsValid(int num_dofs, std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!contact.IsValid(error)) return false;
  if (std::string why; !servo.IsValid(&why)) return fail("servo." + why);
  for (const auto& [key, v] :
       {std::pair{"friction.viscous_Nms_per_rad",
                  &friction.viscous_Nms_per_rad},
        std::pair{"friction.coulomb_Nm", &friction.coulomb_Nm}}) {
    if (v->size() != 0 && v->size() != num_dofs)
      return fail(std::string(key) + ": must have one entry per joint");
    for (::Eigen::Index i = 0; i < v->size(); ++i)
      if (!((*v)[i] >= 0 && (*v)[i] <= 1e6))
        return fail(std::string(key) + ": entries must be in [0, 1e6]");
  }
  if (!(friction.regularization_rad_per_s >= 1e-6 &&
        friction.regularization_rad_per_s <= 10))
    return fail("friction.regularization_rad_per_s: must be in [1e-6, 10]");
  if (motor_limit_Nm.size() != 0 && motor_limit_Nm.size() != num_dofs)
    return fail("motor_limit_Nm: must have one entry per joint");
  if (armature_kg_m2.size() != 0 && armature_kg_m2.size() != num_dofs)
    return fail("armature_kg_m2: must have one entry per joint");
  for (::Eigen::Index i = 0; i < armature_kg_m2.size(); ++i)
    if (!(armature_kg_m2[i] >= 0 && armature_kg_m2[i] <= 1e3))
      return fail("armature_kg_m2: entries must be in [0, 1e3]");
  if (HasArmature() && tracking == Tracking::kServo &&
      engine == Engine::kSimbody &&
      integrator != IntegratorKind::kSemiExplicitEuler)
    return fail(
        "armature_kg_m2: needs integrator semi_explicit_euler on Simbody (its "
        "rotor torque is exact for a step evaluated at the step's start)");
  // A loop, not an Eigen comparison: SimTK's catch-all operators would take it.
  for (::Eigen::Index i = 0; i < motor_limit_Nm.size(); ++i)
    if (!(motor_limit_Nm[i] > 0))
      return fail("motor_limit_Nm: entries must be > 0");
  if (!(gravity_W.norm() <= 1e3))
    return fail("gravity_m_per_s2: must be at most 1e3 m/s² in norm");
  if (!(integrator_accuracy > 0) || !(integrator_accuracy <= 1e-2))
    return fail("integrator_accuracy: must be > 0 and <= 1e-2");
  if (engine == Engine::kMujoco) {
    if (!IsAvailable(engine))
      return fail(
          "engine: this build has no MuJoCo (install libmujoco-dev and "
          "rebuild)");
    if (tracking != Tracking::kServo &&
        mujoco_contact == MujocoContact::kNative)
      return fail(
          "mujoco.contact: native needs a servo plant (tracking \"servo\"): "
          "MuJoCo's contact force comes from the arm's accelerations");
    if (mujoco_contact == MujocoContact::kNative &&
        (contact.law == ContactLaw::kHuntCrossley ||
         !contact.stiffness_schedule.empty() ||
         !contact.stiffness_regions.empty()))
      return fail(
          "mujoco.contact: native maps one linear or kelvin_voigt material "
          "onto MuJoCo's contact (no hunt_crossley, schedule or regions)");
    if (integrator != IntegratorKind::kSemiExplicitEuler)
      return fail(
          "integrator: MuJoCo steps semi-explicit Euler; runge_kutta_merson "
          "is Simbody's");
  }
  return true;
}

// The integrator's budget per control tick: a plant that needs more steps
// (a stiff servo or contact) fails the run with the reason instead of hanging.
constexpr int kStepsPerCall = 1000;
constexpr int kCallsPerAdvance = 10;

struct Plant::Impl {
  RobotModel robot;
  PlantOptions options;
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  Force::Gravity gravity{forces, matter, -YAxis, 0.0};
  std::vector<MobilizedBody::Pin> pins;
  Vec3 tool_station{0};
  Rotation R_NT;
  const ContactForce* contact{nullptr};
  // The servo's torques, held between its updates (servo plant only).
  std::optional<Force::DiscreteForces> motors;
  State default_state;

  Impl(const RobotModel& r, const PlantOptions& o) : robot(r), options(o) {}
  const MobilizedBody& tool_body() const { return pins.back(); }

  State MakeState(const ::Eigen::VectorXd& q) const {
    State s = default_state;
    for (size_t i = 0; i < pins.size(); ++i) pins[i].setOneQ(s, 0, q[i]);
    system.realize(s, Stage::Position);
    return s;
  }
};

namespace {

// The friction of each joint: the study's values, else the URDF's. No force
// element where all are 0, so a frictionless plant's System is unchanged.
void AddJointFriction(const RobotModel& robot, const JointFriction& given,
                      const std::vector<MobilizedBody::Pin>& pins,
                      GeneralForceSubsystem* forces) {
  const int n = robot.num_dofs();
  const JointFriction friction = ResolveJointFriction(given, robot);
  const ::Eigen::VectorXd& viscous = friction.viscous_Nms_per_rad;
  const ::Eigen::VectorXd& coulomb = friction.coulomb_Nm;
  for (int i = 0; i < n; ++i)
    if (viscous[i] > 0)
      Force::MobilityLinearDamper(*forces, pins[i], MobilizerUIndex(0),
                                  viscous[i]);
  if (coulomb.maxCoeff() > 0)
    Force::Custom(*forces, new CoulombFriction(
                               coulomb, friction.regularization_rad_per_s));
}

}  // namespace

Plant::Plant(const RobotModel& robot,
             std::shared_ptr<const surfaces::Surface> surface,
             const PlantOptions& options)
    : impl_(std::make_unique<Impl>(robot, options)) {
  const int n = robot.num_dofs();
  if (!surface) throw std::invalid_argument("Plant: no surface");
  if (std::string error; !options.IsValid(n, &error))
    throw std::invalid_argument("Plant: " + error);
  Impl& m = *impl_;
  const double g = options.gravity_W.norm();
  if (g > 0) {
    m.gravity.setDefaultDownDirection(UnitVec3(ToSimTK(options.gravity_W)));
    m.gravity.setDefaultMagnitude(g);
  }
  MobilizedBody parent = m.matter.Ground();
  for (int i = 0; i < n; ++i) {
    const Joint& j = robot.joints()[i];
    const BodyInertia& in = robot.bodies()[i];
    // The pin turns about z of its frames: rotate z onto the URDF axis.
    const Rotation R_JM(UnitVec3(ToSimTK(j.axis_J)), ZAxis);
    const Vec3 com = ToSimTK(in.p_com);
    Mat33 I;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c) = in.I_com(r, c);
    const Inertia I_origin = Inertia(I).shiftFromMassCenter(com, in.mass_kg);
    Body::Rigid body(MassProperties(in.mass_kg, com, I_origin));
    m.pins.emplace_back(parent, ToSimTK(j.X_PJ) * Transform(R_JM), body,
                        Transform(R_JM));
    parent = m.pins.back();
  }
  m.tool_station = ToSimTK(::Eigen::Vector3d(robot.X_NT().translation()));
  m.R_NT = ToSimTK(::Eigen::Matrix3d(robot.X_NT().linear()));
  auto* contact =
      new ContactForce(m.tool_body(), m.tool_station, surface, options.contact);
  Force::Custom(m.forces, contact);  // the subsystem takes ownership
  m.contact = contact;
  AddJointFriction(robot, options.friction, m.pins, &m.forces);
  if (options.tracking == Tracking::kServo)
    m.motors.emplace(m.forces, m.matter);
  m.default_state = m.system.realizeTopology();
  m.system.realizeModel(m.default_state);
}

Plant::~Plant() = default;
const RobotModel& Plant::robot() const { return impl_->robot; }
const PlantOptions& Plant::options() const { return impl_->options; }

::Eigen::MatrixXd Plant::CalcSimbodyStationJacobian(
    const ::Eigen::VectorXd& q) const {
  const State s = impl_->MakeState(q);
  Matrix J;
  impl_->matter.calcStationJacobian(
      s, impl_->tool_body().getMobilizedBodyIndex(), impl_->tool_station, J);
  return ToEigen(J);
}

::Eigen::Vector3d Plant::CalcSimbodyToolPosition(
    const ::Eigen::VectorXd& q) const {
  const State s = impl_->MakeState(q);
  return ToEigen(
      impl_->tool_body().findStationLocationInGround(s, impl_->tool_station));
}

namespace {

// The arm's dynamics at one sampled State, for a servo's update: Simbody's
// gravity and inverse dynamics, no contact, friction or motor force.
class SimbodyArmDynamics : public ArmDynamics {
 public:
  SimbodyArmDynamics(const Plant::Impl& plant, const State& s)
      : plant_(plant), s_(s), armature_(plant.options.armature_kg_m2) {}

  ::Eigen::VectorXd CalcGravityTorques() const override {
    Vector f;  // the generalized gravity force; the motors hold its negative
    plant_.matter.multiplyBySystemJacobianTranspose(
        s_, plant_.gravity.getBodyForces(s_), f);
    return -ToEigen(f);
  }

  // The rotors' inertia A (if any) is on M's diagonal: M + A.
  ::Eigen::VectorXd CalcInertiaTimes(
      const ::Eigen::VectorXd& a) const override {
    Vector Ma;
    plant_.matter.multiplyByM(s_, ToSimTK(a), Ma);
    return WithRotors(ToEigen(Ma), a);
  }

  ::Eigen::VectorXd CalcInertiaInverseTimes(
      const ::Eigen::VectorXd& tau) const override {
    if (armature_.size() == 0) {
      Vector a;
      plant_.matter.multiplyByMInv(s_, ToSimTK(tau), a);
      return ToEigen(a);
    }
    return CalcMassMatrix().ldlt().solve(tau);
  }

  ::Eigen::VectorXd CalcInverseDynamics(
      const ::Eigen::VectorXd& ddq) const override {
    // Gravity as the applied forces; the residual is what the joints supply.
    Vector tau;
    plant_.matter.calcResidualForceIgnoringConstraints(
        s_, Vector(), plant_.gravity.getBodyForces(s_), ToSimTK(ddq), tau);
    return WithRotors(ToEigen(tau), ddq);
  }

  // M(q) + A.
  ::Eigen::MatrixXd CalcMassMatrix() const {
    Matrix M;
    plant_.matter.calcM(s_, M);
    ::Eigen::MatrixXd out = ToEigen(M);
    if (armature_.size() != 0) out.diagonal() += armature_;
    return out;
  }

 private:
  // τ + A a.
  ::Eigen::VectorXd WithRotors(::Eigen::VectorXd tau,
                               const ::Eigen::VectorXd& a) const {
    if (armature_.size() != 0) tau += armature_.cwiseProduct(a);
    return tau;
  }

  const Plant::Impl& plant_;
  const State& s_;
  const ::Eigen::VectorXd& armature_;
};

std::unique_ptr<Integrator> MakeIntegrator(const PlantOptions& o,
                                           const System& system) {
  switch (o.integrator) {
    case IntegratorKind::kSemiExplicitEuler:
      return std::make_unique<SemiExplicitEulerIntegrator>(
          system, 1.0 / o.servo.rate_hz);
    case IntegratorKind::kRungeKuttaMerson: {
      auto integ = std::make_unique<RungeKuttaMersonIntegrator>(system);
      integ->setAccuracy(o.integrator_accuracy);
      return integ;
    }
  }
  throw std::invalid_argument("unknown integrator");
}

}  // namespace

::Eigen::MatrixXd Plant::CalcMassMatrix(const ::Eigen::VectorXd& q) const {
  const State s = impl_->MakeState(q);
  return SimbodyArmDynamics(*impl_, s).CalcMassMatrix();
}

::Eigen::VectorXd Plant::CalcInverseDynamics(
    const ::Eigen::VectorXd& q, const ::Eigen::VectorXd& dq,
    const ::Eigen::VectorXd& ddq) const {
  const Impl& m = *impl_;
  State s = m.MakeState(q);
  s.updU() = ToSimTK(dq);
  m.system.realize(s, Stage::Velocity);
  return SimbodyArmDynamics(m, s).CalcInverseDynamics(ddq);
}

// With prescribed speeds the joints' motion over a tick is known exactly (u =
// ω, u̇ = 0, q moves by ω Δt; the revolute joints' q̇ is u) and nothing else
// has a continuous state: the run sets q and u and realizes the forces
// (Stage::Dynamics) once per tick instead of integrating; the motors' torques
// are the inverse dynamics of u̇ = 0 under gravity and contact. No Simbody
// Motion: its rate is an Instance-stage variable, and changing it every tick
// re-realized the whole System from Instance on (two thirds of a tick). The
// servo plant is integrated between the servo's updates, at which the servo
// reads the State and its torques go into the held DiscreteForces.
struct PlantRun::Impl {
  const Plant::Impl& plant;
  const bool prescribed;
  State state;  // the prescribed plant's; the servo's is the integrator's
  ::Eigen::VectorXd omega;
  // The servo plant's.
  std::unique_ptr<Integrator> integ;
  std::unique_ptr<JointServo> servo;
  ::Eigen::VectorXd q_command, motor_Nm;
  long updates{0};        // the next update is at updates / rate_hz
  bool saturated{false};  // since the last AdvanceTo began

  Impl(const Plant::Impl& p, const ::Eigen::VectorXd& q0)
      : plant(p), prescribed(!p.motors) {
    if (q0.size() != p.robot.num_dofs() || !q0.allFinite()) {
      throw std::invalid_argument(
          "PlantRun: q0 must be finite with one entry per joint");
    }
    State s = p.MakeState(q0);
    omega = ::Eigen::VectorXd::Zero(q0.size());
    if (prescribed) {
      if (s.getNQ() != q0.size())
        throw std::logic_error(
            "PlantRun: a prescribed plant has one q per joint");
      state = s;
      p.system.realize(state, Stage::Dynamics);
      return;
    }
    q_command = q0;
    servo = MakeJointServo(p.options.servo, p.options.motor_limit_Nm);
    integ = MakeIntegrator(p.options, p.system);
    integ->setInternalStepLimit(kStepsPerCall);
    integ->initialize(s);
    UpdateServo();  // the drive holds the arm from t = 0; the first
    updates = 0;    // AdvanceTo updates again with the first command
  }

  const State& getState() const {
    return prescribed ? state : integ->getState();
  }
  double next_update_s() const {
    return static_cast<double>(updates) / plant.options.servo.rate_hz;
  }

  // The servo reads the State now and its torques are held from now on.
  void UpdateServo() {
    const State& s = integ->getState();
    plant.system.realize(s, Stage::Velocity);
    const ::Eigen::VectorXd q = ToEigen(s.getQ()), dq = ToEigen(s.getU());
    const ServoOutput out =
        servo->Update({q, dq, omega, q_command}, SimbodyArmDynamics(plant, s));
    motor_Nm = out.torque_Nm;
    saturated |= out.saturated;
    HoldTorques();
    ++updates;
  }

  // The joints' torques from now to the next step's end: the servo's, and
  // with rotors their −A θ̈. Simbody's θ̈₀ under the servo's torque alone
  // gives the generalized force f = M θ̈₀ of everything acting now; the
  // arm with rotors accelerates at θ̈ = (M + A)⁻¹ f. The semi-explicit
  // Euler step evaluates every force at its start, so for its one step the
  // rotor torque is exact.
  void HoldTorques() {
    State& s = integ->updAdvancedState();
    plant.motors->setAllMobilityForces(s, ToSimTK(motor_Nm));
    if (plant.options.HasArmature()) {
      plant.system.realize(s, Stage::Acceleration);
      Vector f;
      plant.matter.multiplyByM(s, s.getUDot(), f);
      const ::Eigen::VectorXd ddq =
          SimbodyArmDynamics(plant, s).CalcMassMatrix().ldlt().solve(
              ToEigen(f));
      plant.motors->setAllMobilityForces(
          s, ToSimTK(::Eigen::VectorXd(
                 motor_Nm - plant.options.armature_kg_m2.cwiseProduct(ddq))));
    }
    integ->reinitialize(Stage::Dynamics, false);
  }

  // Integrates to t_s, updating the servo at each of its instants on the
  // way; the command ω is held, and q_command follows it.
  void AdvanceServoPlant(double t_s) {
    const double h = 1.0 / plant.options.servo.rate_hz;
    const int steps_before = integ->getNumStepsTaken();
    while (integ->getTime() < t_s - 1e-12) {
      if (integ->getTime() >= next_update_s() - 1e-9 * h) {
        UpdateServo();
      } else if (plant.options.HasArmature()) {
        HoldTorques();  // a step that starts between updates (jitter)
      }
      const double t0 = integ->getTime();
      const double t1 = std::min(t_s, next_update_s());
      // Each call returns at t1, after kStepsPerCall steps, or (the first
      // after an update) at once.
      while (integ->getTime() < t1 - 1e-12) {
        if (integ->getNumStepsTaken() - steps_before >=
            kCallsPerAdvance * kStepsPerCall)
          throw std::runtime_error(
              "more than " + std::to_string(kCallsPerAdvance * kStepsPerCall) +
              " integrator steps for one control tick (stopped at t = " +
              std::to_string(integ->getTime()) +
              " s): the plant is too stiff for the integrator (contact "
              "stiffness, friction or accuracy)");
        integ->stepTo(t1, t1);
      }
      q_command += omega * (integ->getTime() - t0);
    }
  }
};

PlantRun::PlantRun(const Plant& plant, const ::Eigen::VectorXd& q0)
    : impl_(std::make_unique<Impl>(*plant.impl_, q0)) {}
PlantRun::~PlantRun() = default;

PlantSample PlantRun::Sample() const {
  const Plant::Impl& p = impl_->plant;
  const State& s = impl_->getState();
  p.system.realize(s, Stage::Dynamics);  // the contact force's stage
  PlantSample out;
  out.t_s = s.getTime();
  out.q = ToEigen(s.getQ());
  out.dq = ToEigen(s.getU());
  if (!impl_->prescribed) {
    out.motor_Nm = impl_->motor_Nm;
    out.q_command = impl_->q_command;
    out.servo_saturated = impl_->saturated;
  } else {
    // The torques that keep u̇ = 0 against gravity, contact and the
    // velocity-dependent forces.
    Vector tau;
    p.matter.calcResidualForceIgnoringConstraints(
        s, p.system.getMobilityForces(s, Stage::Dynamics),
        p.system.getRigidBodyForces(s, Stage::Dynamics), Vector(s.getNU(), 0.0),
        tau);
    out.motor_Nm = ToEigen(tau);
  }
  const MobilizedBody& body = p.tool_body();
  out.p_WT = ToEigen(body.findStationLocationInGround(s, p.tool_station));
  out.v_WT = ToEigen(body.findStationVelocityInGround(s, p.tool_station));
  const Rotation R = body.getBodyRotation(s) * p.R_NT;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.R_WT(i, j) = R[i][j];
  const ToolContact c = p.contact->Read(s);
  out.f_W = c.force_W;
  out.n_W = c.n_W;
  out.depth_m = c.depth_m;
  out.depth_rate_m_per_s = c.depth_rate_m_per_s;
  out.stiffness_N_per_m = c.stiffness_N_per_m;
  return out;
}

void PlantRun::SetCommand(const ::Eigen::VectorXd& omega) {
  const Plant::Impl& p = impl_->plant;
  if (omega.size() != p.robot.num_dofs()) {
    throw std::invalid_argument(
        "PlantRun::SetCommand: omega has the wrong size");
  }
  impl_->omega = omega;
  if (impl_->prescribed) {
    Vector& u = impl_->state.updU();  // one speed per pin joint
    for (int i = 0; i < u.size(); ++i) u[i] = omega[i];
  }
}

void PlantRun::AdvanceTo(double t_s) {
  if (impl_->prescribed) {
    State& s = impl_->state;
    const double dt = t_s - s.getTime();
    if (!(dt >= 0))
      throw std::runtime_error("PlantRun::AdvanceTo: time runs back");
    Vector& q = s.updQ();  // one angle per pin joint, q̇ = u
    for (int i = 0; i < q.size(); ++i) q[i] += impl_->omega[i] * dt;
    s.setTime(t_s);  // u stays as SetCommand set it
    return;
  }
  impl_->saturated = false;  // a sample tells of the updates since the last
  try {
    impl_->AdvanceServoPlant(t_s);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("Simbody integrator failed: ") +
                             e.what());
  }
}

}  // namespace mfstudy::model
