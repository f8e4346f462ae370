// Tests for study/run/runner.h's streamed runs: StreamRun sends every record
// to its sink and keeps none, gives the outcome SimulateRun gives, and holds
// memory flat in the run's duration (measured as peak memory of child
// processes, against SimulateRun's, which grows with it).
#include "study/run/runner.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "study/config/config.h"
#include "study/run/metrics.h"
#include "tests/study/run/log_replay.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

RunConfig FixedPoint(double duration_s) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  RunConfig cfg = testing::FindRun(study, "planar_fixed_point", "rnn");
  cfg.duration_s = duration_s;
  cfg.settle_s = 0.5 * duration_s;
  cfg.controller.certify = false;  // the exact solver's heap is not the log's
  return cfg;
}

struct CountingSink : TickSink {
  void Add(const TickRecord& r) override {
    ++added;
    last_t = r.t_s;
  }
  void Discard() override { ++discarded; }
  size_t added{0}, discarded{0};
  double last_t{-1};
};

nlohmann::json WithoutWall(nlohmann::json m) {
  m.erase("wall_s");
  return m;
}

TEST(RunnerTest, AStreamedRunIsTheSameRunWithoutItsLog) {
  const RunConfig cfg = FixedPoint(0.7);
  const RunOutcome kept = SimulateRun(cfg);
  CountingSink sink;
  const RunOutcome streamed = StreamRun(cfg, &sink, false);
  ASSERT_GT(kept.log.ticks.size(), 600u);
  EXPECT_EQ(sink.added, kept.log.ticks.size());
  EXPECT_EQ(sink.last_t, kept.log.ticks.back().t_s);
  EXPECT_EQ(sink.discarded, 0u);
  EXPECT_TRUE(streamed.log.ticks.empty());
  EXPECT_EQ(streamed.status, kept.status);
  EXPECT_EQ(streamed.reasons, kept.reasons);
  EXPECT_EQ(ToJson(streamed.solver), ToJson(kept.solver));
  // The metrics computed as the run went equal those of its whole log.
  EXPECT_EQ(WithoutWall(ToJson(streamed.metrics)),
            WithoutWall(ToJson(kept.metrics)));
  EXPECT_EQ(WithoutWall(ToJson(CalcRunMetrics(cfg, kept))),
            WithoutWall(ToJson(kept.metrics)));
  EXPECT_EQ(ToJson(streamed.limit_events), ToJson(CalcLimitEvents(cfg, kept)));
}

// A sink that fails (a full disk) fails the caller, not the run.
TEST(RunnerTest, ASinkThatFailsThrows) {
  struct Failing : TickSink {
    void Add(const TickRecord&) override {
      throw std::runtime_error("disk full");
    }
    void Discard() override {}
  } sink;
  EXPECT_THROW(StreamRun(FixedPoint(0.1), &sink, false), std::runtime_error);
}

// Peak memory [KB] of a child process that runs the study's run.
long PeakKbOfAChildRunning(double duration_s, bool streamed) {
  const pid_t pid = fork();
  if (pid == 0) {
    const RunConfig cfg = FixedPoint(duration_s);
    CountingSink sink;
    const RunOutcome out =
        streamed ? StreamRun(cfg, &sink, false) : SimulateRun(cfg);
    _exit(out.status == RunStatus::kFailed ? 1 : 0);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return usage.ru_maxrss;
}

// Ten times longer: a kept log grows by about 0.7 kB a tick (here 6000
// ticks more, above 3 MB); a streamed run's memory stays within 1 MB.
TEST(RunnerTest, AStreamedRunsMemoryIsFlatInItsDuration) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer keeps freed memory in quarantine: peak memory then
  // grows with every allocation, freed or not.
  GTEST_SKIP() << "peak memory is not the program's under AddressSanitizer";
#endif
  const long kept_short = PeakKbOfAChildRunning(1.0, false),
             kept_long = PeakKbOfAChildRunning(10.0, false);
  const long streamed_short = PeakKbOfAChildRunning(1.0, true),
             streamed_long = PeakKbOfAChildRunning(10.0, true);
  EXPECT_GT(kept_long - kept_short, 3000) << "the measure sees a log grow";
  EXPECT_LT(streamed_long - streamed_short, 1000);
  std::printf("kept %ld -> %ld KB, streamed %ld -> %ld KB\n", kept_short,
              kept_long, streamed_short, streamed_long);
}

