#include "study/run/runner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>

#include "control/motion_force_qp.h"
#include "control/primal_dual_certificate.h"
#include "control/rnn_solver.h"
#include "model/contact_law.h"
#include "model/kinematics.h"
#include "model/plant.h"
#include "study/certify/qp_certificate.h"
#include "study/run/link_clearance.h"
#include "study/run/metrics.h"
#include "study/run/reference.h"
#include "study/run/sensors.h"
#include "study/run/task_state.h"
#include "study/run/tick_controller.h"

namespace mfstudy::study {
namespace {

// Progress is reported every this many ticks.
constexpr long kProgressEveryTicks = 2000;

// The solver's statistics over a run, counted per status.
struct SolverStats {
  std::array<long, control::kNumSolveStatus> counts{};
  double kkt_max = 0.0, gap_max = 0.0;
  // The largest primal-dual bound; +inf once a tick had none.
  double gap_bound_max = 0.0;
  double g_max = -std::numeric_limits<double>::infinity();
  long iterations = 0, repaired = 0, outside = 0;
  long exact_infeasible = 0, exact_unsolved = 0;
  long exact_ticks = 0, bound_failed = 0;

  long count(control::SolveStatus s) const {
    return counts[static_cast<int>(s)];
  }

  void AddSolve(const TickControl& ctl) {
    ++counts[static_cast<int>(ctl.status)];
    repaired += ctl.bounds_repaired;
    iterations += ctl.iterations;
    if (ctl.status != control::SolveStatus::kNonFinite)
      kkt_max = std::max(kkt_max, ctl.kkt_residual);
  }

