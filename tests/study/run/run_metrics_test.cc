// Tests for study/run/run_metrics.h and run_outcome.h: each type read back
// from its JSON is the value written (every optional both set and unset, a
// bound of +inf written as null), real runs' results round-trip, and an entry
// with a key missing or misspelt is refused by name.
#include "study/run/run_metrics.h"

#include <gtest/gtest.h>

#include <limits>

#include "study/config/config.h"
#include "study/run/run_outcome.h"
#include "study/run/runner.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

// Every member set, the optionals too, some to values JSON cannot hold.
RunResult FullResult() {
  RunResult r;
  r.status = RunStatus::kDegraded;
  r.message = "m";
  r.reasons = {"lost contact"};
  r.reason_kinds = {{ReasonKind::kLostContact, 0.25, "s"}};
  SolverSummary& s = r.solver;
  s.ticks = 10;
  s.status_counts[static_cast<int>(control::SolveStatus::kConverged)] = 9;
  s.status_counts[static_cast<int>(control::SolveStatus::kInfeasible)] = 1;
  s.solver = "rnn_converged";
  s.kkt_residual_max = 1e-11;
  s.bounds_repaired_ticks = 2;
  s.command_outside_bounds_ticks = 3;
  s.newton_iterations_mean = 4.5;
  s.g_max = -std::numeric_limits<double>::infinity();  // no tick: null
  s.certificate = CertificateSummary{
      1e-9, std::numeric_limits<double>::infinity(), 1, 2, 3, 4};
  RunMetrics& m = r.metrics;
  m.steady_tau_norm_Nm = 1.5;
  m.J_tau_Nms = 2.5;
  m.settled = {1e-3, 0.2, 0.1, 0.01};
  m.since_contact = ErrorMaxima{2e-3, 0.4, 0.3, 0.02};
  m.contact = {0.5, -1e-4, 2, 0.25, 0.2, 1.0};
  m.violations = {1, 2, 3};
  m.link_penetrations = {{"forearm", 0.01, 7, 0.75}};
  m.chattering = {1, 2, 3};
  m.rnn_gap_max = 1e-9;
  m.rnn_gap_bound_max = std::numeric_limits<double>::infinity();
  m.kkt_residual_max = 1e-11;
  m.k_f_estimate.final_N_per_m = 1000;
  m.k_f_estimate.within_2sd_fraction = 0.9;
  StiffnessSegment seg;
  seg.from_k_material = 1000;
  seg.to_k_material = 2000;
  seg.recovered = true;
  seg.offline_fit = {"linear", "converged", std::nullopt,
                     OfflineFit::Values{2000, 5, 2000, 0, std::nullopt}};
  StiffnessSegment too_few;
  too_few.offline_fit = {"linear", "too_few_samples", std::nullopt,
                         std::nullopt};
  m.k_f_estimate.segments = {seg, too_few};
  m.servo = ServoMetrics{0.2, 3.5, 0.1, 4, 0.25};
  ForceStabilityMetrics f;
  f.verdict = StabilityVerdict::kLimitCycle;
  f.growth_rate_per_s = -0.5;
  f.first_envelope_N = 10;
  f.last_envelope_N = 9;
  f.windows = 80;
  f.window_ticks = 25;
  f.floor_N = 1e-6;
  f.since_s = 0.01;
  f.predicted = ForceStabilityMetrics::Prediction{
      300, 1.05, 48.8, std::numeric_limits<double>::infinity(), 577};
  m.force_stability = f;
  m.simulated_s = 1;
  m.wall_s = 0.5;
  r.limit_events = {
      {3, JointBound::kQMin, LimitEventKind::kExceeded, 1, 2, -1.01}};
  return r;
}

TEST(RunMetricsTest, EachTypeReadsBackAsWritten) {
  const RunResult r = FullResult();
  // As a reader sees it: the text written (an infinity there is null).
  const json j = json::parse(ToJson(r).dump());
  const RunResult back = RunResultFromJson(j);
  EXPECT_EQ(ToJson(back).dump(), j.dump());
  EXPECT_TRUE(j["solver"]["g_max"].is_null());
  EXPECT_TRUE(j["solver"]["rnn_gap_bound_max"].is_null());
  EXPECT_EQ(back.solver.certificate->rnn_gap_bound_max,
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.metrics.rnn_gap_bound_max,
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.solver.count(control::SolveStatus::kInfeasible), 1);
  EXPECT_EQ(back.metrics.since_contact->orientation_rad, 0.02);
  EXPECT_EQ(back.limit_events.at(0).bound, JointBound::kQMin);
  EXPECT_EQ(back.metrics.servo->saturated_ticks, 4);
  EXPECT_EQ(back.metrics.force_stability->verdict,
            StabilityVerdict::kLimitCycle);
  EXPECT_FALSE(back.metrics.force_stability->frequency_hz);
  EXPECT_TRUE(
      j["metrics"]["force_stability"]["predicted"]["critical_ratio"].is_null());
  EXPECT_EQ(back.metrics.force_stability->predicted->critical_ratio,
            std::numeric_limits<double>::infinity());
  EXPECT_FALSE(back.metrics.k_f_estimate.segments[1].offline_fit.values);
  EXPECT_FALSE(back.metrics.k_f_estimate.segments[0]
                   .offline_fit.values->rms_N.has_value());
  // Unset: no orientation, never touched, not certified, failed at start.
  RunResult bare;
  const json b = ToJson(bare);
  EXPECT_FALSE(b["metrics"].contains("max_orientation_error_rad"));
  EXPECT_TRUE(b["metrics"]["max_position_error_since_contact_m"].is_null());
  EXPECT_FALSE(b["metrics"].contains("rnn_gap_max"));
  EXPECT_FALSE(b["metrics"].contains("servo"));  // prescribed joints
  EXPECT_FALSE(b["metrics"].contains("force_stability"));
  EXPECT_EQ(b["solver"],
            (json{{"ticks", 0}, {"status_counts", json::object()}}));
  EXPECT_EQ(ToJson(RunResultFromJson(b)), b);
}

// A real run's result, certified, with its orientation task.
TEST(RunMetricsTest, ARunsResultRoundTrips) {
  const StudyConfig study =
      LoadStudy(std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json");
  RunConfig cfg = testing::FindRun(study, "planar_fixed_point", "rnn");
  cfg.duration_s = 0.05;
  cfg.settle_s = 0.01;
  cfg.orientation.enabled = true;
  const RunOutcome out = SimulateRun(cfg);
  ASSERT_TRUE(out.solver.certificate);
  const json j = ToJson(static_cast<const RunResult&>(out));
  EXPECT_EQ(ToJson(RunResultFromJson(json::parse(j.dump()))), j);
  EXPECT_TRUE(j["metrics"].contains("max_orientation_error_rad"));
}

TEST(RunMetricsTest, AMissingOrMisspeltKeyIsRefusedByName) {
  json j = ToJson(FullResult());
  j["metrics"]["J_tau_Nm"] = j["metrics"]["J_tau_Nms"];
  j["metrics"].erase("J_tau_Nms");
  try {
    RunResultFromJson(j);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("J_tau_Nms"), std::string::npos)
        << e.what();
  }
  j = ToJson(FullResult());
  j["limit_events"][0]["bound"] = "q_mx";
  EXPECT_THROW(RunResultFromJson(j), std::runtime_error);
  j = ToJson(FullResult());
  j["solver"]["status_counts"]["convergd"] = 1;
  EXPECT_THROW(RunResultFromJson(j), std::runtime_error);
}

}  // namespace
}  // namespace mfstudy::study
