#include "study/runner.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>

#include "control/jmpi_controller.h"
#include "control/motion_force_qp.h"
#include "control/rnn_solver.h"
#include "model/kinematics.h"
#include "model/plant.h"
#include "study/qp_certificate.h"

namespace mfstudy::study {
namespace {

std::shared_ptr<const surfaces::Surface> MakeSurface(const SurfaceConfig& cfg) {
  if (cfg.type == "mesh")
    return surfaces::LoadMeshSurface(cfg.mesh_path, cfg.require_closed);
  if (cfg.type == "cylinder")
    return surfaces::MakeCylinderSurface(cfg.cylinder);
  return surfaces::MakePlaneSurface(cfg.plane);
}

// Tool frame S_t in task components: rows = tangents, then the outward normal.
Eigen::MatrixXd CalcTaskToolFrame(const model::RobotModel& robot,
                                  const surfaces::Surface& surface,
                                  const Eigen::Vector3d& p_W) {
  if (robot.task_space() == model::TaskSpace::kXYZ)
    return surface.CalcToolFrame(p_W);
  const Eigen::Vector2d n = surface.Project(p_W).n_W.head<2>().normalized();
  Eigen::MatrixXd S(2, 2);
  S << n.y(), -n.x(), n.x(), n.y();
  return S;
}

// The polyline through the waypoints at arc length s (clamped to its ends).
Eigen::VectorXd WalkPolyline(const std::vector<Eigen::VectorXd>& pts,
                             double s) {
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double len = (pts[i + 1] - pts[i]).norm();
    if (s <= len || i + 2 == pts.size()) {
      const double u = len > 0 ? std::clamp(s / len, 0.0, 1.0) : 0.0;
      return pts[i] + u * (pts[i + 1] - pts[i]);
    }
    s -= len;
  }
  return pts.back();
}

// The path point at time t projected onto the surface, with the normal there.
std::pair<Eigen::VectorXd, Eigen::Vector3d> CalcSurfacePathPoint(
    const ReferenceConfig& ref, const model::RobotModel& robot,
    const surfaces::Surface& surface, double t) {
  const double s = ref.speed_m_per_s * std::max(0.0, t - ref.start_s);
  const Eigen::Vector3d p =
      model::TaskToWorld(robot, WalkPolyline(ref.waypoints, s));
  const surfaces::SurfaceProjection proj = surface.Project(p);
  return {model::WorldToTask(robot, proj.p_WC), proj.n_W};
}

// x_d(t), ẋ_d(t), F_d(t), Ḟ_d(t) of the reference types in config.h.
control::TaskReference CalcReference(const ReferenceConfig& ref,
                                     const model::RobotModel& robot,
                                     const surfaces::Surface& surface,
                                     double t) {
  control::TaskReference r;
  if (ref.type == "surface_path") {
    // Central differences over ±0.5 ms for the rates: the projected path has
    // no closed form on a mesh.
    const double h = 5e-4;
    const auto [x, n] = CalcSurfacePathPoint(ref, robot, surface, t);
    const auto [xp, np] = CalcSurfacePathPoint(ref, robot, surface, t + h);
    const auto [xm, nm] =
        CalcSurfacePathPoint(ref, robot, surface, std::max(0.0, t - h));
    const double span = t + h - std::max(0.0, t - h);
    r.x_d = x;
    r.xdot_d = (xp - xm) / span;
    r.F_d = -ref.force_N * model::WorldToTask(robot, n);
    r.Fdot_d = -ref.force_N *
               model::WorldToTask(robot, Eigen::Vector3d((np - nm) / span));
    r.z_d = -n;
  } else if (ref.type == "fixed_point") {
    const Eigen::Index m = ref.x_d.size();
    const double a = ref.force_amplitude, w = ref.force_omega_rad_per_s;
    r = {ref.x_d, Eigen::VectorXd::Zero(m), ref.F_d * (1 + a * std::sin(w * t)),
         ref.F_d * (a * w * std::cos(w * t))};
  } else if (ref.type == "trajectory") {
    const double w = ref.omega_rad_per_s;
    r.x_d = ref.center + ref.cos_amplitude * std::cos(w * t) +
            ref.sin_amplitude * std::sin(w * t);
    r.xdot_d = w * (-ref.cos_amplitude * std::sin(w * t) +
                    ref.sin_amplitude * std::cos(w * t));
    r.F_d = ref.F_d;
    r.Fdot_d = Eigen::VectorXd::Zero(ref.F_d.size());
  } else {  // arc
    const double T = ref.move_s, u = std::min(t, T);
    const double dphi = ref.phi_end_rad - ref.phi_start_rad;
    const double phi =
        ref.phi_start_rad + dphi * 0.5 * (1 - std::cos(M_PI * u / T));
    const double phidot =
        t < T ? dphi * 0.5 * M_PI / T * std::sin(M_PI * u / T) : 0.0;
    const Eigen::Index m = ref.center.size();
    Eigen::VectorXd radial = Eigen::VectorXd::Zero(m),
                    tangent = Eigen::VectorXd::Zero(m);
    radial.head(2) << std::cos(phi), std::sin(phi);
    tangent.head(2) << -std::sin(phi), std::cos(phi);
    r.x_d = ref.center + ref.radius_m * radial;
    r.xdot_d = ref.radius_m * phidot * tangent;
    r.F_d = -ref.force_N * radial;
    r.Fdot_d = -ref.force_N * phidot * tangent;
  }
  return r;
}

// What one controller tick produced.
struct TickControl {
  Eigen::VectorXd omega;
  control::RnnState next_state;
  control::SolveStatus status{control::SolveStatus::kConverged};
  std::string message;
  double kkt_residual{};
  int iterations{};
  bool bounds_repaired{false};
  double damping{};
};

TickControl RunController(const ControllerConfig& c,
                          const control::VelocityQp& qp,
                          const control::RnnState& state, double tick_s) {
  TickControl out;
  if (c.variant == Variant::kJmpi) {
    const control::JmpiResult j = control::CalcJmpiCommand(qp, c.jmpi);
    out.omega = j.omega;
    out.next_state = state;
    out.damping = j.damping;
    out.status = j.omega.allFinite() ? control::SolveStatus::kConverged
                                     : control::SolveStatus::kNonFinite;
    if (!j.omega.allFinite()) out.omega = Eigen::VectorXd::Zero(qp.num_dofs());
    return out;
  }
  control::RnnResult r;
  if (c.mode == RnnMode::kContinuous) {
    const double substep = c.max_substep_s > 0 ? c.max_substep_s : tick_s;
    const control::RnnFlow flow =
        control::IntegrateRnnExactly(qp, state, c.eps_s, tick_s, substep);
    out.omega =
        flow.omega_mean;  // the held command that moves the joints by ∫ω dt
    out.next_state = flow.state;
    out.status = flow.status;
    out.iterations = flow.region_changes;
    out.kkt_residual = control::CalcKktResidual(qp, flow.state);
    return out;
  }
  if (c.mode == RnnMode::kSampled) {
    // Implicit network updates of Δt = tick/updates (μ = ε/Δt), the state
    // carried over; the command is the network's ω after the last update.
    r.state = state;
    const double mu = c.eps_s / (tick_s / c.updates_per_tick);
    for (int u = 0; u < c.updates_per_tick; ++u) {
      const control::RnnResult step =
          control::StepRnnImplicit(qp, r.state, mu, c.rnn);
      r.state = step.state;
      r.summary.iterations += step.summary.iterations;
      r.summary.bounds_repaired |= step.summary.bounds_repaired;
      r.summary.status = step.summary.status;
      r.summary.message = step.summary.message;
      if (step.summary.status != control::SolveStatus::kConverged) break;
    }
    r.summary.kkt_residual = control::CalcKktResidual(qp, r.state);
  } else {
    r = control::SolveRnnEquilibrium(qp, state, c.rnn);
  }
  out.omega = r.state.omega;
  out.next_state = r.state;
  out.status = r.summary.status;
  out.message = r.summary.message;
  out.kkt_residual = r.summary.kkt_residual;
  out.iterations = r.summary.iterations;
  out.bounds_repaired = r.summary.bounds_repaired;
  return out;
}

// One sensor channel: quantise(true + bias + N(0, σ²)).
double Measure(double truth, double noise, double bias, double quantum,
               std::mt19937_64* rng) {
  double v = truth + bias;
  if (noise > 0) v += std::normal_distribution<double>(0.0, noise)(*rng);
  return quantum > 0 ? quantum * std::round(v / quantum) : v;
}

}  // namespace