  SolverSummary Summary(const TickController& controller, bool certify,
                        size_t ticks) const {
    SolverSummary s;
    s.ticks = static_cast<long>(ticks);
    s.status_counts = counts;
    s.kkt_residual_max = kkt_max;
    s.bounds_repaired_ticks = repaired;
    s.command_outside_bounds_ticks = outside;
    s.newton_iterations_mean = ticks == 0 ? 0.0 : double(iterations) / ticks;
    s.solver = controller.name();
    if (controller.certifiable()) {
      s.g_max = g_max;
      if (certify)
        s.certificate =
            CertificateSummary{gap_max,     gap_bound_max,    bound_failed,
                               exact_ticks, exact_infeasible, exact_unsolved};
    }
    return s;
  }
};

// Certifies the command on the (repaired) QP: the primal-dual bound from the
// command's duals on every tick; the exact optimum on every
// `certify_exact_every_ticks`-th tick and wherever the bound fails on a tick
// that claims more than `sampled` (a network read mid-flow claims no optimum:
// its distance from one is measured on the sample).
void Certify(long tick, const ControllerConfig& cc, const TickControl& ctl,
             control::VelocityQp* qp, TickRecord* rec, SolverStats* stats) {
  control::RepairBounds(qp);
  const double tol = cc.certify_tolerance_rad_per_s;
  const control::PrimalDualCertificate cert =
      control::CalcPrimalDualCertificate(*qp, ctl.omega, ctl.lambda1,
                                         ctl.lambda2, tol);
  // A bound exists where the moved constraints stay within the tolerance.
  const bool has_bound =
      cert.constraint_move <= tol && std::isfinite(cert.distance_bound);
  if (has_bound) rec->rnn_gap_bound = cert.distance_bound;
  stats->gap_bound_max =
      std::max(stats->gap_bound_max,
               has_bound ? cert.distance_bound
                         : std::numeric_limits<double>::infinity());
  const bool passed = has_bound && cert.distance_bound <= tol;
  stats->bound_failed += !passed;
  const bool claims_optimum = ctl.status != control::SolveStatus::kSampled;
  if ((passed || !claims_optimum) && tick % cc.certify_exact_every_ticks != 0)
    return;
  ++stats->exact_ticks;
  const ExactQpSolution exact = SolveQpExactly(*qp);
  switch (exact.status) {
    case ExactQpSolution::Status::kOptimal:
      rec->rnn_gap = (ctl.omega - exact.omega).lpNorm<Eigen::Infinity>();
      stats->gap_max = std::max(stats->gap_max, rec->rnn_gap);
      break;
    case ExactQpSolution::Status::kInfeasible:
      ++stats->exact_infeasible;
      break;
    case ExactQpSolution::Status::kNotSolved:
    case ExactQpSolution::Status::kUnbounded:
      ++stats->exact_unsolved;
      break;
  }
}

std::string At(double t) { return "t = " + std::to_string(t) + " s: "; }

// The run's online estimator of k_f, or null (k̂_f fixed).
std::unique_ptr<control::KfEstimator> MakeKfEstimator(const RunConfig& cfg) {
  if (!cfg.controller.k_f_estimator) return nullptr;
  return control::MakeKfEstimator(*cfg.controller.k_f_estimator, cfg.tick_s());
}

// A tick solved as its controller solves: the equilibrium, a network read
// mid-flow (what the sampled and continuous modes are), or a closed-form
// command. Such runs are judged on contact and limits (RunAnalysis::physical_reasons).
bool IsRegular(control::SolveStatus s) {
  return s == control::SolveStatus::kConverged ||
         s == control::SolveStatus::kSampled ||
         s == control::SolveStatus::kDirect;
}

// The reason a tick's irregular solve status gives.
ReasonKind ReasonOfSolve(control::SolveStatus s) {
  switch (s) {
    case control::SolveStatus::kInfeasible:
      return ReasonKind::kInfeasibleTicks;
    case control::SolveStatus::kMaxIterations:
      return ReasonKind::kMaxIterationsTicks;
    case control::SolveStatus::kNonFinite:
      return ReasonKind::kNonFiniteTicks;
    case control::SolveStatus::kConverged:
    case control::SolveStatus::kSampled:
    case control::SolveStatus::kDirect:
      break;
  }
  return ReasonKind::kFailed;  // unreachable for an irregular status
}

// Why a run that went to its end is not ok.
std::vector<RunReason> FindReasons(const SolverStats& stats) {
  std::vector<RunReason> reasons;
  for (int i = 0; i < control::kNumSolveStatus; ++i) {
    const auto s = static_cast<control::SolveStatus>(i);
    if (!IsRegular(s) && stats.counts[i] > 0)
      reasons.push_back(
          {std::to_string(stats.counts[i]) + " ticks " +
               std::string(control::ToString(s)),
           {ReasonOfSolve(s), static_cast<double>(stats.counts[i]), "ticks"}});
  }
  return reasons;
}

// A value for a reason's text, to four significant digits.
std::string Short(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// How a servo plant's joints followed their command over a run.
struct ServoStats {
  bool servo{false};
  ServoMetrics metrics;
  // The last sample's joints and integrated command.
  Eigen::VectorXd q, q_command;
  double t_s{0};

  // `settle_s`: the speed errors of ticks that start before it are the
  // approach's transients, not the servo's tracking.
  void Add(const model::PlantSample& s, double settle_s, double bound) {
    if (s.q_command.size() == 0) return;
    metrics.speed_error_bound_rad_per_s = bound;
    if (servo && t_s >= settle_s && s.t_s > t_s) {
      const double e =
          ((s.q - q) - (s.q_command - q_command)).lpNorm<Eigen::Infinity>() /
          (s.t_s - t_s);
      if (e > metrics.speed_error_max_rad_per_s) {
        metrics.speed_error_max_rad_per_s = e;
        metrics.speed_error_max_at_s = s.t_s;
      }
    }
    servo = true;
    q = s.q;
    q_command = s.q_command;
    t_s = s.t_s;
    if (s.servo_saturated && metrics.saturated_ticks++ == 0)
      metrics.first_saturated_s = s.t_s;
  }

  // Why the servo makes the run not ok: it saturated, or after settle_s a
  // joint's speed over a tick missed its command by more than the bound.
  std::vector<RunReason> Reasons() const {
    std::vector<RunReason> reasons;
    if (!servo) return reasons;
    const ServoMetrics& m = metrics;
    if (m.saturated_ticks > 0)
      reasons.push_back(
          {"the servo clamped a motor to its torque limit on " +
               std::to_string(m.saturated_ticks) +
               " ticks (first at t = " + Short(m.first_saturated_s) + " s)",
           {ReasonKind::kServoSaturated, static_cast<double>(m.saturated_ticks),
            "ticks"}});
    if (m.speed_error_max_rad_per_s > m.speed_error_bound_rad_per_s)
      reasons.push_back(
          {"after settle_s a joint's speed over a tick missed its command by " +
               Short(m.speed_error_max_rad_per_s) +
               " rad/s (tick ending at t = " + Short(m.speed_error_max_at_s) +
               " s), more than the " + Short(m.speed_error_bound_rad_per_s) +
               " rad/s bound",
           {ReasonKind::kServoTracking, m.speed_error_max_rad_per_s, "rad/s"}});
    return reasons;
  }
};

// A reason the run failed for: no amount.
void SetFailed(const std::string& text, RunOutcome* out) {
  out->reasons = {text};
  out->reason_kinds = {
      {ReasonKind::kFailed, std::numeric_limits<double>::quiet_NaN(), ""}};
}

}  // namespace

namespace {

// A run in progress: the structure of the run (config, robot, surface, plant)
// and its state (the plant's State, the controller's neurons, the sensor
// noise, the statistics).
class RunLoop {
 public:
  RunLoop(const RunConfig& cfg, const QpObserver& observe_qp)
      : cfg_(cfg),
        observe_qp_(observe_qp),
        robot_(cfg.robot_model()),
        surface_(MakeSurface(cfg.surface)),
        sim_(model::StartPlant(robot_, surface_, cfg.plant, cfg.q0)),
        controller_(MakeTickController(cfg.controller, robot_.num_dofs())),
        certify_(cfg.controller.certify && controller_->certifiable()),
        estimator_(MakeKfEstimator(cfg)),
        sensor_front_(cfg.sensors, cfg.delay.measurement_ticks, cfg.tick_s()),
        rng_(cfg.seed),  // every draw of the run comes from its seed
        jitter_rng_(cfg.seed ^ 0x9E3779B97F4A7C15ull) {}