// An online estimator's k̂_f is what the controller uses: on a surface that
// stiffens threefold at 2 s, RLS's estimate follows the material's stiffness
// (logged every tick) to within 5 % within 1.5 s and stays there, where the
// fixed k̂_f
// stays at its prior.
TEST(RunnerTest, AnEstimatorGivesTheControllerItsEstimate) {
  RunConfig cfg = FixedPoint(4.0);
  cfg.reference.force_N = 2;
  cfg.plant.contact.stiffness_N_per_m = 1000;
  cfg.plant.contact.stiffness_schedule = {{2.0, 3000, 0}};
  const RunOutcome fixed = SimulateRun(cfg);
  cfg.controller.k_f_estimator = KfEstimatorConfig{};
  cfg.controller.k_f_estimator->prior = {1000, 1000, 1};
  cfg.controller.k_f_estimator->rls.forgetting = 0.995;
  const RunOutcome rls = SimulateRun(cfg);
  ASSERT_NE(rls.status, RunStatus::kFailed) << rls.message;
  for (const TickRecord& r : fixed.log.ticks)
    ASSERT_EQ(r.k_f_hat_N_per_m, 1000);
  bool stepped = false;
  for (const TickRecord& r : rls.log.ticks) {
    if (!(r.depth_m > 0)) continue;
    EXPECT_EQ(r.k_f_true_N_per_m, r.t_s < 2.0 ? 1000 : 3000) << r.t_s;
    stepped = stepped || r.t_s >= 2.0;
  }
  ASSERT_TRUE(stepped);
  const KfEstimateMetrics& k = rls.metrics.k_f_estimate;
  EXPECT_NEAR(k.final_N_per_m.value(), 3000, 150);
  EXPECT_EQ(k.final_true_N_per_m, 3000);
  ASSERT_TRUE(k.within_5pct_since_s);
  EXPECT_GT(*k.within_5pct_since_s, 2.0);
  EXPECT_LT(*k.within_5pct_since_s, 3.5);
  EXPECT_TRUE(k.within_2sd_fraction);
  EXPECT_FALSE(fixed.metrics.k_f_estimate.within_5pct_since_s);
  EXPECT_NEAR(fixed.metrics.k_f_estimate.final_relative_error.value(),
              2.0 / 3.0, 1e-12);
}

// On prescribed joints a command delayed by d ticks moves the joints by the
// command of d ticks before: q_k = q0 + Δt Σ_{j < k−d} ω_j, zero speed
// before the first arrives; a controller reading samples d' ticks old starts
// as the undelayed one and then commands differently.
TEST(RunnerTest, ACommandDelayShiftsTheJointsMotionByItsTicks) {
  RunConfig cfg = FixedPoint(0.2);
  cfg.delay.command_ticks = 3;
  const RunOutcome out = SimulateRun(cfg);
  const std::vector<TickRecord>& t = out.log.ticks;
  ASSERT_GT(t.size(), 100u);
  const double dt = cfg.tick_s();
  Eigen::VectorXd q = t[0].q;
  double worst = 0;
  for (size_t k = 1; k < t.size(); ++k) {
    if (k >= 4) q += dt * t[k - 4].omega;  // the command that arrived at k − 1
    worst = std::max(worst, (t[k].q - q).lpNorm<Eigen::Infinity>());
    if (k <= 3) {
      EXPECT_EQ(t[k].dq.norm(), 0.0) << "tick " << k;
    }
  }
  EXPECT_LT(worst, 1e-12);
  RunConfig late = FixedPoint(0.2);
  late.delay.measurement_ticks = 2;
  const RunOutcome read_late = SimulateRun(late);
  const RunOutcome now = SimulateRun(FixedPoint(0.2));
  EXPECT_EQ(read_late.log.ticks[0].omega, now.log.ticks[0].omega);
  EXPECT_NE(read_late.log.ticks[50].omega, now.log.ticks[50].omega);
}

// The jitter's draws come from the run's seed: the same seed gives the same
// run, another seed another, and the sensors' draws are not disturbed.
TEST(RunnerTest, CommandJitterIsSeeded) {
  RunConfig cfg = FixedPoint(0.2);
  cfg.delay.jitter_s = 0.5 * cfg.tick_s();
  const RunOutcome a = SimulateRun(cfg), b = SimulateRun(cfg);
  cfg.seed += 1;
  const RunOutcome c = SimulateRun(cfg);
  const RunOutcome none = SimulateRun(FixedPoint(0.2));
  EXPECT_EQ(a.log.ticks.back().q, b.log.ticks.back().q);
  EXPECT_NE(a.log.ticks.back().q, c.log.ticks.back().q);
  EXPECT_NE(a.log.ticks.back().q, none.log.ticks.back().q);
}

}  // namespace
}  // namespace mfstudy::study