RunOutcome ExecuteRun(const RunConfig& cfg, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  RunOutcome out;
  const model::RobotModel robot = model::RobotModel::LoadUrdf(
      cfg.robot.urdf_path, cfg.robot.tool_link, cfg.robot.task_space);
  const int n = robot.num_dofs();
  const std::shared_ptr<const surfaces::Surface> surface =
      MakeSurface(cfg.surface);
  const model::Plant plant(robot, surface, cfg.plant);
  model::PlantRun sim(plant, cfg.q0);

  ControllerConfig controller = cfg.controller;
  // JMPI pseudo-inverts the rows: give it the m independent ones.
  if (controller.variant == Variant::kJmpi)
    controller.formulation.rows = control::Formulation::kConditioned;
  // Sized by the first tick's QP (the solvers resize a state that does not
  // fit).
  control::RnnState rnn = control::RnnState::Zero(n, 0);
  const double dt = 1.0 / cfg.control_rate_hz;
  const long num_ticks = std::lround(cfg.duration_s * cfg.control_rate_hz);
  out.log.num_dofs = n;
  out.log.ticks.reserve(num_ticks + 1);
  std::map<std::string, long> counts;
  double kkt_max = 0.0, gap_max = 0.0,
         g_max = -std::numeric_limits<double>::infinity();
  long iterations = 0, repaired = 0, outside = 0, exact_infeasible = 0;

  std::mt19937_64 rng(cfg.seed);  // every draw of the run comes from its seed
  const SensorConfig& sensors = cfg.sensors;
  for (long k = 0; k <= num_ticks; ++k) {
    const double t = k * dt;
    const model::PlantSample s = sim.Sample();
    // What the controller sees: encoders and force sensor, as configured.
    Eigen::VectorXd q_meas = s.q;
    for (int i = 0; i < n; ++i)
      q_meas[i] =
          Measure(s.q[i], sensors.encoder_noise_rad, sensors.encoder_bias_rad,
                  sensors.encoder_quantization_rad, &rng);
    Eigen::Vector3d f_meas = s.f_W;
    for (int i = 0; i < 3; ++i)
      f_meas[i] = Measure(s.f_W[i], sensors.force_noise_N, sensors.force_bias_N,
                          sensors.force_quantization_N, &rng);
    const model::ChainPose pose = model::CalcChainPose(robot, q_meas);
    const Eigen::Vector3d p_W = pose.X_WT.translation();
    control::TaskReference ref =
        CalcReference(cfg.reference, robot, *surface, t);
    if (cfg.reference.type != "surface_path") ref.z_d = cfg.orientation.z_d;

    control::TaskState task;
    task.q = q_meas;
    task.x = model::WorldToTask(robot, p_W);
    task.J = model::CalcToolJacobian3(pose).topRows(robot.task_dim());
    task.H = model::CalcTorqueHessian(robot, pose, ref.F_d);
    task.F = -model::WorldToTask(
        robot, f_meas);  // the tool's force on the environment, as sensed
    task.S_t = CalcTaskToolFrame(robot, *surface, p_W);
    if (cfg.orientation.enabled) {
      task.J_w = model::CalcToolAngularJacobian(pose);
      task.z_tool = pose.X_WT.linear().col(2);
    }

    control::Gains gains = cfg.gains;
    gains.k_orientation = cfg.orientation.gain_per_s;
    control::VelocityQp qp =
        control::MakeVelocityQp(task, ref, gains, cfg.bounds,
                                controller.k_f_N_per_m, controller.formulation);
    const TickControl ctl = RunController(controller, qp, rnn, dt);
    rnn = ctl.next_state;
    const std::string status(control::ToString(ctl.status));
    ++counts[status];
    repaired += ctl.bounds_repaired;
    iterations += ctl.iterations;
    if (ctl.status != control::SolveStatus::kNonFinite)
      kkt_max = std::max(kkt_max, ctl.kkt_residual);

    TickRecord rec;
    rec.rnn_gap = std::numeric_limits<double>::quiet_NaN();
    if (controller.certify && controller.variant != Variant::kJmpi) {
      control::RepairBounds(&qp);
      const ExactQpSolution exact = SolveQpExactly(qp);
      if (exact.status == ExactQpSolution::Status::kOptimal) {
        rec.rnn_gap = (ctl.omega - exact.omega).lpNorm<Eigen::Infinity>();
        gap_max = std::max(gap_max, rec.rnn_gap);
      } else {
        ++exact_infeasible;
      }
    }
    rec.g_max = (qp.G * ctl.omega - qp.h).maxCoeff();
    if (controller.variant != Variant::kJmpi)
      g_max = std::max(g_max, rec.g_max);
    outside += ((ctl.omega.array() < qp.w_min.array()) ||
                (ctl.omega.array() > qp.w_max.array()))
                   .any();
    rec.t_s = t;
    rec.q = s.q;
    rec.w = ctl.omega;
    rec.dq = s.dq;
    rec.p_W = s.p_WT;
    rec.f_W = s.f_W;
    rec.depth_m = std::max(0.0, s.depth_m);
    rec.force_N = f_meas.dot(s.n_W);  // the force sensor's normal reading
    rec.depth_rate_m_per_s = s.depth_m > 0 ? s.depth_rate_m_per_s : 0.0;
    // The log and the metrics use the plant's truth, not the sensed values.
    const bool sensed = q_meas != s.q || f_meas != s.f_W;
    const model::ChainPose true_pose =
        sensed ? model::CalcChainPose(robot, s.q) : pose;
    const Eigen::MatrixXd J_true =
        model::CalcToolJacobian3(true_pose).topRows(robot.task_dim());
    const Eigen::VectorXd x_true =
        model::WorldToTask(robot, true_pose.X_WT.translation());
    const Eigen::VectorXd F_true = -model::WorldToTask(robot, s.f_W);
    rec.tau = J_true.transpose() * F_true;
    rec.motor = s.motor_Nm;
    rec.position_error_m =
        (control::CalcMotionSelector(task.S_t) * (x_true - ref.x_d)).norm();
    rec.force_error_N = (F_true - ref.F_d).norm();
    const Eigen::VectorXd n_task =
        task.S_t.row(task.S_t.rows() - 1).transpose();
    rec.normal_force_error_N = std::abs(n_task.dot(F_true - ref.F_d));
    rec.force_desired_N = -n_task.dot(ref.F_d);
    rec.tau_norm_Nm = rec.tau.norm();
    rec.orientation_error_rad = cfg.orientation.enabled
                                    ? control::CalcOrientationError(task, ref)
                                    : 0.0;
    rec.solver_status = status;
    rec.kkt_residual = ctl.kkt_residual;
    rec.iterations = ctl.iterations;
    rec.damping = ctl.damping;
    out.log.ticks.push_back(std::move(rec));
    if (ctl.status != control::SolveStatus::kConverged && out.message.empty()) {
      out.message =
          "t = " + std::to_string(t) + " s: " + status + " " + ctl.message;
    }
    if (k == num_ticks) break;
    try {
      sim.SetCommand(ctl.omega);
      sim.AdvanceTo((k + 1) * dt);
    } catch (const std::exception& e) {
      out.status = "failed";
      out.message = "t = " + std::to_string(t) + " s: " + e.what();
      break;
    }
    if (progress && k % 2000 == 0) progress(t, cfg.duration_s);
  }
  if (out.status != "failed" &&
      counts["converged"] != static_cast<long>(out.log.ticks.size()))
    out.status = "degraded";
  nlohmann::json status_counts = nlohmann::json::object();
  for (const auto& [name, c] : counts)
    if (c > 0) status_counts[name] = c;
  out.solver = {
      {"ticks", out.log.ticks.size()},
      {"status_counts", status_counts},
      {"kkt_residual_max", kkt_max},
      {"bounds_repaired_ticks", repaired},
      {"command_outside_bounds_ticks", outside},
      {"newton_iterations_mean",
       out.log.ticks.empty() ? 0.0
                             : double(iterations) / out.log.ticks.size()}};
  if (controller.variant == Variant::kJmpi) {
    out.solver["solver"] = "jmpi";
  } else {
    out.solver["solver"] = "rnn_" + controller.mode_name;
    out.solver["g_max"] = g_max;
    if (controller.certify) {
      out.solver["rnn_gap_max"] = gap_max;
      out.solver["exact_infeasible_ticks"] = exact_infeasible;
    }
  }
  out.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return out;
}