  // One control tick at time t, logged: sense, reference, task state, k̂_f,
  // QP, solve, record, certify.
  TickControl Tick(double t, const std::function<void(TickRecord&&)>& log) {
    const model::PlantSample s = sim_->Sample();
    servo_.Add(s, cfg_.settle_s, cfg_.servo_speed_bound_rad_per_s);
    const model::PlantSample& seen = sensor_front_.Read(s);
    SensedState sensed = Sense(seen, cfg_.sensors, &rng_);
    sensed.exact &= &seen == &s;
    const model::ChainPose pose = model::CalcChainPose(robot_, sensed.q);
    const control::TaskReference ref =
        CalcReference(cfg_.reference, cfg_.orientation, robot_, *surface_, t);
    const control::TaskState task = MakeTask(sensed, pose, ref);
    const control::KfEstimate k_f = EstimateKf(sensed, pose);
    control::VelocityQp qp =
        control::MakeVelocityQp(task, ref, cfg_.gains, cfg_.bounds,
                                k_f.k_f_N_per_m, cfg_.controller.formulation);
    if (observe_qp_) observe_qp_(qp);
    const TickControl ctl = Solve(qp);
    TickRecord rec = MakeTickRecord({t, s, sensed, pose, task, ref, ctl, k_f});
    CheckCommand(ctl, &qp, &rec);
    finite_ = IsFinite(rec);
    if (finite_) log(std::move(rec));
    return ctl;
  }

  // The task state (20b)-(20c) read at the sensed state, its Jacobians at
  // the tick's midpoint where the study asks.
  control::TaskState MakeTask(const SensedState& sensed,
                              const model::ChainPose& pose,
                              const control::TaskReference& ref) const {
    control::TaskState task = MakeTaskState(
        robot_, sensed.q, pose, ref.F_d,
        -model::WorldToTask(robot_, sensed.f_W),  // the tool's force, as sensed
        CalcTaskToolFrame(robot_, *surface_, pose.X_WT.translation()),
        cfg_.orientation.enabled);
    if (cfg_.controller.midpoint_jacobian && last_omega_.size() > 0)
      UseMidpointJacobians(robot_, last_omega_, cfg_.tick_s(), &task);
    return task;
  }

  // The controller's command for the QP, held over the tick.
  TickControl Solve(const control::VelocityQp& qp) {
    TickControl ctl = controller_->Step(qp, cfg_.tick_s());
    last_omega_ = ctl.omega;
    stats_.AddSolve(ctl);
    return ctl;
  }

  // What a tick's record is made of.
  struct TickInputs {
    double t_s;
    const model::PlantSample& sample;
    const SensedState& sensed;
    const model::ChainPose& sensed_pose;
    const control::TaskState& task;
    const control::TaskReference& ref;
    const TickControl& control;
    const control::KfEstimate& k_f;
  };

