// Tests for data/studies/dynamic.json as a whole: the paper's cases on the
// prescribed, PI velocity and position-loop plants, and the bandwidth sweeps.
// The tables docs/dynamics.md shows are recomputed from the runs.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "study/config/config.h"
#include "study/run/runner.h"
#include "tests/study/run/shipped_study.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

class DynamicStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    study_ = SimulateShippedStudy("dynamic.json");
  }
  static const SimulatedRun& Get(const std::string& key) {
    return study_.Get(key);
  }
  static inline SimulatedStudy study_;
};

// A run's cells: its status and reasons' kinds, the time out of contact after
// the first contact, the largest normal force, position and (iiwa)
// orientation errors after settle_s, the steady and mean ‖τ‖.
std::string RunCells(const RunOutcome& o) {
  const RunMetrics& m = o.metrics;
  const std::string status = StatusWithKinds(o);
  const bool touched = m.contact.first_contact_s >= 0;
  return status + " | " + (touched ? FormatNumber(m.contact.lost_s) : "never") +
         " | " + FormatNumber(m.settled.normal_force_N) + " | " +
         FormatNumber(m.settled.position_m) + " | " +
         (m.settled.orientation_rad ? FormatNumber(*m.settled.orientation_rad)
                                    : "") +
         " | " + FormatNumber(m.steady_tau_norm_Nm) + " | " +
         FormatNumber(m.mean_tau_norm_Nm);
}

// The reduction of ‖τ‖ by the optimising run over its no-optimisation twin
// on one plant, as the paper reports it: steady ‖τ‖ at a fixed point, mean
// ‖τ‖ on a path; empty for a case without the twin.
std::string Reduction(const std::map<std::string, SimulatedRun>& runs,
                      const std::string& case_name, const std::string& plant) {
  const auto noopt = runs.find(case_name + "/" + plant + "_rnn_noopt");
  if (noopt == runs.end()) return "";
  const RunMetrics& a = noopt->second.outcome.metrics;
  const RunMetrics& b =
      runs.at(case_name + "/" + plant + "_rnn").outcome.metrics;
  const bool fixed = case_name.find("_point") != std::string::npos;
  const double without = fixed ? a.steady_tau_norm_Nm : a.mean_tau_norm_Nm;
  const double with = fixed ? b.steady_tau_norm_Nm : b.mean_tau_norm_Nm;
  return FormatNumber(100 * (without - with) / without, "%.1f %%");
}

std::string PlantName(const RunConfig& cfg) {
  if (cfg.plant.tracking == model::Tracking::kPrescribed) return "prescribed";
  std::string name(model::ToString(cfg.plant.servo.kind));
  name += " " + FormatNumber(cfg.plant.servo.bandwidth_hz) + " Hz";
  if (cfg.plant.friction.coulomb_Nm.size() > 0) name += ", friction";
  if (cfg.delay.any())
    name += ", delay " + std::to_string(cfg.delay.command_ticks) + "+" +
            std::to_string(cfg.delay.measurement_ticks) + " ticks, jitter " +
            FormatNumber(1e3 * cfg.delay.jitter_s) + " ms";
  if (cfg.sensors.force_cutoff_hz > 0)
    name +=
        ", force filter " + FormatNumber(cfg.sensors.force_cutoff_hz) + " Hz";
  return name;
}

constexpr const char* kHeader =
    " | status | lost contact [s] | normal force error [N] | position "
    "error [m] | orientation error [rad] | steady ‖τ‖ [N m] | mean ‖τ‖ [N m] |";

// Every paper case on each plant, run by run, and the torque reduction per
// plant: the table docs/dynamics.md shows.
TEST_F(DynamicStudyTest, DocumentedTablesAreTheResults) {
  std::string runs_table = std::string("| case | run | plant") + kHeader +
                           "\n| --- | --- | --- | --- | --- | --- | --- | --- "
                           "| --- | --- |\n";
  std::string reductions =
      "| case | prescribed | pi_velocity | position |\n| --- | --- | --- | "
      "--- |\n";
  std::string sweeps = std::string("| case | bandwidth [Hz]") + kHeader +
                       "\n| --- | --- | --- | --- | --- | --- | --- | --- | "
                       "--- |\n";
  std::string last_case;
  for (const std::string& key : study_.order) {
    const SimulatedRun& r = Get(key);
    const RunConfig& cfg = r.config;
    if (!cfg.sweep_values.empty()) {
      sweeps += "| " + cfg.case_name + " | " +
                FormatNumber(cfg.plant.servo.bandwidth_hz) + " | " +
                RunCells(r.outcome) + " |\n";
      continue;
    }
    const std::string run = cfg.run_name.substr(cfg.run_name.find('_') + 1);
    runs_table += "| " + cfg.case_name + " | " + run + " | " + PlantName(cfg) +
                  " | " + RunCells(r.outcome) + " |\n";
    if (cfg.case_name != last_case) {
      last_case = cfg.case_name;
      const std::string k = Reduction(study_.runs, cfg.case_name, "kin");
      if (!k.empty())
        reductions += "| " + cfg.case_name + " | " + k + " | " +
                      Reduction(study_.runs, cfg.case_name, "pi") + " | " +
                      Reduction(study_.runs, cfg.case_name, "pos") + " |\n";
    }
  }
  testing::ExpectDocumentedTable("docs/dynamics.md", "runs", runs_table);
  testing::ExpectDocumentedTable("docs/dynamics.md", "reductions", reductions);
  testing::ExpectDocumentedTable("docs/dynamics.md", "bandwidth", sweeps);
}

// What the default dynamic plant must keep of the paper: every case that is
// ok on prescribed joints keeps contact after its first on the PI servo, and
// the planar fixed point's steady force error stays within 0.05 N.
TEST_F(DynamicStudyTest, ThePiServoKeepsThePapersContact) {
  for (const std::string& key : study_.order) {
    const SimulatedRun& r = Get(key);
    if (!r.config.sweep_values.empty() ||
        r.config.run_name.rfind("kin_", 0) != 0 ||
        r.outcome.status != RunStatus::kOk)
      continue;
    const std::string pi =
        r.config.case_name + "/pi_" + r.config.run_name.substr(4);
    SCOPED_TRACE(pi);
    const RunMetrics& m = Get(pi).outcome.metrics;
    EXPECT_GE(m.contact.first_contact_s, 0);
    EXPECT_EQ(m.contact.losses, 0);
  }
  EXPECT_LE(
      Get("planar_fixed_point/pi_rnn").outcome.metrics.settled.normal_force_N,
      0.05);
}

}  // namespace
}  // namespace mfstudy::study