nlohmann::json CalcRunMetrics(const RunConfig& cfg, const RunOutcome& out) {
  const std::vector<TickRecord>& ticks = out.log.ticks;
  nlohmann::json m;
  const double tol = 1e-9;  // the threshold for a limit violation
  long v_pos = 0, v_vel = 0, v_tau = 0;
  double j_tau = 0.0, sum_tau = 0.0, max_pos = 0.0, max_force = 0.0,
         max_orient = 0.0, max_normal_force = 0.0;
  double first_contact = -1.0;
  const double t_end = ticks.empty() ? 0.0 : ticks.back().t_s;
  double steady_sum = 0.0;
  long steady_count = 0;
  // Chattering: total variation of the command, over the run and after
  // settle_s, and how often a joint's command reverses direction after
  // settle_s.
  double tv = 0.0, tv_settled = 0.0;
  long reversals = 0;
  for (size_t k = 0; k < ticks.size(); ++k) {
    const TickRecord& r = ticks[k];
    const control::JointBounds& b = cfg.bounds;
    v_pos += ((r.q.array() < b.q_min.array() - tol) ||
              (r.q.array() > b.q_max.array() + tol))
                 .any();
    v_vel += ((r.dq.array() < b.dq_min.array() - tol) ||
              (r.dq.array() > b.dq_max.array() + tol))
                 .any();
    v_tau += ((r.tau.array() < b.tau_min.array() - tol) ||
              (r.tau.array() > b.tau_max.array() + tol))
                 .any();
    sum_tau += r.tau_norm_Nm;
    if (k > 0) {
      const TickRecord& prev = ticks[k - 1];
      j_tau += 0.5 * (r.tau_norm_Nm + prev.tau_norm_Nm) * (r.t_s - prev.t_s);
      const double step = (r.w - prev.w).lpNorm<1>();
      tv += step;
      if (r.t_s > cfg.settle_s) {
        tv_settled += step;
        if (k > 1) {
          const Eigen::ArrayXd d1 = (r.w - prev.w).array(),
                               d0 = (prev.w - ticks[k - 2].w).array();
          // A reversal counts only above round-off (1e-9 rad/s per tick).
          reversals +=
              ((d1 * d0 < 0) && (d1.abs() > 1e-9) && (d0.abs() > 1e-9)).count();
        }
      }
    }
    if (r.t_s >= cfg.settle_s) {
      max_pos = std::max(max_pos, r.position_error_m);
      max_force = std::max(max_force, r.force_error_N);
      max_normal_force = std::max(max_normal_force, r.normal_force_error_N);
      max_orient = std::max(max_orient, r.orientation_error_rad);
    }
    if (first_contact < 0 && r.depth_m > 0) first_contact = r.t_s;
    if (r.t_s >= 0.9 * cfg.duration_s) {
      steady_sum += r.tau_norm_Nm;
      ++steady_count;
    }
  }
  const double settled_s = std::max(1e-12, t_end - cfg.settle_s);
  m["steady_tau_norm_Nm"] = steady_count ? steady_sum / steady_count : 0.0;
  m["mean_tau_norm_Nm"] = ticks.empty() ? 0.0 : sum_tau / ticks.size();
  m["J_tau_Nms"] = j_tau;
  m["max_position_error_m"] = max_pos;
  m["max_force_error_N"] = max_force;
  m["max_normal_force_error_N"] = max_normal_force;
  if (cfg.orientation.enabled) m["max_orientation_error_rad"] = max_orient;
  m["first_contact_s"] =
      first_contact >= 0 ? nlohmann::json(first_contact) : nlohmann::json();
  m["violations"] = {{"joint_position", v_pos},
                     {"joint_velocity", v_vel},
                     {"joint_torque", v_tau}};
  m["chattering"] = {
      {"total_variation_rad_per_s2", t_end > 0 ? tv / t_end : 0.0},
      {"settled_total_variation_rad_per_s2", tv_settled / settled_s},
      {"settled_reversals_per_s", reversals / settled_s}};
  if (out.solver.contains("rnn_gap_max"))
    m["rnn_gap_max"] = out.solver["rnn_gap_max"];
  m["kkt_residual_max"] = out.solver.value("kkt_residual_max", 0.0);
  m["simulated_s"] = t_end;
  m["wall_s"] = out.wall_s;
  return m;
}

}  // namespace mfstudy::study
