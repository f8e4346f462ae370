#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "model/contact_law.h"
#include "model/joint_servo.h"
#include "model/robot_model.h"
#include "surfaces/surface.h"

namespace mfstudy::model {

/// How the joints follow the commanded ω between control ticks.
enum class Tracking {
  /// Ideal: the joints move at exactly the commanded speeds, as the paper
  /// assumes.
  kPrescribed,
  /// The arm's dynamics integrated, driven by a joint servo (ServoKind)
  /// within the motor torque limits.
  kServo,
};
/// "prescribed", "servo": the study key `plant.tracking`.
std::string_view ToString(Tracking tracking);

/// Which simulator integrates the arm. Simbody is the project's engine;
/// MuJoCo is there to check it (docs/engines.md).
enum class Engine { kSimbody, kMujoco };
inline constexpr std::array<Engine, 2> kEngines = {Engine::kSimbody,
                                                   Engine::kMujoco};
/// "simbody", "mujoco": the study key `plant.engine`.
std::string_view ToString(Engine engine);
/// The engine `name` (as ToString spells it); nullopt for any other name.
std::optional<Engine> ParseEngine(std::string_view name);
/// Whether this build has the engine (MuJoCo is optional).
bool IsAvailable(Engine engine);

/// Whose contact a MuJoCo plant uses.
enum class MujocoContact {
  /// The study's contact law on the tool point, applied as an external force
  /// at every step with MuJoCo's own contacts off: the engines then differ
  /// only in the arm's dynamics and their integration.
  kLaw,
  /// MuJoCo's soft contact between a sphere at the tool point and the
  /// surface as a MuJoCo geom, its parameters mapped from the study's
  /// stiffness and damping through the arm's effective mass.
  kNative,
};
inline constexpr std::array<MujocoContact, 2> kMujocoContacts = {
    MujocoContact::kLaw, MujocoContact::kNative};
/// "law", "native": the study key `plant.mujoco.contact`.
std::string_view ToString(MujocoContact contact);
/// The radius of the native contact's tool sphere [m]; the surface's geom is
/// moved into the material by it, so the sphere touches it when the tool
/// point touches the surface.
inline constexpr double kMujocoToolRadius_m = 0.005;

/// How Simbody integrates a servo plant between the servo's updates.
enum class IntegratorKind {
  /// Fixed steps of one servo period (Simbody's SemiExplicitEuler): one
  /// evaluation of the dynamics per update, as a physics engine steps.
  kSemiExplicitEuler,
  /// Error-controlled RungeKuttaMerson at `integrator_accuracy`.
  kRungeKuttaMerson,
};
inline constexpr std::array<IntegratorKind, 2> kIntegratorKinds = {
    IntegratorKind::kSemiExplicitEuler, IntegratorKind::kRungeKuttaMerson};
/// "semi_explicit_euler", "runge_kutta_merson": `plant.integrator`.
std::string_view ToString(IntegratorKind kind);

/// The joints' friction, τ_f = −b θ̇ − F_c θ̇ / √(θ̇² + v_s²) per joint.
struct JointFriction {
  /// b [N m s/rad] and F_c [N m], one per joint; empty: the URDF's
  /// `<dynamics damping friction>` (0 where it gives none).
  Eigen::VectorXd viscous_Nms_per_rad, coulomb_Nm;
  /// v_s [rad/s]: below it the Coulomb torque fades linearly to 0.
  double regularization_rad_per_s{0.01};
};

/// `friction` with each empty vector filled from the URDF's
/// `<dynamics damping friction>` of `robot`'s joints (0 where it gives none):
/// the friction every engine applies.
JointFriction ResolveJointFriction(const JointFriction& friction,
                                   const RobotModel& robot);

struct PlantOptions {
  Tracking tracking{Tracking::kPrescribed};
  Engine engine{Engine::kSimbody};
  /// The MuJoCo plant's contact (engine kMujoco only).
  MujocoContact mujoco_contact{MujocoContact::kLaw};
  /// The servo plant's joint controller.
  ServoOptions servo;
  /// Servo torque limits [N m], size n (empty: none).
  Eigen::VectorXd motor_limit_Nm;
  JointFriction friction;
  /// Each joint's rotor inertia reflected through its gear [kg m²] (MuJoCo's
  /// "armature"), added to the diagonal of M(q); size n, or empty: none.
  /// Simbody has no rotor inertia: its plant applies −A θ̈, θ̈ from M + A,
  /// as a joint torque at each step's start, which is exact for the
  /// semi-explicit Euler step (docs/dynamics.md).
  Eigen::VectorXd armature_kg_m2;
  /// Gravity [m/s²].
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};
  ContactParams contact;
  IntegratorKind integrator{IntegratorKind::kSemiExplicitEuler};
  /// RungeKuttaMerson relative accuracy, in (0, 1e-2].
  double integrator_accuracy{1e-6};

