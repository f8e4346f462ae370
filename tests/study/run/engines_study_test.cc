// Tests for data/studies/engines.json as a whole: each dynamic paper case on
// Simbody, on MuJoCo with the study's contact law and on MuJoCo's own
// contact. The tables docs/engines.md shows are recomputed from the runs,
// and the agreement the engines must reach is checked: with the law, steady
// normal force within 0.5 %, steady ‖τ‖ within 1 %, joints within 1e-4 rad
// over the whole run; with MuJoCo's contact, the stiffness identified from
// its log within 5 % of k_f.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "study/config/config.h"
#include "study/identify/identify.h"
#include "study/run/runner.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

struct EngineRun {
  RunConfig config;
  RunOutcome outcome;
};

class EnginesStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!model::IsAvailable(model::Engine::kMujoco)) return;
    const StudyConfig study = LoadStudy(std::string(MFSTUDY_SOURCE_DIR) +
                                        "/data/studies/engines.json");
    std::vector<EngineRun> results(study.runs.size());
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
    for (EngineRun& r : results) {
      order_.push_back(r.config.case_name + "/" + r.config.run_name);
      runs_[order_.back()] = std::move(r);
    }
  }
  void SetUp() override {
    if (!model::IsAvailable(model::Engine::kMujoco))
      GTEST_SKIP() << "this build has no MuJoCo (libmujoco-dev)";
  }
  static const EngineRun& Get(const std::string& key) { return runs_.at(key); }
  static inline std::vector<std::string> order_;  // study order
  static inline std::map<std::string, EngineRun> runs_;
};

