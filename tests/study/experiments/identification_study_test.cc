// Tests for data/studies/identification.json: identify-then-control
// for every mismatch factor, and the accuracy experiment's bookkeeping.
#include <gtest/gtest.h>

#include "study/config/config.h"
#include "study/experiments/experiments.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

TEST(IdentificationStudyTest, ReidentifiedStiffnessRestoresTheForceLoop) {
  const StudyConfig study = LoadStudy(std::string(MFSTUDY_SOURCE_DIR) +
                                      "/data/studies/identification.json");
  const RunConfig& base = testing::FindCase(study, "identify_then_control");
  const nlohmann::json e = RunExperiment(base, *base.experiment);
  const double rms_true = e["true_k"]["force_rms_error_N"];
  const double settle_true = e["true_k"]["settling_s"];
  ASSERT_EQ(e["factors"].size(), 4u);
  for (const auto& row : e["factors"]) {
    ASSERT_TRUE(row.contains("after")) << row.dump();
    for (const char* phase :
         {"before", "after"}) {  // the RNN's invariants in every run
      EXPECT_LE(row[phase]["g_max"].get<double>(), 1e-9) << phase;
      EXPECT_EQ(row[phase]["command_outside_bounds_ticks"], 0) << phase;
    }
    // Within 10 % of the run with the true k_f, for every factor.
    EXPECT_NEAR(row["after"]["force_rms_error_N"].get<double>(), rms_true,
                0.1 * rms_true)
        << row.dump();
    // The log identifies k_f to better than 1 % whatever k̂ produced it.
    EXPECT_NEAR(row["identified_k_N_per_m"].get<double>(),
                base.plant.contact.stiffness_N_per_m,
                0.01 * base.plant.contact.stiffness_N_per_m);
  }
  // What the mismatch did: k̂ = 10 k_f makes the force loop ten times slower.
  const auto& slow = e["factors"][3];
  EXPECT_EQ(slow["factor"], 10.0);
  EXPECT_GT(slow["before"]["settling_s"].get<double>(), settle_true + 3.0);
  EXPECT_GT(slow["before"]["force_rms_error_N"].get<double>(), 10 * rms_true);
}

TEST(IdentificationStudyTest, AccuracyExperimentReportsEveryPoint) {
  const StudyConfig study = LoadStudy(std::string(MFSTUDY_SOURCE_DIR) +
                                      "/data/studies/identification.json");
  const RunConfig& base = testing::FindCase(study, "identification_accuracy");
  ExperimentSpec spec = *base.experiment;
  spec.trials = 3;  // the shipped study runs 100 per point
  spec.noise_levels_N = {0.1};
  const nlohmann::json e = RunExperiment(base, spec);
  ASSERT_EQ(e["points"].size(), 2u);  // constant and sinusoidal
  for (const auto& p : e["points"]) {
    EXPECT_EQ(p["failed"], 0);
    // k̂ within 1 % of k_f at 0.1 N of noise, on average.
    EXPECT_LT(std::abs(p["bias_rel"].get<double>()), 0.01) << p.dump();
  }
}

TEST(IdentificationStudyTest, BadExperimentIsAConfigError) {
  auto read = [](const nlohmann::json& spec) {
    return [spec] { ReadExperimentSpec(spec, "x.json", "cases[0]"); };
  };
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      read({{"type", "identify_then_control"}, {"factors", {0.1, -3}}}),
      {"x.json: cases[0].experiment.factors", "> 0"}));
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      read({{"type", "guess"}}), {"experiment.type", "must be one of"}));
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      read(
          {{"type", "identify_then_control"}, {"factors", {2}}, {"factor", 3}}),
      {"experiment.factor", "unknown key"}));
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      read({{"type", "identify_then_control"},
            {"factors", {2}},
            {"model", "kelvin-voigt"}}),
      {"experiment.model", "kelvin_voigt"}));
}

}  // namespace
}  // namespace mfstudy::study
