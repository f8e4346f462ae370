// Tests for data/studies/engines.json as a whole: each dynamic paper case on
// Simbody, on MuJoCo with the study's contact law and on MuJoCo's own
// contact. The tables docs/engines.md shows are recomputed from the runs,
// and the agreement the engines must reach is checked: with the law, steady
// normal force within 0.5 %, steady ‖τ‖ within 1 %, joints within 1e-4 rad
// over the whole run; with MuJoCo's contact, the stiffness identified from
// its log within 5 % of k_f.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "study/config/config.h"
#include "study/identify/identify.h"
#include "study/run/runner.h"
#include "tests/study/run/shipped_study.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

class EnginesStudyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (model::IsAvailable(model::Engine::kMujoco))
      study_ = SimulateShippedStudy("engines.json");
  }
  void SetUp() override {
    if (!model::IsAvailable(model::Engine::kMujoco))
      GTEST_SKIP() << "this build has no MuJoCo (libmujoco-dev)";
  }
  static const SimulatedRun& Get(const std::string& key) {
    return study_.Get(key);
  }
  static inline SimulatedStudy study_;
};

// The mean normal force the sensor read after settle_s [N].
double SteadyForce(const SimulatedRun& r) {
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
double MaxJointDifference(const SimulatedRun& a, const SimulatedRun& b) {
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
  return std::abs(x) < 1e-12 ? "< 1e-12" : FormatNumber(x, "%.2g");
}

// The linear law's k fitted to a run's contact samples [N/m].
double IdentifiedStiffness(const SimulatedRun& r) {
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

TEST_F(EnginesStudyTest, DocumentedTablesAreTheResults) {
  std::string runs =
      "| case | run | status | lost contact [s] | steady normal force [N] "
      "| steady ‖τ‖ [N m] | max \\|Δq\\| [rad] | Δ force | Δ ‖τ‖ |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  std::string stiffness =
      "| case | k_f [N/m] | identified, law [N/m] | identified, native "
      "[N/m] | native / k_f − 1 |\n| --- | --- | --- | --- | --- |\n";
  for (const std::string& key : study_.order) {
    const SimulatedRun& r = Get(key);
    const std::string& c = r.config.case_name;
    const SimulatedRun& simbody = Get(c + "/simbody");
    const RunMetrics& m = r.outcome.metrics;
    const bool touched = m.contact.first_contact_s >= 0;
    runs += "| " + c + " | " + r.config.run_name + " | " +
            StatusWithKinds(r.outcome) + " | " +
            (touched ? FormatNumber(m.contact.lost_s) : "never") + " | " +
            FormatNumber(SteadyForce(r), "%.4g") + " | " +
            FormatNumber(m.steady_tau_norm_Nm, "%.4g") + " | ";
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
      stiffness +=
          "| " + c + " | " + FormatNumber(k_f, "%.5g") + " | " +
          FormatNumber(IdentifiedStiffness(Get(c + "/mujoco_law")), "%.6g") +
          " | " + FormatNumber(native, "%.6g") + " | " +
          FormatNumber(native / k_f - 1, "%.2g") + " |\n";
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
    const SimulatedRun& a = Get(std::string(c) + "/simbody");
    const SimulatedRun& b = Get(std::string(c) + "/mujoco_law");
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
    const SimulatedRun& r = Get(std::string(c) + "/mujoco_native");
    const double k_f = r.config.plant.contact.stiffness_N_per_m;
    EXPECT_NEAR(IdentifiedStiffness(r) / k_f, 1.0, 0.05);
  }
}

}  // namespace
}  // namespace mfstudy::study