  // One CSV row: the plant's truth, not the sensed values, and the errors
  // against the reference; the certificate's columns NaN until CheckCommand.
  TickRecord MakeTickRecord(const TickInputs& in) const {
    const model::PlantSample& s = in.sample;
    TickRecord rec;
    rec.t_s = in.t_s;
    rec.q = s.q;
    rec.omega = in.control.omega;
    rec.dq = s.dq;
    rec.p_W = s.p_WT;
    rec.f_W = s.f_W;
    rec.depth_m = std::max(0.0, s.depth_m);
    rec.force_N =
        in.sensed.f_W.dot(s.n_W);  // the force sensor's normal reading
    rec.depth_rate_m_per_s = s.depth_m > 0 ? s.depth_rate_m_per_s : 0.0;
    // The plant's pose: the sensed one when the sensors are exact (no copy).
    std::optional<model::ChainPose> computed;
    if (!in.sensed.exact) computed = model::CalcChainPose(robot_, s.q);
    const model::ChainPose& true_pose =
        in.sensed.exact ? in.sensed_pose : *computed;
    rec.link_depths_m = CalcLinkDepths(robot_, s.q, true_pose, *surface_,
                                       cfg_.robot.link_radius_m);
    RecordErrors(s, true_pose, in.task, in.ref, &rec);
    rec.orientation_error_rad =
        cfg_.orientation.enabled
            ? control::CalcOrientationError(in.task, in.ref)
            : 0.0;
    rec.solver_status = in.control.status;
    rec.kkt_residual = in.control.kkt_residual;
    rec.iterations = in.control.iterations;
    rec.damping = in.control.damping;
    rec.k_f_hat_N_per_m = in.k_f.k_f_N_per_m;
    rec.k_f_hat_sd_N_per_m = in.k_f.k_f_sd_N_per_m;
    rec.k_f_offset_hat_N = in.k_f.offset_N;
    rec.k_f_status = in.k_f.status;
    rec.k_material = s.depth_m > 0 ? s.stiffness_N_per_m : 0.0;
    rec.k_f_true_N_per_m = model::CalcTangentStiffness(
        cfg_.plant.contact, rec.k_material, s.depth_m);
    rec.rnn_gap = std::numeric_limits<double>::quiet_NaN();
    rec.rnn_gap_bound = std::numeric_limits<double>::quiet_NaN();
    return rec;
  }

  // The contact torque and the errors against the reference, at the plant's
  // true pose.
  void RecordErrors(const model::PlantSample& s,
                    const model::ChainPose& true_pose,
                    const control::TaskState& task,
                    const control::TaskReference& ref, TickRecord* rec) const {
    const Eigen::MatrixXd J_true =
        model::CalcToolJacobian3(true_pose).topRows(robot_.task_dim());
    const Eigen::VectorXd x_true =
        model::WorldToTask(robot_, true_pose.X_WT.translation());
    const Eigen::VectorXd F_true = -model::WorldToTask(robot_, s.f_W);
    rec->tau = J_true.transpose() * F_true;
    rec->motor = s.motor_Nm;
    rec->position_error_m =
        (control::CalcMotionSelector(task.S_t) * (x_true - ref.x_d)).norm();
    rec->force_error_N = (F_true - ref.F_d).norm();
    const Eigen::VectorXd n_task =
        task.S_t.row(task.S_t.rows() - 1).transpose();
    rec->normal_force_error_N = std::abs(n_task.dot(F_true - ref.F_d));
    rec->force_desired_N = -n_task.dot(ref.F_d);
    rec->tau_norm_Nm = rec->tau.norm();
  }

  // The command against its QP: certified (where the run certifies), g(ω)
  // of (18) and whether it left the speed bounds.
  void CheckCommand(const TickControl& ctl, control::VelocityQp* qp,
                    TickRecord* rec) {
    if (certify_) Certify(tick_++, cfg_.controller, ctl, qp, rec, &stats_);
    rec->g_max = (qp->G * ctl.omega - qp->h).maxCoeff();
    if (controller_->certifiable())
      stats_.g_max = std::max(stats_.g_max, rec->g_max);
    stats_.outside += ((ctl.omega.array() < qp->w_min.array()) ||
                       (ctl.omega.array() > qp->w_max.array()))
                          .any();
  }