std::string Num(double x, const char* format = "%.3g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

// The mean normal force the sensor read after settle_s [N].
double SteadyForce(const EngineRun& r) {
  double sum = 0;
  int n = 0;
  for (const TickRecord& t : r.outcome.log.ticks)
    if (t.t_s >= r.config.settle_s) {
      sum += t.force_N;
      ++n;
    }
  return n ? sum / n : 0;
}

// The largest joint angle difference between two runs over every tick
// both logged [rad].
double MaxJointDifference(const EngineRun& a, const EngineRun& b) {
  const auto& ta = a.outcome.log.ticks;
  const auto& tb = b.outcome.log.ticks;
  double d = 0;
  for (size_t k = 0; k < std::min(ta.size(), tb.size()); ++k)
    d = std::max(d, (ta[k].q - tb[k].q).cwiseAbs().maxCoeff());
  return d;
}

double Relative(double b, double a) { return a == 0 ? 0 : (b - a) / a; }

// A difference as the table shows it: round-off as "< 1e-12", so that the
// table does not change with the last bits of a sum's order.
std::string Difference(double x) {
  return std::abs(x) < 1e-12 ? "< 1e-12" : Num(x, "%.2g");
}

// The linear law's k fitted to a run's contact samples [N/m].
double IdentifiedStiffness(const EngineRun& r) {
  ContactLog log;
  for (const TickRecord& t : r.outcome.log.ticks) {
    log.depth_m.push_back(t.depth_m);
    log.force_N.push_back(t.force_N);
    log.depth_rate_m_per_s.push_back(t.depth_rate_m_per_s);
    log.t_s.push_back(t.t_s);
  }
  const LawFit fit =
      FitContactLaw(log, model::ContactLaw::kLinear, IdentifyOptions{});
  return fit.parameters.at("k").first;
}

std::string Status(const RunOutcome& o) {
  std::string status(ToString(o.status)), kinds;
  for (const ReasonTag& t : o.reason_kinds)
    if (kinds.find(ToString(t.kind)) == std::string::npos)
      kinds += (kinds.empty() ? "" : ", ") + std::string(ToString(t.kind));
  return kinds.empty() ? status : status + " (" + kinds + ")";
}

TEST_F(EnginesStudyTest, DocumentedTablesAreTheResults) {
  std::string runs =
      "| case | run | status | lost contact [s] | steady normal force [N] "
      "| steady ‖τ‖ [N m] | max \\|Δq\\| [rad] | Δ force | Δ ‖τ‖ |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  std::string stiffness =
      "| case | k_f [N/m] | identified, law [N/m] | identified, native "
      "[N/m] | native / k_f − 1 |\n| --- | --- | --- | --- | --- |\n";
  for (const std::string& key : order_) {
    const EngineRun& r = Get(key);
    const std::string& c = r.config.case_name;
    const EngineRun& simbody = Get(c + "/simbody");
    const RunMetrics& m = r.outcome.metrics;
    const bool touched = m.contact.first_contact_s >= 0;
    runs += "| " + c + " | " + r.config.run_name + " | " + Status(r.outcome) +
            " | " + (touched ? Num(m.contact.lost_s) : "never") + " | " +
            Num(SteadyForce(r), "%.4g") + " | " +
            Num(m.steady_tau_norm_Nm, "%.4g") + " | ";
    if (&r == &simbody) {
      runs += "| | |\n";
    } else {
      runs += Difference(MaxJointDifference(r, simbody)) + " | " +
              Difference(Relative(SteadyForce(r), SteadyForce(simbody))) +
              " | " +
              Difference(Relative(m.steady_tau_norm_Nm,
                                  simbody.outcome.metrics.steady_tau_norm_Nm)) +
              " |\n";
    }
    if (r.config.run_name == "mujoco_native" && touched) {
      const double k_f = r.config.plant.contact.stiffness_N_per_m;
      const double native = IdentifiedStiffness(r);
      stiffness += "| " + c + " | " + Num(k_f, "%.5g") + " | " +
                   Num(IdentifiedStiffness(Get(c + "/mujoco_law")), "%.6g") +
                   " | " + Num(native, "%.6g") + " | " +
                   Num(native / k_f - 1, "%.2g") + " |\n";
    }
  }
  testing::ExpectDocumentedTable("docs/engines.md", "runs", runs);
  testing::ExpectDocumentedTable("docs/engines.md", "stiffness", stiffness);
}

// What the engines must agree on, with the study's contact law: the steady
// normal force within 0.5 %, the steady ‖τ‖ within 1 % and every joint
// within 1e-4 rad over the whole run, on the two fixed points.
TEST_F(EnginesStudyTest, LawContactAgreesWithSimbody) {
  for (const char* c : {"planar_fixed_point", "iiwa_set_point"}) {
    SCOPED_TRACE(c);
    const EngineRun& a = Get(std::string(c) + "/simbody");
    const EngineRun& b = Get(std::string(c) + "/mujoco_law");
    ASSERT_EQ(a.outcome.log.ticks.size(), b.outcome.log.ticks.size());
    ASSERT_GT(SteadyForce(a), 1.0);
    EXPECT_LE(std::abs(Relative(SteadyForce(b), SteadyForce(a))), 0.005);
    EXPECT_LE(std::abs(Relative(b.outcome.metrics.steady_tau_norm_Nm,
                                a.outcome.metrics.steady_tau_norm_Nm)),
              0.01);
    EXPECT_LE(MaxJointDifference(a, b), 1e-4);
  }
}

// MuJoCo's own contact, mapped from k_f: the linear law identified from its
// log has a stiffness within 5 % of the study's, on both fixed points.
TEST_F(EnginesStudyTest, NativeContactHasTheStudysStiffness) {
  for (const char* c : {"planar_fixed_point", "iiwa_set_point"}) {
    SCOPED_TRACE(c);
    const EngineRun& r = Get(std::string(c) + "/mujoco_native");
    const double k_f = r.config.plant.contact.stiffness_N_per_m;
    EXPECT_NEAR(IdentifiedStiffness(r) / k_f, 1.0, 0.05);
  }
}

}  // namespace
}  // namespace mfstudy::study
