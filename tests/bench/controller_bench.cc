// Benchmarks of one controller tick (kinematics, QP assembly, solve) for the
// planar arm (n4) and the iiwa (n7), for every RNN mode, JMPI, and the plain
// explicit-Euler RNN iterated to the same KKT tolerance. Run by
// scripts/bench.sh.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/jmpi_controller.h"
#include "control/motion_force_qp.h"
#include "control/primal_dual_certificate.h"
#include "control/rnn_solver.h"
#include "model/kinematics.h"
#include "model/plant.h"
#include "study/certify/qp_certificate.h"
#include "study/config/config.h"
#include "study/identify/identify.h"
#include "study/run/runner.h"
#include "study/run/task_state.h"
#include "surfaces/mesh_generators.h"
#include "surfaces/surface.h"
#include "tests/control/explicit_rnn.h"

// Heap allocations are counted by interposing malloc (Eigen allocates with
// std::malloc, not operator new): glibc's own entry point does the work.
extern "C" void* __libc_malloc(std::size_t size);
namespace {
thread_local long g_mallocs = 0;
}  // namespace
extern "C" void* malloc(std::size_t size) {
  ++g_mallocs;
  return __libc_malloc(size);
}

namespace mfstudy {
namespace {

// A tick in contact: the tool 2 mm off its target along the surface, pressing
// with 90 % of F_d, warm-started from the previous tick's solution.
struct TickSetup {
  model::RobotModel robot;
  Eigen::VectorXd q;
  control::TaskReference ref;
  control::JointBounds bounds;
  control::QpFormulation form;
  control::RnnState warm;
};

TickSetup MakeSetup(int n) {
  const std::string dir = std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/";
  TickSetup s{n == 4 ? model::RobotModel::LoadUrdf(dir + "planar4.urdf", "tool",
                                                   model::TaskSpace::kXY)
                     : model::RobotModel::LoadUrdf(dir + "iiwa7.urdf", "tool",
                                                   model::TaskSpace::kXYZ),
              {},
              {},
              {},
              {},
              {}};
  const int m = s.robot.task_dim();
  s.q.resize(n);
  if (n == 4) {
    s.q << 0.067, 0.123, 0.474, -1.9;
  } else {
    s.q << -0.118, 0.736, -0.004, -1.574, 0.004, 0.831, -0.909;
  }
  const Eigen::VectorXd x = model::CalcToolPosition(s.robot, s.q);
  Eigen::VectorXd normal = Eigen::VectorXd::Zero(m);
  normal[m - 1] = 1.0;
  s.ref.F_d = -(n == 4 ? 10.0 : 5.0) * normal;
  s.ref.Fdot_d = Eigen::VectorXd::Zero(m);
  s.ref.x_d = x;
  s.ref.x_d[0] += 0.002;
  s.ref.xdot_d = Eigen::VectorXd::Zero(m);
  s.bounds = {
      Eigen::VectorXd::Constant(n, -2.0),  Eigen::VectorXd::Constant(n, 2.0),
      Eigen::VectorXd::Constant(n, -2.0),  Eigen::VectorXd::Constant(n, 2.0),
      Eigen::VectorXd::Constant(n, -10.0), Eigen::VectorXd::Constant(n, 10.0)};
  return s;
}

control::VelocityQp AssembleQp(const TickSetup& s, const Eigen::VectorXd& q) {
  const int m = s.robot.task_dim();
  const control::TaskState t = study::MakeTaskState(
      s.robot, q, model::CalcChainPose(s.robot, q), s.ref.F_d, 0.9 * s.ref.F_d,
      Eigen::MatrixXd::Identity(m, m), false);
  return control::MakeVelocityQp(t, s.ref, control::Gains{}, s.bounds, 1000.0,
                                 s.form);
}

// Previous tick: the solution at a configuration one 1 ms step earlier.
void WarmUp(TickSetup* s) {
  const control::VelocityQp qp = AssembleQp(*s, s->q);
  s->warm = control::SolveRnnEquilibrium(
                qp, control::RnnState::Zero(qp.num_dofs(), qp.num_equalities()),
                control::RnnOptions{})
                .state;
  s->q += 1e-3 * s->warm.omega;
}

constexpr double kTolerance = 1e-6;  // the KKT target of the benchmarks

void BM_Converged(benchmark::State& state, int n) {
  TickSetup s = MakeSetup(n);
  WarmUp(&s);
  control::RnnOptions options;
  options.kkt_tolerance = kTolerance;
  for (auto _ : state) {
    const control::VelocityQp qp = AssembleQp(s, s.q);
    const control::RnnResult r =
        control::SolveRnnEquilibrium(qp, s.warm, options);
    if (r.summary.status != control::SolveStatus::kConverged)
      state.SkipWithError("not converged");
    benchmark::DoNotOptimize(r.state.omega.data());
  }
}

void BM_Sampled(benchmark::State& state, int n) {
  TickSetup s = MakeSetup(n);
  WarmUp(&s);
  for (auto _ : state) {
    const control::VelocityQp qp = AssembleQp(s, s.q);
    const control::RnnResult r = control::StepRnnImplicit(
        qp, s.warm, 0.005 / 1e-3, control::RnnOptions{});
    benchmark::DoNotOptimize(r.state.omega.data());
  }
}

void BM_Continuous(benchmark::State& state, int n) {
  TickSetup s = MakeSetup(n);
  WarmUp(&s);
  for (auto _ : state) {
    const control::VelocityQp qp = AssembleQp(s, s.q);
    const control::RnnFlow f =
        control::IntegrateRnnExactly(qp, s.warm, 0.005, 1e-3, 1e-3);
    benchmark::DoNotOptimize(f.omega_mean.data());
  }
}

void BM_Jmpi(benchmark::State& state, int n) {
  TickSetup s = MakeSetup(n);
  for (auto _ : state) {
    const control::VelocityQp qp = AssembleQp(s, s.q);
    const control::JmpiResult j =
        control::CalcJmpiCommand(qp, control::JmpiParams{});
    benchmark::DoNotOptimize(j.omega.data());
  }
}

// The literal transcription: explicit Euler on (23), from the same warm start,
// until ‖Φ‖∞ ≤ 1e-6, with the largest step Δt/ε of {1, 1/2, 1/4, ...} that
// reaches it (found once, outside the timing).
void BM_PlainEuler(benchmark::State& state, int n) {
  TickSetup s = MakeSetup(n);
  WarmUp(&s);
  const control::VelocityQp qp0 = AssembleQp(s, s.q);
  double eta = 1.0;
  int needed = 0;
  for (; eta > 1e-6; eta *= 0.5) {
    control::RnnState xi = s.warm;
    int k = 0;
    while (k < 2000000 && control::CalcKktResidual(qp0, xi) > kTolerance) {
      xi = control::StepRnnExplicit(qp0, xi, 1.0, eta);
      if (!xi.omega.allFinite()) break;
      ++k;
    }
    if (xi.omega.allFinite() &&
        control::CalcKktResidual(qp0, xi) <= kTolerance) {
      needed = k;
      break;
    }
  }
  state.counters["steps"] = needed;
  state.counters["eta"] = eta;
  for (auto _ : state) {
    const control::VelocityQp qp = AssembleQp(s, s.q);
    control::RnnState xi = s.warm;
    for (int k = 0; k < needed; ++k)
      xi = control::StepRnnExplicit(qp, xi, 1.0, eta);
    benchmark::DoNotOptimize(xi.omega.data());
  }
}

void BM_Kinematics(benchmark::State& state, int n) {
  TickSetup s = MakeSetup(n);
  for (auto _ : state) {
    const control::VelocityQp qp = AssembleQp(s, s.q);
    benchmark::DoNotOptimize(qp.c.data());
  }
}

// 1e5 closest-point queries on a 100k-triangle plate (the bumpy workpiece at
// 224 × 224 cells = 100 352 triangles): along a coherent tool path (what a run
// asks), and at random points above the plate. The tree is built outside the
// timing.
void BM_MeshQueries(benchmark::State& state, bool coherent) {
  const auto mesh =
      surfaces::MakeMeshSurface(surfaces::MakeBumpyPlate(224), "bench");
  std::vector<Eigen::Vector3d> points(100000);
  uint64_t x = 12345;
  auto uniform = [&x] {  // xorshift: a fixed, cheap sequence
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    return (x >> 11) * (1.0 / 9007199254740992.0);
  };
  for (size_t i = 0; i < points.size(); ++i) {
    const double u =
        coherent ? 0.5 + 0.15 * std::cos(1e-4 * i) : 0.05 + 0.9 * uniform();
    const double v =
        coherent ? 0.5 + 0.15 * std::sin(1e-4 * i) : 0.05 + 0.9 * uniform();
    points[i] = Eigen::Vector3d(0.36 + 0.4 * u, -0.368 + 0.4 * v,
                                0.05 + 0.02 * uniform());
  }
  mesh->Project(points[0]);
  for (auto _ : state) {
    double sum = 0;
    for (const Eigen::Vector3d& p : points)
      sum += mesh->Project(p).signed_distance_m;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["queries"] = static_cast<double>(points.size());
}

// A Hunt–Crossley fit (k, offset, c, n) of 1e5 samples: a 2 Hz pressing
// cycle over 10 s with 1 % force noise, as in tests/study/identify_test.cc.
void BM_IdentifyHuntCrossley(benchmark::State& state) {
  study::ContactLog log;
  log.source = "bench";
  uint64_t x = 99;
  auto gauss =
      [&x] {  // a sum of 12 uniforms: Irwin–Hall, close enough to N(0, 1)
        double s = -6;
        for (int i = 0; i < 12; ++i) {
          x ^= x << 13;
          x ^= x >> 7;
          x ^= x << 17;
          s += (x >> 11) * (1.0 / 9007199254740992.0);
        }
        return s;
      };
  for (int i = 0; i < 100000; ++i) {
    const double t = 10.0 * i / 100000, w = 2 * M_PI * 2.0;
    const double depth = 0.002 * (1 + std::sin(w * t)),
                 rate = 0.002 * w * std::cos(w * t);
    const double d = depth - 0.001;
    const double f =
        d > 0 ? std::max(0.0, 2e5 * std::pow(d, 1.5) * (1 + 10.0 * rate)) : 0.0;
    log.t_s.push_back(t);
    log.depth_m.push_back(depth);
    log.depth_rate_m_per_s.push_back(rate);
    log.force_N.push_back(f * (1 + 0.01 * gauss()));
  }
  for (auto _ : state) {
    const study::LawFit fit = study::FitContactLaw(
        log, model::ContactLaw::kHuntCrossley, study::IdentifyOptions{});
    if (fit.status != study::LawFit::Status::kConverged)
      state.SkipWithError("no convergence");
    benchmark::DoNotOptimize(fit.rms_N);
  }
}

// The shares of a closed-loop tick (docs/benchmarks.md): the exact CGAL
// certificate of one tick's QP, the plant's command-advance-sample step, and
// whole runs of the paper's cases per tick, certified or not.
void BM_ExactCertificate(benchmark::State& state, int n) {
  TickSetup s = MakeSetup(n);
  WarmUp(&s);
  const control::VelocityQp qp = AssembleQp(s, s.q);
  for (auto _ : state) {
    const study::ExactQpSolution e = study::SolveQpExactly(qp);
    if (e.status != study::ExactQpSolution::Status::kOptimal)
      state.SkipWithError("not optimal");
    benchmark::DoNotOptimize(e.omega.data());
  }
}

// The certificate every tick gets: the primal-dual bound of the converged
// state (1e-7 rad/s: the study's default tolerance).
void BM_PrimalDualCertificate(benchmark::State& state, int n) {
  TickSetup s = MakeSetup(n);
  WarmUp(&s);
  const control::VelocityQp qp = AssembleQp(s, s.q);
  const control::RnnState xi =
      control::SolveRnnEquilibrium(qp, s.warm, control::RnnOptions{}).state;
  for (auto _ : state) {
    const control::PrimalDualCertificate c = control::CalcPrimalDualCertificate(
        qp, xi.omega, xi.lambda1, xi.lambda2, 1e-7);
    if (!(c.distance_bound <= 1e-7)) state.SkipWithError("not certified");
    benchmark::DoNotOptimize(c.distance_bound);
  }
}

study::RunConfig PaperRun(const std::string& case_name) {
  const study::StudyConfig study = study::LoadStudy(
      std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  for (const study::RunConfig& cfg : study.runs)
    if (cfg.case_name == case_name && cfg.run_name == "rnn") return cfg;
  throw std::runtime_error("no such case: " + case_name);
}

// The paper's case on the default servo plant (the PI velocity loop), on
// `engine`.
study::RunConfig ServoRun(const std::string& case_name,
                          model::Engine engine = model::Engine::kSimbody) {
  study::RunConfig cfg = PaperRun(case_name);
  cfg.plant.tracking = model::Tracking::kServo;
  cfg.plant.engine = engine;
  return cfg;
}

void BM_PlantTick(benchmark::State& state, const std::string& case_name,
                  bool servo, model::Engine engine) {
  const study::RunConfig cfg =
      servo ? ServoRun(case_name, engine) : PaperRun(case_name);
  const std::shared_ptr<const surfaces::Surface> surface =
      study::MakeSurface(cfg.surface);
  auto start = [&] {
    return model::StartPlant(cfg.robot_model(), surface, cfg.plant, cfg.q0);
  };
  auto run = start();
  const double dt = 1.0 / cfg.control_rate_hz;
  const Eigen::VectorXd omega = Eigen::VectorXd::Constant(cfg.q0.size(), 0.01);
  double t = 0;
  for (auto _ : state) {
    run->SetCommand(t < 1.0 ? omega : -omega);  // stays near q0
    t += dt;
    run->AdvanceTo(t);
    benchmark::DoNotOptimize(run->Sample().f_W.data());
    if (t >= 2.0) {  // a fresh run every 2 s of plant time
      state.PauseTiming();
      t = 0;
      run = start();
      state.ResumeTiming();
    }
  }
}

// A whole run, reported per control tick (`per_tick`): 1 s of
// planar_fixed_point (the approach, then contact from 0.54 s) or 3 s of
// iiwa_set_point (in contact throughout).
void BM_ClosedLoop(benchmark::State& state, const std::string& case_name,
                   double duration_s, bool certify, bool servo,
                   model::Engine engine) {
  study::RunConfig cfg =
      servo ? ServoRun(case_name, engine) : PaperRun(case_name);
  cfg.duration_s = duration_s;
  cfg.settle_s = 0;
  cfg.controller.certify = certify;
  double ticks_per_run = 0;
  for (auto _ : state) {
    const study::RunOutcome out = study::SimulateRun(cfg);
    if (out.status == study::RunStatus::kFailed)
      state.SkipWithError(out.message.c_str());
    ticks_per_run = static_cast<double>(out.log.ticks.size());
    benchmark::DoNotOptimize(out.log.ticks.data());
  }
  // Seconds per tick: ticks × iterations / time, inverted.
  state.counters["per_tick"] = benchmark::Counter(
      ticks_per_run, benchmark::Counter::kIsIterationInvariantRate |
                         benchmark::Counter::kInvert);
}

// A run's records written as the run cache writes them, reported per record
// (`per_record`): the CSV (RunCsvWriter into a file under the temporary
// folder, every tick kept) or the binary log's encoding (EncodeRunLog).
void BM_LogRecords(benchmark::State& state, bool csv) {
  study::RunConfig cfg = PaperRun("planar_fixed_point");
  cfg.duration_s = 0.5;
  cfg.controller.certify = false;
  const study::RunOutcome out = study::SimulateRun(cfg);
  const std::string path =
      (std::filesystem::temp_directory_path() / "mfstudy_bench_log.csv")
          .string();
  for (auto _ : state) {
    if (csv) {
      study::RunCsvWriter writer(path, out.log.num_dofs, cfg.log);
      for (const study::TickRecord& r : out.log.ticks) writer.Add(r);
      writer.Close();
    } else {
      benchmark::DoNotOptimize(study::EncodeRunLog(out.log).data());
    }
  }
  std::filesystem::remove(path);
  state.counters["per_record"] =
      benchmark::Counter(static_cast<double>(out.log.ticks.size()),
                         benchmark::Counter::kIsIterationInvariantRate |
                             benchmark::Counter::kInvert);
}

// The converged RNN on a run's own QPs, replayed in order, each warm-started
// from the previous solution with one workspace: the median and mean time of
// one solve (per-solve clock readings), heap allocations per solve, and the
// largest distance from CGAL's exact optimum of each QP.
void BM_StudyQps(benchmark::State& state, const std::string& case_name,
                 long first_tick, long num_ticks) {
  study::RunConfig cfg = PaperRun(case_name);
  cfg.duration_s = (first_tick + num_ticks - 1) / cfg.control_rate_hz;
  cfg.controller.certify = false;
  std::vector<control::VelocityQp> qps;
  long tick = 0;
  study::SimulateRun(cfg, {}, [&](const control::VelocityQp& qp) {
    if (tick++ >= first_tick) qps.push_back(qp);
  });
  const control::RnnOptions options = cfg.controller.rnn;
  double gap_max = 0;
  {
    control::RnnState xi;
    control::RnnWorkspace ws;
    control::RnnSummary sum;
    for (const control::VelocityQp& qp : qps) {
      control::SolveRnnEquilibrium(qp, options, &ws, &xi, &sum);
      const study::ExactQpSolution exact = study::SolveQpExactly(qp);
      if (exact.status == study::ExactQpSolution::Status::kOptimal)
        gap_max = std::max(gap_max,
                           (xi.omega - exact.omega).lpNorm<Eigen::Infinity>());
    }
  }
  std::vector<double> times_s;
  long mallocs = 0, solves = 0, converged = 0;
  for (auto _ : state) {
    control::RnnState xi;
    control::RnnWorkspace ws;
    control::RnnSummary sum;
    control::SolveRnnEquilibrium(qps.front(), options, &ws, &xi, &sum);
    for (const control::VelocityQp& qp : qps) {
      const long before = g_mallocs;
      const auto t0 = std::chrono::steady_clock::now();
      control::SolveRnnEquilibrium(qp, options, &ws, &xi, &sum);
      const auto t1 = std::chrono::steady_clock::now();
      mallocs += g_mallocs - before;
      times_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      converged += sum.status == control::SolveStatus::kConverged;
      ++solves;
    }
  }
  std::sort(times_s.begin(), times_s.end());
  double total = 0;
  for (double t : times_s) total += t;
  state.counters["solve_median_us"] = 1e6 * times_s[times_s.size() / 2];
  state.counters["solve_mean_us"] = 1e6 * total / times_s.size();
  state.counters["mallocs_per_solve"] = double(mallocs) / solves;
  state.counters["converged_share"] = double(converged) / solves;
  state.counters["gap_vs_exact"] = gap_max;
}

const int kRegistered = [] {
  benchmark::RegisterBenchmark("identify/hunt_crossley/1e5_samples",
                               BM_IdentifyHuntCrossley)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("surface/closest_point_1e5/100k_triangles/path",
                               BM_MeshQueries, true)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(
      "surface/closest_point_1e5/100k_triangles/random", BM_MeshQueries, false)
      ->Unit(benchmark::kMillisecond);
  for (bool certify : {false, true}) {
    const std::string tag = certify ? "/certified" : "/uncertified";
    benchmark::RegisterBenchmark(("loop/planar_fixed_point_1kHz" + tag).c_str(),
                                 BM_ClosedLoop, "planar_fixed_point", 1.0,
                                 certify, false, model::Engine::kSimbody)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("loop/iiwa_set_point_100Hz" + tag).c_str(),
                                 BM_ClosedLoop, "iiwa_set_point", 3.0, certify,
                                 false, model::Engine::kSimbody)
        ->Unit(benchmark::kMillisecond);
  }
  // The same runs on the default dynamic plant.
  benchmark::RegisterBenchmark("loop/planar_fixed_point_1kHz/pi_servo",
                               BM_ClosedLoop, "planar_fixed_point", 1.0, true,
                               true, model::Engine::kSimbody)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("loop/iiwa_set_point_100Hz/pi_servo",
                               BM_ClosedLoop, "iiwa_set_point", 3.0, true, true,
                               model::Engine::kSimbody)
      ->Unit(benchmark::kMillisecond);
  // And on MuJoCo, the study's contact law (where the build has MuJoCo).
  if (model::IsAvailable(model::Engine::kMujoco)) {
    benchmark::RegisterBenchmark("loop/planar_fixed_point_1kHz/pi_servo_mujoco",
                                 BM_ClosedLoop, "planar_fixed_point", 1.0, true,
                                 true, model::Engine::kMujoco)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("loop/iiwa_set_point_100Hz/pi_servo_mujoco",
                                 BM_ClosedLoop, "iiwa_set_point", 3.0, true,
                                 true, model::Engine::kMujoco)
        ->Unit(benchmark::kMillisecond);
  }
  // The yardstick: 2000 consecutive ticks of planar_line in contact,
  // all 1501 of iiwa_circle.
  benchmark::RegisterBenchmark("rnn/study_qps/planar_line_2000", BM_StudyQps,
                               "planar_line", 5000, 2000)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("rnn/study_qps/iiwa_circle_1501", BM_StudyQps,
                               "iiwa_circle", 0, 1501)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("log/csv_records/planar_fixed_point",
                               BM_LogRecords, true);
  benchmark::RegisterBenchmark("log/encoded_records/planar_fixed_point",
                               BM_LogRecords, false);
  for (const char* c : {"planar_fixed_point", "iiwa_set_point"}) {
    benchmark::RegisterBenchmark(
        ("plant/prescribed_tick/" + std::string(c)).c_str(), BM_PlantTick, c,
        false, model::Engine::kSimbody);
    benchmark::RegisterBenchmark(
        ("plant/pi_servo_tick/" + std::string(c)).c_str(), BM_PlantTick, c,
        true, model::Engine::kSimbody);
    if (model::IsAvailable(model::Engine::kMujoco))
      benchmark::RegisterBenchmark(
          ("plant/pi_servo_tick_mujoco/" + std::string(c)).c_str(),
          BM_PlantTick, c, true, model::Engine::kMujoco);
  }
  for (int n : {4, 7}) {
    const std::string tag = "/n" + std::to_string(n);
    benchmark::RegisterBenchmark(("tick/exact_certificate" + tag).c_str(),
                                 BM_ExactCertificate, n);
    benchmark::RegisterBenchmark(("tick/primal_dual_certificate" + tag).c_str(),
                                 BM_PrimalDualCertificate, n);
    benchmark::RegisterBenchmark(("tick/assembly_only" + tag).c_str(),
                                 BM_Kinematics, n);
    benchmark::RegisterBenchmark(("tick/rnn_converged" + tag).c_str(),
                                 BM_Converged, n);
    benchmark::RegisterBenchmark(("tick/rnn_sampled" + tag).c_str(), BM_Sampled,
                                 n);
    benchmark::RegisterBenchmark(("tick/rnn_continuous" + tag).c_str(),
                                 BM_Continuous, n);
    benchmark::RegisterBenchmark(("tick/jmpi" + tag).c_str(), BM_Jmpi, n);
    benchmark::RegisterBenchmark(("tick/rnn_plain_euler" + tag).c_str(),
                                 BM_PlainEuler, n);
  }
  return 0;
}();

}  // namespace
}  // namespace mfstudy

BENCHMARK_MAIN();
