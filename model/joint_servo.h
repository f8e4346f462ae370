#pragma once

// The joint-level controllers between a velocity command and the motors:
// one interface, one type per kind, a factory. They run at their own rate
// and hold their torques in between (zero-order hold); the plant samples the
// arm for them. Eigen only: what a servo needs of the arm's dynamics it asks
// through ArmDynamics.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <string_view>

namespace mfstudy::model {

/// Which joint controller turns the command ω into motor torques.
enum class ServoKind {
  /// PI velocity loop, the interface of velocity-commanded arms:
  /// τ = M(q) [K_p (b ω − θ̇) + K_i ∫(ω − θ̇) dt], K_p = 2π f_b, K_i = K_p/T_i,
  /// b the setpoint weight; the integral takes up gravity, friction and
  /// contact.
  kPiVelocity,
  /// PD position loop on the integrated command q_c = q0 + ∫ω dt, with
  /// gravity compensation, the interface of position-commanded arms:
  /// τ = M(q) [ω_n² (q_c − q) + 2 ζ ω_n (ω − θ̇)] + g(q), ω_n = 2π f_b.
  kPosition,
  /// The proportional computed-torque velocity servo
  /// τ = M(q) K_v (ω − θ̇) + c(q, θ̇) + g(q): it has no integral action, so in
  /// contact it keeps a velocity error M⁻¹ τ_contact / K_v.
  kComputedTorque,
};
inline constexpr std::array<ServoKind, 3> kServoKinds = {
    ServoKind::kPiVelocity, ServoKind::kPosition, ServoKind::kComputedTorque};
/// "pi_velocity", "position", "computed_torque": the study key
/// `plant.servo.kind`.
std::string_view ToString(ServoKind kind);

/// The servo's settings; the study block `plant.servo` (docs/dynamics.md).
struct ServoOptions {
  ServoKind kind{ServoKind::kPiVelocity};
  /// Update rate [Hz]: the torque is recomputed every 1/rate_hz and held.
  /// 1 kHz: the rate of the joint interfaces arms offer a controller (their
  /// drives' inner current loops run faster); each update costs the plant
  /// an integrator restart (docs/dynamics.md).
  double rate_hz{1000.0};
  /// pi_velocity and position: the loop's bandwidth f_b [Hz]. Both loops
  /// scale their gains by the arm's mass matrix M(q) at each update, so each
  /// joint's loop has this bandwidth in every pose: the shipped arms have no
  /// gears, and a loop per joint with fixed gains on them is coupled through
  /// M(q) (and unstable on the planar arm) where a geared arm's
  /// rotor inertia would decouple it.
  double bandwidth_hz{40.0};
  /// pi_velocity: the integral time T_i [s]; 0 gives 4 / (2π f_b), where the
  /// PI loop on an inertia is critically damped.
  double integral_time_s{0.0};
  /// pi_velocity: the setpoint weight b in [0, 1] of the proportional term.
  /// 1 is the textbook PI loop, whose zero makes a step overshoot by 13.5 %
  /// (T_i = 4/(2π f_b)); 0 (an I-P loop) takes the zero out: no overshoot,
  /// a slower rise.
  double setpoint_weight{1.0};
  /// position: the damping ratio ζ.
  double damping_ratio{1.0};
  /// computed_torque: K_v [1/s].
  double gain_per_s{100.0};

  /// The integral time T_i the PI loop uses.
  double CalcIntegralTime() const;
  /// Ceres-style check: false with "key: rule" in *error (the key under
  /// `plant.servo`).
  bool IsValid(std::string* error) const;
};

/// What a servo may ask of the arm at the state it sampled.
class ArmDynamics {
 public:
  virtual ~ArmDynamics() = default;
  /// g(q): the torques that hold the arm still against gravity [N m].
  virtual Eigen::VectorXd CalcGravityTorques() const = 0;
  /// M(q) a [N m] for joint accelerations a [rad/s²].
  virtual Eigen::VectorXd CalcInertiaTimes(const Eigen::VectorXd& a) const = 0;
  /// M(q)⁻¹ τ [rad/s²].
  virtual Eigen::VectorXd CalcInertiaInverseTimes(
      const Eigen::VectorXd& tau) const = 0;
  /// M(q) θ̈ + c(q, θ̇) + g(q) [N m]: the torques that give θ̈.
  virtual Eigen::VectorXd CalcInverseDynamics(
      const Eigen::VectorXd& ddq) const = 0;
};

/// One servo update's inputs, as the drive reads them.
struct ServoInputs {
  const Eigen::VectorXd& q;          ///< joint angles [rad]
  const Eigen::VectorXd& dq;         ///< joint speeds [rad/s]
  const Eigen::VectorXd& omega;      ///< the command held now [rad/s]
  const Eigen::VectorXd& q_command;  ///< q0 + ∫ω dt [rad]
};

/// One update's output.
struct ServoOutput {
  Eigen::VectorXd torque_Nm;  ///< held until the next update, within limits
  bool saturated{false};      ///< a joint's torque was clamped to its limit
};

/// A joint servo with its state (a PI loop's integral). One per run; its
/// first update is at the start, the arm at rest.
class JointServo {
 public:
  virtual ~JointServo() = default;
  /// The torques for the next 1/rate_hz.
  virtual ServoOutput Update(const ServoInputs& in, const ArmDynamics& arm) = 0;
};

/// The servo `options` describe, within the symmetric `motor_limit_Nm`
/// (empty: none). @throws std::invalid_argument if !options.IsValid.
std::unique_ptr<JointServo> MakeJointServo(
    const ServoOptions& options, const Eigen::VectorXd& motor_limit_Nm);

}  // namespace mfstudy::model