  // The k̂_f for this tick's QP: the configured value, or the estimator's
  // after it read what the controller reads (the depth of the sensed tool
  // point in the controller's surface, its rate since the last tick, the
  // sensed normal force), kept within the values a study may give.
  control::KfEstimate EstimateKf(const SensedState& sensed,
                                 const model::ChainPose& pose) {
    if (!estimator_)
      return {cfg_.controller.k_f_N_per_m, 0,
              std::numeric_limits<double>::quiet_NaN(),
              control::EstimatorStatus::kPrior};
    const surfaces::SurfaceProjection proj =
        surface_->Project(pose.X_WT.translation());
    const double depth = -proj.signed_distance_m;
    const double dt = cfg_.tick_s();
    const double rate = last_depth_ ? (depth - *last_depth_) / dt : 0.0;
    last_depth_ = depth;
    const double force = sensed.f_W.dot(proj.n_W);
    const double min_force = cfg_.controller.k_f_estimator->min_force_N;
    control::KfEstimate e = estimator_->Update(
        {min_force > 0 && !(force > min_force) ? -1.0 : depth, rate, force});
    e.k_f_N_per_m =
        std::clamp(e.k_f_N_per_m, model::kMinKf_N_per_m, model::kMaxKf_N_per_m);
    return e;
  }

  // Whether the last tick's record was finite (it was logged only then).
  bool finite() const { return finite_; }

