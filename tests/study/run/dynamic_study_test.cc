// Tests for data/studies/dynamic.json as a whole: the paper's cases on the
// prescribed, PI velocity and position-loop plants, and the bandwidth sweeps.
// The tables docs/dynamics.md shows are recomputed from the runs.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "study/config/config.h"
#include "study/run/runner.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

struct DynamicRun {
  RunConfig config;
  RunOutcome outcome;
};

class DynamicStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const StudyConfig study = LoadStudy(std::string(MFSTUDY_SOURCE_DIR) +
                                        "/data/studies/dynamic.json");
    std::vector<DynamicRun> results(study.runs.size());
    for (size_t i = 0; i < study.runs.size(); ++i) {
      results[i].config = study.runs[i];
      results[i].config.controller.certify = false;  // no table reads it
      results[i].config.log.csv = false;
    }
    auto work = [&](size_t first) {
      for (size_t i = first; i < results.size(); i += 2)
        results[i].outcome = SimulateRun(results[i].config);
    };
    std::thread other(work, 1);
    work(0);
    other.join();
    for (DynamicRun& r : results) {
      order_.push_back(r.config.case_name + "/" + r.config.run_name);
      runs_[order_.back()] = std::move(r);
    }
  }
  static const DynamicRun& Get(const std::string& key) { return runs_.at(key); }
  static inline std::vector<std::string> order_;  // study order
  static inline std::map<std::string, DynamicRun> runs_;
};

std::string Num(double x, const char* format = "%.3g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

// A run's cells: its status and reasons' kinds, the time out of contact after
// the first contact, the largest normal force, position and (iiwa)
// orientation errors after settle_s, the steady and mean ‖τ‖.
std::string RunCells(const RunOutcome& o) {
  const RunMetrics& m = o.metrics;
  std::string status(ToString(o.status)), kinds;
  for (const ReasonTag& t : o.reason_kinds)
    if (kinds.find(ToString(t.kind)) == std::string::npos)
      kinds += (kinds.empty() ? "" : ", ") + std::string(ToString(t.kind));
  if (!kinds.empty()) status += " (" + kinds + ")";
  const bool touched = m.contact.first_contact_s >= 0;
  return status + " | " + (touched ? Num(m.contact.lost_s) : "never") + " | " +
         Num(m.settled.normal_force_N) + " | " + Num(m.settled.position_m) +
         " | " +
         (m.settled.orientation_rad ? Num(*m.settled.orientation_rad) : "") +
         " | " + Num(m.steady_tau_norm_Nm) + " | " + Num(m.mean_tau_norm_Nm);
}

// The reduction of ‖τ‖ by the optimising run over its no-optimisation twin
// on one plant, as the paper reports it: steady ‖τ‖ at a fixed point, mean
// ‖τ‖ on a path; empty for a case without the twin.
std::string Reduction(const std::map<std::string, DynamicRun>& runs,
                      const std::string& case_name, const std::string& plant) {
  const auto noopt = runs.find(case_name + "/" + plant + "_rnn_noopt");
  if (noopt == runs.end()) return "";
  const RunMetrics& a = noopt->second.outcome.metrics;
  const RunMetrics& b =
      runs.at(case_name + "/" + plant + "_rnn").outcome.metrics;
  const bool fixed = case_name.find("_point") != std::string::npos;
  const double without = fixed ? a.steady_tau_norm_Nm : a.mean_tau_norm_Nm;
  const double with = fixed ? b.steady_tau_norm_Nm : b.mean_tau_norm_Nm;
  return Num(100 * (without - with) / without, "%.1f %%");
}

std::string PlantName(const RunConfig& cfg) {
  if (cfg.plant.tracking == model::Tracking::kPrescribed) return "prescribed";
  std::string name(model::ToString(cfg.plant.servo.kind));
  name += " " + Num(cfg.plant.servo.bandwidth_hz) + " Hz";
  if (cfg.plant.friction.coulomb_Nm.size() > 0) name += ", friction";
  if (cfg.delay.any())
    name += ", delay " + std::to_string(cfg.delay.command_ticks) + "+" +
            std::to_string(cfg.delay.measurement_ticks) + " ticks, jitter " +
            Num(1e3 * cfg.delay.jitter_s) + " ms";
  if (cfg.sensors.force_cutoff_hz > 0)
    name += ", force filter " + Num(cfg.sensors.force_cutoff_hz) + " Hz";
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
  for (const std::string& key : order_) {
    const DynamicRun& r = Get(key);
    const RunConfig& cfg = r.config;
    if (!cfg.sweep_values.empty()) {
      sweeps += "| " + cfg.case_name + " | " +
                Num(cfg.plant.servo.bandwidth_hz) + " | " +
                RunCells(r.outcome) + " |\n";
      continue;
    }
    const std::string run = cfg.run_name.substr(cfg.run_name.find('_') + 1);
    runs_table += "| " + cfg.case_name + " | " + run + " | " + PlantName(cfg) +
                  " | " + RunCells(r.outcome) + " |\n";
    if (cfg.case_name != last_case) {
      last_case = cfg.case_name;
      const std::string k = Reduction(runs_, cfg.case_name, "kin");
      if (!k.empty())
        reductions += "| " + cfg.case_name + " | " + k + " | " +
                      Reduction(runs_, cfg.case_name, "pi") + " | " +
                      Reduction(runs_, cfg.case_name, "pos") + " |\n";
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
  for (const std::string& key : order_) {
    const DynamicRun& r = Get(key);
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
