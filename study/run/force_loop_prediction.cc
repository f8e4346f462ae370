#include "study/run/force_loop_prediction.h"

#include <cmath>

#include "control/force_loop_model.h"
#include "model/kinematics.h"
#include "model/plant.h"
#include "study/config/surface_config.h"

namespace mfstudy::study {
namespace {

constexpr int kMaxModelledDelayTicks = 50;

// What the model needs of the run, or nullopt where it does not model it.
std::optional<control::ForceLoopOptions> MakeLoopOptions(const RunConfig& cfg) {
  const model::PlantOptions& plant = cfg.plant;
  const model::ContactParams& law = plant.contact;
  const bool spring =
      law.law == model::ContactLaw::kLinear ||
      (law.law == model::ContactLaw::kKelvinVoigt && law.damping_Ns_per_m == 0);
  const bool servo = plant.tracking == model::Tracking::kServo;
  if (!spring || !law.stiffness_schedule.empty() ||
      !law.stiffness_regions.empty() ||
      (servo && plant.servo.kind != model::ServoKind::kPiVelocity))
    return std::nullopt;
  control::ForceLoopOptions o;
  o.gain_k_per_s = cfg.gains.k;
  o.tick_s = cfg.tick_s();
  o.delay_ticks = cfg.delay.command_ticks + cfg.delay.measurement_ticks;
  // The loop's matrix has a row per tick of delay, and the critical ratio
  // takes some 200 eigen-decompositions of it: beyond this it would cost
  // more than the run.
  if (o.delay_ticks > kMaxModelledDelayTicks) return std::nullopt;
  o.filter_cutoff_hz = cfg.sensors.force_cutoff_hz;
  if (servo) {
    const model::RobotModel& robot = cfg.robot_model();
    const auto surface = MakeSurface(cfg.surface);
    const model::ChainPose pose = model::CalcChainPose(robot, cfg.q0);
    const Eigen::Vector3d n = surface->Project(pose.X_WT.translation()).n_W;
    const Eigen::VectorXd j_n = model::CalcToolJacobian3(pose).transpose() * n;
    const model::Plant arm(robot, surface, plant);
    const double inverse_mass =
        j_n.dot(arm.CalcMassMatrix(cfg.q0).ldlt().solve(j_n));
    o.servo = true;
    o.servo_loop = {plant.servo.rate_hz, plant.servo.bandwidth_hz,
                    plant.servo.CalcIntegralTime(), plant.servo.setpoint_weight,
                    std::sqrt(law.stiffness_N_per_m * inverse_mass)};
  }
  if (!o.IsValid()) return std::nullopt;
  return o;
}

}  // namespace

std::optional<ForceStabilityMetrics::Prediction> PredictForceLoop(
    const RunConfig& cfg) {
  const std::optional<control::ForceLoopOptions> o = MakeLoopOptions(cfg);
  if (!o) return std::nullopt;
  ForceStabilityMetrics::Prediction p;
  p.ratio = cfg.plant.contact.stiffness_N_per_m / cfg.controller.k_f_N_per_m;
  p.root_radius = control::CalcRootRadius(*o, p.ratio);
  p.growth_rate_per_s = std::log(p.root_radius) / o->tick_s;
  p.critical_ratio = control::CalcCriticalRatio(*o);
  if (o->servo)
    p.contact_frequency_rad_per_s = o->servo_loop.contact_frequency_rad_per_s;
  return p;
}

}  // namespace mfstudy::study