  /// Whether a joint has a rotor inertia.
  bool HasArmature() const {
    return armature_kg_m2.size() > 0 && armature_kg_m2.maxCoeff() > 0;
  }

  /// Ceres-style check, used by the study reader and by the Plant: false with
  /// "key: rule" in *error (the study file's key under `plant`). `num_dofs`
  /// sizes motor_limit_Nm (empty is allowed).
  bool IsValid(int num_dofs, std::string* error) const;
};

/// What the sensors read at one instant.
struct PlantSample {
  double t_s{};
  Eigen::VectorXd q, dq;     ///< joint angles [rad], speeds [rad/s]
  Eigen::VectorXd motor_Nm;  ///< joint torques the motors apply
  /// The servo plant's integrated command q0 + ∫ω dt [rad] (empty when
  /// prescribed: there q is it).
  Eigen::VectorXd q_command;
  /// Whether a servo update since the last sample clamped a motor.
  bool servo_saturated{false};
  Eigen::Vector3d p_WT, v_WT;   ///< tool point position [m] and velocity [m/s]
  Eigen::Matrix3d R_WT;         ///< tool frame orientation
  Eigen::Vector3d f_W;          ///< contact force on the tool [N]
  Eigen::Vector3d n_W;          ///< outward surface normal at the closest point
  double depth_m{};             ///< penetration δ (> 0 in contact)
  double depth_rate_m_per_s{};  ///< δ̇
  /// The material's stiffness at the contact point now (0 out of contact).
  double stiffness_N_per_m{};
};

/// One simulation of a plant, whichever engine runs it: what the run loop
/// sees of the arm.
class PlantSimulation {
 public:
  virtual ~PlantSimulation() = default;
  /// Sensor readings at the current time.
  virtual PlantSample Sample() const = 0;
  /// Joint velocity command ω [rad/s], held until the next call.
  virtual void SetCommand(const Eigen::VectorXd& omega) = 0;
  /// Integrates to time t_s.
  /// @throws std::runtime_error if the engine fails or the step budget of
  ///         one call is exhausted (the plant is too stiff).
  virtual void AdvanceTo(double t_s) = 0;
};

/// The plant `options` describe, on their engine, started at rest in q0.
/// @throws std::invalid_argument on inconsistent options or an engine this
///         build lacks; std::runtime_error if the engine refuses the model.
std::unique_ptr<PlantSimulation> StartPlant(
    const RobotModel& robot, std::shared_ptr<const surfaces::Surface> surface,
    const PlantOptions& options, const Eigen::VectorXd& q0);

/// The Simbody multibody plant of a robot pressing on a surface. Immutable
/// once built; each PlantRun holds its own Simbody State and integrator.
class Plant {
 public:
  /// @throws std::invalid_argument on inconsistent options.
  Plant(const RobotModel& robot,
        std::shared_ptr<const surfaces::Surface> surface,
        const PlantOptions& options);
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  const RobotModel& robot() const;
  const PlantOptions& options() const;

  /// Simbody's own station Jacobian of the tool point (3 × n), to check
  /// ours against.
  Eigen::MatrixXd CalcSimbodyStationJacobian(const Eigen::VectorXd& q) const;
  /// Simbody's own tool point location in W.
  Eigen::Vector3d CalcSimbodyToolPosition(const Eigen::VectorXd& q) const;

  /// The arm's rigid-body dynamics as Simbody computes them, with the
  /// plant's gravity and no contact, servo or other force: to check them
  /// against an independent implementation. The mass matrix M(q) (n × n),
  /// with the rotors' inertia on its diagonal where the options give them
  /// (M + A; the inverse dynamics below add A θ̈ too).
  Eigen::MatrixXd CalcMassMatrix(const Eigen::VectorXd& q) const;
  /// The joint torques τ = M(q) θ̈ + c(q, θ̇) + g(q) [N m] that give the
  /// accelerations θ̈ at (q, θ̇): inverse dynamics (θ̈ = 0: the Coriolis,
  /// centrifugal and gravity torques; θ̇ = θ̈ = 0: gravity's).
  Eigen::VectorXd CalcInverseDynamics(const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& dq,
                                      const Eigen::VectorXd& ddq) const;

  struct Impl;

 private:
  friend class PlantRun;
  std::unique_ptr<Impl> impl_;
};

/// One simulation of a Plant from an initial configuration at rest.
class PlantRun : public PlantSimulation {
 public:
  PlantRun(const Plant& plant, const Eigen::VectorXd& q0);
  ~PlantRun() override;
  PlantRun(const PlantRun&) = delete;
  PlantRun& operator=(const PlantRun&) = delete;

  PlantSample Sample() const override;
  void SetCommand(const Eigen::VectorXd& omega) override;
  /// @throws std::runtime_error if the integrator fails or needs more than
  ///         10⁴ steps for it (the plant is too stiff).
  void AdvanceTo(double t_s) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mfstudy::model
