#include "study/runner.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "control/motion_force_qp.h"
#include "control/rnn_solver.h"
#include "model/kinematics.h"
#include "model/plant.h"

namespace mfstudy::study {
namespace {

std::shared_ptr<const surfaces::Surface> MakeSurface(const SurfaceConfig& cfg) {
  return surfaces::MakePlaneSurface(cfg.plane);
}

// Tool frame S_t in task components: rows = tangents, then the outward normal.
Eigen::MatrixXd CalcTaskToolFrame(const model::RobotModel& robot,
                                  const surfaces::Surface& surface, const Eigen::Vector3d& p_W) {
  if (robot.task_space() == model::TaskSpace::kXYZ) return surface.CalcToolFrame(p_W);
  const Eigen::Vector2d n = surface.Project(p_W).n_W.head<2>().normalized();
  Eigen::MatrixXd S(2, 2);
  S << n.y(), -n.x(), n.x(), n.y();
  return S;
}

control::TaskReference CalcReference(const ReferenceConfig& ref, double /*t_s*/) {
  const Eigen::Index m = ref.x_d.size();
  return {ref.x_d, Eigen::VectorXd::Zero(m), ref.F_d, Eigen::VectorXd::Zero(m)};
}

}  // namespace

RunOutcome ExecuteRun(const RunConfig& cfg, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  RunOutcome out;
  const model::RobotModel robot =
      model::RobotModel::LoadUrdf(cfg.robot.urdf_path, cfg.robot.tool_link, cfg.robot.task_space);
  const int n = robot.num_dofs();
  const std::shared_ptr<const surfaces::Surface> surface = MakeSurface(cfg.surface);
  const model::Plant plant(robot, surface, cfg.plant);
  model::PlantRun sim(plant, cfg.q0);

  const int p = cfg.controller.formulation.rows == control::Formulation::kLiteral
                    ? 2 * robot.task_dim()
                    : robot.task_dim();
  control::RnnState rnn = control::RnnState::Zero(n, p);
  const double dt = 1.0 / cfg.control_rate_hz;
  const long num_ticks = std::lround(cfg.duration_s * cfg.control_rate_hz);
  out.log.num_dofs = n;
  out.log.ticks.reserve(num_ticks + 1);
  std::map<std::string, long> counts;
  double kkt_max = 0.0;
  long iterations = 0, repaired = 0;

  for (long k = 0; k <= num_ticks; ++k) {
    const double t = k * dt;
    const model::PlantSample s = sim.Sample();
    const model::ChainPose pose = model::CalcChainPose(robot, s.q);
    const Eigen::Vector3d p_W = pose.X_WT.translation();
    const control::TaskReference ref = CalcReference(cfg.reference, t);

    control::TaskState task;
    task.q = s.q;
    task.x = model::WorldToTask(robot, p_W);
    task.J = model::CalcToolJacobian3(pose).topRows(robot.task_dim());
    task.H = model::CalcTorqueHessian(robot, s.q, ref.F_d);
    task.F = -model::WorldToTask(robot, s.f_W);  // the tool's force on the environment
    task.S_t = CalcTaskToolFrame(robot, *surface, p_W);

    const control::VelocityQp qp = control::MakeVelocityQp(
        task, ref, cfg.gains, cfg.bounds, cfg.controller.k_f_N_per_m, cfg.controller.formulation);
    const control::RnnResult res = control::SolveRnnEquilibrium(qp, rnn, cfg.controller.rnn);
    rnn = res.state;
    const std::string status(control::ToString(res.summary.status));
    ++counts[status];
    repaired += res.summary.bounds_repaired;
    iterations += res.summary.iterations;
    if (res.summary.status != control::SolveStatus::kNonFinite)
      kkt_max = std::max(kkt_max, res.summary.kkt_residual);

    TickRecord rec;
    rec.t_s = t;
    rec.q = s.q;
    rec.w = res.state.omega;
    rec.dq = s.dq;
    rec.p_W = s.p_WT;
    rec.f_W = s.f_W;
    rec.depth_m = std::max(0.0, s.depth_m);
    rec.tau = task.J.transpose() * task.F;
    rec.motor = s.motor_Nm;
    rec.position_error_m = (control::CalcMotionSelector(task.S_t) * (task.x - ref.x_d)).norm();
    rec.force_error_N = (task.F - ref.F_d).norm();
    rec.tau_norm_Nm = rec.tau.norm();
    rec.solver_status = status;
    rec.kkt_residual = res.summary.kkt_residual;
    rec.iterations = res.summary.iterations;
    out.log.ticks.push_back(std::move(rec));
    if (res.summary.status != control::SolveStatus::kConverged && out.message.empty()) {
      out.message = "t = " + std::to_string(t) + " s: " + status + " " + res.summary.message;
    }
    if (k == num_ticks) break;
    try {
      sim.SetCommand(res.state.omega);
      sim.AdvanceTo((k + 1) * dt);
    } catch (const std::exception& e) {
      out.status = "failed";
      out.message = "t = " + std::to_string(t) + " s: " + e.what();
      break;
    }
    if (progress && k % 500 == 0) progress(t, cfg.duration_s);
  }
  if (out.status != "failed" && counts["converged"] != static_cast<long>(out.log.ticks.size()))
    out.status = "degraded";
  counts.erase("");
  nlohmann::json status_counts = nlohmann::json::object();
  for (const auto& [name, c] : counts)
    if (c > 0) status_counts[name] = c;
  out.solver = {{"ticks", out.log.ticks.size()},
                {"status_counts", status_counts},
                {"kkt_residual_max", kkt_max},
                {"bounds_repaired_ticks", repaired},
                {"newton_iterations_mean",
                 out.log.ticks.empty() ? 0.0 : double(iterations) / out.log.ticks.size()}};
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

nlohmann::json CalcRunMetrics(const RunConfig& cfg, const RunOutcome& out) {
  const std::vector<TickRecord>& ticks = out.log.ticks;
  nlohmann::json m;
  const double tol = 1e-9;  // the threshold for a limit violation
  long v_pos = 0, v_vel = 0, v_tau = 0;
  double j_tau = 0.0, sum_tau = 0.0, max_pos = 0.0, max_force = 0.0;
  double first_contact = -1.0;
  const double t_end = ticks.empty() ? 0.0 : ticks.back().t_s;
  double steady_sum = 0.0;
  long steady_count = 0;
  for (size_t k = 0; k < ticks.size(); ++k) {
    const TickRecord& r = ticks[k];
    const control::JointBounds& b = cfg.bounds;
    v_pos += ((r.q.array() < b.q_min.array() - tol) || (r.q.array() > b.q_max.array() + tol)).any();
    v_vel += ((r.dq.array() < b.dq_min.array() - tol) || (r.dq.array() > b.dq_max.array() + tol)).any();
    v_tau += ((r.tau.array() < b.tau_min.array() - tol) || (r.tau.array() > b.tau_max.array() + tol)).any();
    sum_tau += r.tau_norm_Nm;
    if (k > 0) j_tau += 0.5 * (r.tau_norm_Nm + ticks[k - 1].tau_norm_Nm) * (r.t_s - ticks[k - 1].t_s);
    if (r.t_s >= cfg.settle_s) {
      max_pos = std::max(max_pos, r.position_error_m);
      max_force = std::max(max_force, r.force_error_N);
    }
    if (first_contact < 0 && r.depth_m > 0) first_contact = r.t_s;
    if (r.t_s >= 0.9 * cfg.duration_s) {
      steady_sum += r.tau_norm_Nm;
      ++steady_count;
    }
  }
  m["steady_tau_norm_Nm"] = steady_count ? steady_sum / steady_count : 0.0;
  m["mean_tau_norm_Nm"] = ticks.empty() ? 0.0 : sum_tau / ticks.size();
  m["J_tau_Nms"] = j_tau;
  m["max_position_error_m"] = max_pos;
  m["max_force_error_N"] = max_force;
  m["first_contact_s"] = first_contact >= 0 ? nlohmann::json(first_contact) : nlohmann::json();
  m["violations"] = {{"joint_position", v_pos}, {"joint_velocity", v_vel}, {"joint_torque", v_tau}};
  m["simulated_s"] = t_end;
  m["wall_s"] = out.wall_s;
  return m;
}

}  // namespace mfstudy::study
