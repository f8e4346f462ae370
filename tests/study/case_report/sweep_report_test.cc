// Tests for study/case_report/sweep_report.h: a sweep's summary counted by
// hand from hand-written results, the torque reduction's pairs and median,
// and which figures a sweep gets.
#include "study/case_report/sweep_report.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

RunConfig MakeRun(const std::string& base, const std::string& suffix,
                  bool optimise, json values) {
  RunConfig c;
  c.case_name = "c";
  c.study_run_name = base;
  c.run_name = base + "-" + suffix;
  c.controller.variant = optimise ? Variant::kRnn : Variant::kRnnNoOpt;
  c.controller.formulation.optimise = optimise;
  c.sweep_values = std::move(values);
  return c;
}

RunResult Result(RunStatus status, double force_error, double position_error,
                 double j_tau, int losses, int limit_ticks) {
  RunResult r;
  r.status = status;
  if (status != RunStatus::kOk) {
    r.reasons = {"why"};
    r.reason_kinds = {{ReasonKind::kJointPosition, 1, "rad"}};
  }
  r.message.clear();
  r.metrics.settled.normal_force_N = force_error;
  r.metrics.settled.position_m = position_error;
  r.metrics.J_tau_Nms = j_tau;
  r.metrics.contact.first_contact_s = 0.5;
  r.metrics.contact.losses = losses;
  r.metrics.violations.joint_position = limit_ticks;
  return r;
}

struct Sweep {
  std::vector<RunConfig> configs;
  CaseResults runs;
  std::vector<const RunConfig*> pointers() const {
    std::vector<const RunConfig*> p;
    for (const RunConfig& c : configs) p.push_back(&c);
    return p;
  }
};

// Three samples of k_f, each run with and without the τ term.
Sweep MakeSweep() {
  Sweep s;
  const double kf[] = {100, 1000, 10000};
  for (int i = 0; i < 3; ++i) {
    const std::string suffix = "r" + std::to_string(i);
    s.configs.push_back(MakeRun("rnn", suffix, true, {{"plant.k", kf[i]}}));
    s.configs.push_back(MakeRun("noopt", suffix, false, {{"plant.k", kf[i]}}));
  }
  s.configs[2].report.force_band_N = 0.05;  // rnn-r1's own, tighter band
  // rnn: J_τ 8, 9, 3; noopt: 10, 10, 4 → reductions 0.2, 0.1, 0.25.
  s.runs["rnn-r0"] = Result(RunStatus::kOk, 0.1, 0.001, 8, 0, 0);
  s.runs["rnn-r1"] =
      Result(RunStatus::kOk, 0.1, 0.001, 9, 0, 0);  // outside 0.05 N
  s.runs["rnn-r2"] = Result(RunStatus::kDegraded, 2.0, 0.01, 3, 1, 4);
  s.runs["noopt-r0"] = Result(RunStatus::kOk, 0.2, 0.002, 10, 0, 0);
  s.runs["noopt-r1"] = Result(RunStatus::kFailed, 0.3, 0.02, 10, 0, 0);
  s.runs["noopt-r2"] = Result(RunStatus::kOk, 0.4, 0.004, 4, 0, 0);
  return s;
}

