#include "model/joint_servo.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mfstudy::model {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// Clamps each torque to its motor limit; true if one was clamped.
bool Clamp(const Eigen::VectorXd& limit, Eigen::VectorXd* tau) {
  bool clamped = false;
  for (Eigen::Index i = 0; i < limit.size(); ++i) {
    const double t = std::clamp((*tau)[i], -limit[i], limit[i]);
    clamped |= t != (*tau)[i];
    (*tau)[i] = t;
  }
  return clamped;
}

// The PI velocity loop, its integral summed at the updates and started
// where it holds the arm at rest (the brakes' hand-over). Anti-windup by
// conditional integration: a joint at its limit stops integrating the error
// that pushes it further into the limit.
class PiVelocityServo : public JointServo {
 public:
  PiVelocityServo(const ServoOptions& o, const Eigen::VectorXd& limit)
      : k_p_(kTwoPi * o.bandwidth_hz),
        k_i_dt_(k_p_ / (o.CalcIntegralTime() * o.rate_hz)),
        b_(o.setpoint_weight),
        limit_(limit) {}

  ServoOutput Update(const ServoInputs& in, const ArmDynamics& arm) override {
    if (integral_.size() == 0)
      integral_ = arm.CalcInertiaInverseTimes(arm.CalcGravityTorques());
    const Eigen::VectorXd e = in.omega - in.dq;
    const Eigen::VectorXd integral = integral_ + k_i_dt_ * e;
    ServoOutput out{
        arm.CalcInertiaTimes(k_p_ * (b_ * in.omega - in.dq) + integral), false};
    const Eigen::VectorXd wanted = out.torque_Nm;
    out.saturated = Clamp(limit_, &out.torque_Nm);
    for (Eigen::Index i = 0; i < e.size(); ++i) {
      const bool winds_up =
          out.torque_Nm[i] != wanted[i] && (e[i] > 0) == (wanted[i] > 0);
      if (!winds_up) integral_[i] = integral[i];
    }
    return out;
  }

 private:
  const double k_p_, k_i_dt_, b_;
  const Eigen::VectorXd limit_;
  Eigen::VectorXd integral_;  // [rad/s²]
};

// The PD position loop on the integrated command, gravity compensated.
class PositionServo : public JointServo {
 public:
  PositionServo(const ServoOptions& o, const Eigen::VectorXd& limit)
      : k_((kTwoPi * o.bandwidth_hz) * (kTwoPi * o.bandwidth_hz)),
        d_(2.0 * o.damping_ratio * kTwoPi * o.bandwidth_hz),
        limit_(limit) {}

  ServoOutput Update(const ServoInputs& in, const ArmDynamics& arm) override {
    ServoOutput out{arm.CalcInertiaTimes(k_ * (in.q_command - in.q) +
                                         d_ * (in.omega - in.dq)) +
                        arm.CalcGravityTorques(),
                    false};
    out.saturated = Clamp(limit_, &out.torque_Nm);
    return out;
  }

 private:
  const double k_, d_;
  const Eigen::VectorXd limit_;
};

// The proportional computed-torque velocity servo.
class ComputedTorqueServo : public JointServo {
 public:
  ComputedTorqueServo(const ServoOptions& o, const Eigen::VectorXd& limit)
      : gain_(o.gain_per_s), limit_(limit) {}

  ServoOutput Update(const ServoInputs& in, const ArmDynamics& arm) override {
    ServoOutput out{arm.CalcInverseDynamics(gain_ * (in.omega - in.dq)), false};
    out.saturated = Clamp(limit_, &out.torque_Nm);
    return out;
  }

 private:
  const double gain_;
  const Eigen::VectorXd limit_;
};

}  // namespace

std::string_view ToString(ServoKind kind) {
  switch (kind) {
    case ServoKind::kPiVelocity:
      return "pi_velocity";
    case ServoKind::kPosition:
      return "position";
    case ServoKind::kComputedTorque:
      return "computed_torque";
  }
  return "unknown";
}

double ServoOptions::CalcIntegralTime() const {
  return integral_time_s > 0 ? integral_time_s : 4.0 / (kTwoPi * bandwidth_hz);
}

bool ServoOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  // A drive updates at most at 100 kHz; below 10 Hz it is no servo.
  if (!(rate_hz >= 10 && rate_hz <= 1e5))
    return fail("rate_hz: must be in [10, 1e5]");
  // Each kind's own gains only: another kind's defaults do not bind it.
  // The sampled loop's 2π f_b per update must stay below 2 (it is unstable
  // beyond): f_b < rate / π; a fifth of that keeps a margin.
  if (kind != ServoKind::kComputedTorque &&
      !(bandwidth_hz > 0 && bandwidth_hz <= rate_hz / (5 * 3.14159265)))
    return fail("bandwidth_hz: must be > 0 and <= rate_hz / (5 π)");
  if (kind == ServoKind::kPiVelocity) {
    if (!(integral_time_s >= 0 && integral_time_s <= 1e3))
      return fail("integral_time_s: must be in [0, 1e3] (0: 4 / (2π f_b))");
    if (integral_time_s > 0 && !(integral_time_s * rate_hz >= 1))
      return fail("integral_time_s: must be at least one update (1 / rate_hz)");
    if (!(setpoint_weight >= 0 && setpoint_weight <= 1))
      return fail("setpoint_weight: must be in [0, 1]");
  }
  if (kind == ServoKind::kPosition &&
      !(damping_ratio > 0 && damping_ratio <= 10))
    return fail("damping_ratio: must be in (0, 10]");
  // K_v h <= 1: the sampled proportional loop does not overshoot.
  if (kind == ServoKind::kComputedTorque &&
      !(gain_per_s > 0 && gain_per_s <= rate_hz))
    return fail("gain_per_s: must be > 0 and <= rate_hz");
  return true;
}

std::unique_ptr<JointServo> MakeJointServo(
    const ServoOptions& options, const Eigen::VectorXd& motor_limit_Nm) {
  if (std::string error; !options.IsValid(&error))
    throw std::invalid_argument("MakeJointServo: " + error);
  switch (options.kind) {
    case ServoKind::kPiVelocity:
      return std::make_unique<PiVelocityServo>(options, motor_limit_Nm);
    case ServoKind::kPosition:
      return std::make_unique<PositionServo>(options, motor_limit_Nm);
    case ServoKind::kComputedTorque:
      return std::make_unique<ComputedTorqueServo>(options, motor_limit_Nm);
  }
  throw std::invalid_argument("MakeJointServo: unknown kind");
}

}  // namespace mfstudy::model