  // Sends the command, which reaches the servo after the configured delay
  // and jitter (zero until the first arrives), and integrates to t_next;
  // the plant's error if it cannot go on.
  std::optional<std::string> Advance(const TickControl& ctl, double t_next) {
    const DelayConfig& delay = cfg_.delay;
    try {
      if (!delay.any()) {
        sim_->SetCommand(ctl.omega);
        sim_->AdvanceTo(t_next);
        return std::nullopt;
      }
      pending_.push_back(ctl.omega);
      Eigen::VectorXd arriving = Eigen::VectorXd::Zero(ctl.omega.size());
      if (static_cast<int>(pending_.size()) > delay.command_ticks) {
        arriving = std::move(pending_.front());
        pending_.pop_front();
      }
      if (delay.jitter_s > 0) {
        const double late = std::uniform_real_distribution<double>(
            0.0, delay.jitter_s)(jitter_rng_);
        sim_->AdvanceTo(t_next - cfg_.tick_s() + late);
      }
      sim_->SetCommand(arriving);
      sim_->AdvanceTo(t_next);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::nullopt;
  }

  const ServoStats& servo() const { return servo_; }

  const SolverStats& stats() const { return stats_; }
  SolverSummary CalcSolverSummary(size_t ticks) const {
    return stats_.Summary(*controller_, certify_, ticks);
  }

 private:
  const RunConfig& cfg_;
  const QpObserver& observe_qp_;
  const model::RobotModel& robot_;
  const std::shared_ptr<const surfaces::Surface> surface_;
  const std::unique_ptr<model::PlantSimulation> sim_;
  const std::unique_ptr<TickController> controller_;
  const bool certify_;
  const std::unique_ptr<control::KfEstimator> estimator_;
  std::optional<double> last_depth_;
  SensorFrontEnd sensor_front_;
  // Commands sent and not yet arrived.
  std::deque<Eigen::VectorXd> pending_;
  ServoStats servo_;
  std::mt19937_64 rng_;
  // The command jitter's draws: their own stream, so the sensors' draws do
  // not depend on whether there is jitter.
  std::mt19937_64 jitter_rng_;
  SolverStats stats_;
  bool finite_{true};
  // Ticks taken so far (the exact solve's sampling counts them).
  long tick_{0};
  // The command held over the last tick (empty before the first).
  Eigen::VectorXd last_omega_;
};

// The log's memory, estimated before it is reserved: a run that would not fit
// fails with the reason instead of exhausting the machine.
constexpr double kMaxLogBytes = 4e9;

void CheckLogSize(const RunConfig& cfg, long num_ticks) {
  const double n = cfg.robot_model().num_dofs();
  // Five joint vectors per tick, each with its heap block.
  const double bytes =
      (num_ticks + 1.0) * (sizeof(TickRecord) + 5 * (8 * n + 16));
  if (bytes > kMaxLogBytes)
    throw std::runtime_error(
        "duration_s * control_rate_hz = " + std::to_string(num_ticks) +
        " ticks: the log would take " + std::to_string(bytes / 1e9) +
        " GB, more than the " + std::to_string(kMaxLogBytes / 1e9) +
        " GB a run may hold");
}

// A run that threw (it could not start, or a component failed): failed, with
// the reason and empty statistics.
void FailAtStart(const std::string& why, RunOutcome* out) {
  out->status = RunStatus::kFailed;
  out->message = "the run failed: " + why;
  SetFailed(out->message, out);
  out->log.ticks.clear();
  out->solver = SolverSummary{};
}

// A sink that failed (a full disk): it fails the study's output, not the
// run, so it passes the run's own error handling.
struct SinkError {
  std::exception_ptr error;
};

// Where a run's records go: its analysis, always; the outcome's log, when
// it is kept; a sink, when there is one.
struct LogTarget {
  bool keep{true};
  bool read_later{true};
  TickSink* sink{nullptr};
};

RunOutcome Simulate(const RunConfig& cfg, const ProgressFn& progress,
                    const QpObserver& observe_qp, const LogTarget& target,
                    RunAnalysis* analysis, RunOutcome out) {
  RunLoop loop(cfg, observe_qp);
  const double dt = cfg.tick_s();
  const long num_ticks = std::lround(cfg.duration_s * cfg.control_rate_hz);
  if (target.keep || target.read_later) CheckLogSize(cfg, num_ticks);
  if (target.keep) out.log.ticks.reserve(num_ticks + 1);
  const std::function<void(TickRecord &&)> log = [&](TickRecord&& r) {
    analysis->Add(r);
    if (target.sink) {
      try {
        target.sink->Add(r);
      } catch (...) {  // the output's failure, not the run's
        throw SinkError{std::current_exception()};
      }
    }
    if (target.keep) out.log.ticks.push_back(std::move(r));
  };
  bool failed = false;
  for (long k = 0; k <= num_ticks; ++k) {
    const double t = k * dt;
    const TickControl ctl = loop.Tick(t, log);
    if (!loop.finite()) {
      failed = true;
      out.message = At(t) +
                    "non-finite values in the plant's state or the "
                    "log; the run stops there";
      SetFailed(out.message, &out);
      break;
    }
    if (!IsRegular(ctl.status) && out.message.empty())
      out.message = At(t) + std::string(control::ToString(ctl.status)) + " " +
                    ctl.message;
    if (analysis->force_diverged()) {
      if (out.message.empty())
        out.message = At(t) + "the force loop diverged; the run stops there";
      break;
    }
    if (k == num_ticks) break;
    if (const auto error = loop.Advance(ctl, (k + 1) * dt)) {
      failed = true;
      out.message = At(t) + *error;
      SetFailed("the simulation stopped: " + out.message, &out);
      break;
    }
    if (progress && k % kProgressEveryTicks == 0) progress(t, cfg.duration_s);
  }
  if (!failed) {
    std::vector<RunReason> reasons = FindReasons(loop.stats());
    for (RunReason& reason : analysis->physical_reasons())
      reasons.push_back(std::move(reason));
    for (RunReason& reason : loop.servo().Reasons())
      reasons.push_back(std::move(reason));
    for (RunReason& reason : reasons) {
      out.reasons.push_back(std::move(reason.text));
      out.reason_kinds.push_back(std::move(reason.tag));
    }
    out.status = out.reasons.empty() ? RunStatus::kOk : RunStatus::kDegraded;
  }
  out.solver = loop.CalcSolverSummary(analysis->ticks());
  if (loop.servo().servo) out.metrics.servo = loop.servo().metrics;
  return out;
}

RunOutcome Run(const RunConfig& cfg, const ProgressFn& progress,
               const QpObserver& observe_qp, const LogTarget& target) {
  const auto start = std::chrono::steady_clock::now();
  RunOutcome out;
  out.message.clear();
  out.log.num_dofs = cfg.robot_model().num_dofs();
  RunAnalysis analysis(cfg);
  try {
    out =
        Simulate(cfg, progress, observe_qp, target, &analysis, std::move(out));
  } catch (const SinkError& e) {
    std::rethrow_exception(e.error);
  } catch (const std::exception& e) {
    FailAtStart(e.what(), &out);
    analysis = RunAnalysis(cfg);  // a run that threw keeps no log
    if (target.sink) target.sink->Discard();
  }
  out.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  const std::optional<ServoMetrics> servo = out.metrics.servo;
  out.metrics = analysis.metrics(out.solver, out.wall_s);
  out.metrics.servo = servo;
  out.limit_events = analysis.limit_events();
  return out;
}

}  // namespace

RunOutcome SimulateRun(const RunConfig& cfg, const ProgressFn& progress,
                       const QpObserver& observe_qp) {
  return Run(cfg, progress, observe_qp, {});
}

RunOutcome StreamRun(const RunConfig& cfg, TickSink* sink, bool log_read_later,
                     const ProgressFn& progress) {
  return Run(cfg, progress, {}, {false, log_read_later, sink});
}

}  // namespace mfstudy::study