TEST(SweepReportTest, SummaryCountsEachRunByItsOwnBands) {
  const Sweep s = MakeSweep();
  ASSERT_TRUE(IsSwept(s.pointers()));
  const json sum = SummarizeSweep(s.pointers(), s.runs);
  EXPECT_EQ(sum["runs"], 6);
  EXPECT_EQ(sum["keys"], json::array({"plant.k"}));
  EXPECT_EQ(sum["status_counts"],
            (json{{"ok", 4}, {"degraded", 1}, {"failed", 1}}));
  ASSERT_EQ(sum["groups"].size(), 2u);
  const json& rnn = sum["groups"][0];
  EXPECT_EQ(rnn["run"], "rnn");
  EXPECT_EQ(rnn["runs"], 3);
  EXPECT_EQ(rnn["ok"], 2);
  EXPECT_EQ(rnn["within_limits"], 2);
  ASSERT_EQ(rnn["limit_exceptions"].size(), 1u);
  EXPECT_EQ(rnn["limit_exceptions"][0]["run"], "rnn-r2");
  EXPECT_EQ(rnn["limit_exceptions"][0]["explanation"], "unexplained");
  EXPECT_EQ(rnn["limit_exceptions_by_explanation"]["unexplained"], 1);
  EXPECT_EQ(rnn["force_within_band"], 1);  // r0; r1 has 0.05 N, r2 2 N
  EXPECT_EQ(rnn["position_within_band"], 2);
  EXPECT_EQ(rnn["kept_contact"], 2);
  const json& noopt = sum["groups"][1];
  EXPECT_EQ(noopt["failed"], 1);
  EXPECT_EQ(noopt["force_within_band"], 3);
  EXPECT_EQ(noopt["position_within_band"], 2);  // 0.02 m is outside 5 mm
  const json& t = sum["torque_reduction"];
  EXPECT_EQ(t["pairs"], 3);
  EXPECT_NEAR(t["min"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(t["median"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(t["max"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(t["by_run"]["rnn-r2"].get<double>(), 0.25, 1e-12);
  std::vector<std::string> failing;
  for (const json& f : sum["failing"]) failing.push_back(f["run"]);
  // In study order.
  EXPECT_EQ(failing, (std::vector<std::string>{"noopt-r1", "rnn-r2"}));
  EXPECT_EQ(sum["failing"][1]["reasons"], json::array({"why"}));
}

// A run past a joint bound is explained by the first rule that holds: the
// QP was infeasible; only angles, by no more than the encoders' error; only
// the contact torque, with a plant whose force the controller's model does
// not predict; else it is unexplained.
TEST(SweepReportTest, LimitExceptionsAreExplainedByRule) {
  auto explain = [](const RunConfig& c, const RunResult& r) {
    const CaseResults runs = {{c.run_name, r}};
    return SummarizeSweep({&c}, runs)["groups"][0]["limit_exceptions"][0];
  };
  RunConfig c = MakeRun("rnn", "r0", true, {{"k", 1}});
  c.bounds.q_min = Eigen::VectorXd::Constant(2, -1);
  c.bounds.q_max = Eigen::VectorXd::Constant(2, 1);
  c.plant.contact.law = model::ContactLaw::kLinear;
  c.plant.contact.stiffness_N_per_m = c.controller.k_f_N_per_m = 1000;
  RunResult angles = Result(RunStatus::kDegraded, 0.1, 0.001, 1, 0, 3);
  angles.limit_events = {
      {2, JointBound::kQMax, LimitEventKind::kExceeded, 0, 0, 1 + 3e-5}};
  EXPECT_EQ(explain(c, angles)["explanation"], "unexplained");
  c.sensors.encoder_noise_rad = 1e-5;  // 4 sigma = 4e-5 ≥ 3e-5
  EXPECT_EQ(explain(c, angles)["explanation"], "encoder_error");
  c.sensors.encoder_noise_rad = 0.5e-5;  // 2e-5 < 3e-5
  EXPECT_EQ(explain(c, angles)["explanation"], "unexplained");
  c.sensors.encoder_bias_rad = -1e-5;  // 2e-5 + 1e-5 ≥ 3e-5
  EXPECT_EQ(explain(c, angles)["explanation"], "encoder_error");
  RunResult torque = Result(RunStatus::kDegraded, 0.1, 0.001, 1, 0, 0);
  torque.metrics.violations.joint_torque = 7;
  EXPECT_EQ(explain(c, torque)["explanation"], "unexplained");
  c.plant.contact.friction_coefficient = 0.3;
  EXPECT_EQ(explain(c, torque)["explanation"], "force_model");
  c.plant.contact.friction_coefficient = 0;
  c.controller.k_f_N_per_m = 2000;
  EXPECT_EQ(explain(c, torque)["explanation"], "force_model");
  torque.solver
      .status_counts[static_cast<int>(control::SolveStatus::kInfeasible)] = 4;
  EXPECT_EQ(explain(c, torque)["explanation"], "infeasible");
  EXPECT_NE(explain(c, torque)["detail"].get<std::string>().find("4 ticks"),
            std::string::npos);
}

// Runs pair by their swept values, not by their order or names.
TEST(SweepReportTest, PairsShareSweptValues) {
  Sweep s = MakeSweep();
  std::swap(s.configs[1].sweep_values, s.configs[3].sweep_values);
  const json t = SummarizeSweep(s.pointers(), s.runs)["torque_reduction"];
  EXPECT_EQ(t["pairs"], 3);
  // rnn-r0 (k 100) now pairs with noopt-r1 (J_τ 10): 0.2; rnn-r1 (k 1000)
  // with noopt-r0 (10): 0.1.
  EXPECT_NEAR(t["by_run"]["rnn-r0"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(t["by_run"]["rnn-r1"].get<double>(), 0.1, 1e-12);
  for (RunConfig& c : s.configs) c.controller.formulation.optimise = true;
  EXPECT_EQ(SummarizeSweep(s.pointers(), s.runs)["torque_reduction"]["pairs"],
            0);
}

// Distributions for the three measures, and each against a numeric key; a
// key of strings has no axis.
TEST(SweepReportTest, FiguresForNumericKeys) {
  Sweep s = MakeSweep();
  for (size_t i = 0; i < s.configs.size(); ++i)
    s.configs[i].sweep_values["surface.type"] = i / 2 ? "plane" : "cylinder";
  const json sum = SummarizeSweep(s.pointers(), s.runs);
  const std::filesystem::path dir =
      testing::UniqueTempDir("mfstudy_sweep_report_test");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const json figures = WriteSweepFigures("c", s.pointers(), s.runs, sum, dir);
  std::vector<std::string> srcs;
  for (const json& f : figures) {
    srcs.push_back(f["src"]);
    EXPECT_FALSE(f["caption"].get<std::string>().empty());
    EXPECT_TRUE(
        std::filesystem::exists(dir / f["src"].get<std::string>().substr(8)))
        << f["src"];
  }
  EXPECT_EQ(srcs, (std::vector<std::string>{
                      "figures/c_sweep_max_normal_force_error_N_cdf.png",
                      "figures/c_sweep_max_position_error_m_cdf.png",
                      "figures/c_sweep_torque_reduction_cdf.png",
                      "figures/c_sweep_max_normal_force_error_N_vs_plant_k.png",
                      "figures/c_sweep_max_position_error_m_vs_plant_k.png",
                      "figures/c_sweep_torque_reduction_vs_plant_k.png"}));
  std::filesystem::remove_all(dir);
}

TEST(SweepReportTest, StabilityRowsBracketTheSimulatedBoundary) {
  // Delay 0: converging at r = 1, 2, 4, not at 8 (a later converging run at
  // 16 does not move the boundary); delay 1: not converging from r = 2.
  using V = StabilityVerdict;
  const std::vector<StabilityCell> cells = {
      {1, 0, V::kConverging, 6.0},  {2, 0, V::kConverging, 6.0},
      {4, 0, V::kConverging, 6.0},  {8, 0, V::kLimitCycle, 6.0},
      {16, 0, V::kConverging, 6.0}, {1, 1, V::kConverging, 3.0},
      {2, 1, V::kDiverging, 3.0},   {4, 1, V::kDiverging, 3.0}};
  const std::vector<StabilityRow> rows = CalcStabilityRows(cells);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].delay_ticks, 0);
  EXPECT_EQ(*rows[0].last_converging_ratio, 4);
  EXPECT_EQ(*rows[0].first_not_converging_ratio, 8);
  EXPECT_EQ(*rows[0].predicted_critical_ratio, 6);
  EXPECT_EQ(rows[0].converging, 4);
  EXPECT_EQ(rows[0].limit_cycle, 1);
  EXPECT_EQ(*rows[1].last_converging_ratio, 1);
  EXPECT_EQ(*rows[1].first_not_converging_ratio, 2);
  EXPECT_EQ(rows[1].diverging, 2);
  // One ratio is no map.
  EXPECT_TRUE(CalcStabilityRows({cells[0], cells[5]}).empty());

  // From results: the summary's rows and the map among the figures.
  Sweep s = MakeSweep();
  for (size_t i = 0; i < s.configs.size(); ++i) {
    RunConfig& c = s.configs[i];
    c.plant.contact.stiffness_N_per_m = 1000;
    c.controller.k_f_N_per_m = 1000.0 / (1 + i);
    ForceStabilityMetrics f;
    f.verdict = i < 3 ? V::kConverging : V::kDiverging;
    f.predicted =
        ForceStabilityMetrics::Prediction{1.0 + i, 1, 0, 3.5, std::nullopt};
    s.runs.at(c.run_name).metrics.force_stability = f;
  }
  const json sum = SummarizeSweep(s.pointers(), s.runs);
  const json row = sum.at("stability").at("rows").at(0);
  EXPECT_EQ(row["last_converging_ratio"], 3.0);
  EXPECT_EQ(row["first_not_converging_ratio"], 4.0);
  EXPECT_EQ(row["predicted_critical_ratio"], 3.5);
  const std::filesystem::path dir =
      testing::UniqueTempDir("mfstudy_sweep_report_test");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const json figures = WriteSweepFigures("c", s.pointers(), s.runs, sum, dir);
  EXPECT_EQ(figures.back()["src"], "figures/c_sweep_stability_map.png");
  EXPECT_TRUE(std::filesystem::exists(dir / "c_sweep_stability_map.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mfstudy::study
