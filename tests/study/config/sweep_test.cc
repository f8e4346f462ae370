// Tests for study/config/sweep.h through ParseStudy: the runs a case's
// `sweep` generates (names, values, order), the random draws against their
// distributions' moments, and validation of every generated run.
#include "study/config/sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "study/config/config.h"
#include "study/config/config_error.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

// The paper's planar_fixed_point case as a study of its own, one run, with
// `sweep`; relative paths resolve from data/studies/.
StudyConfig SweptStudy(const json& sweep, const json& case_extra = {}) {
  std::ifstream in(std::string(MFSTUDY_SOURCE_DIR) +
                   "/data/studies/paper.json");
  std::stringstream text;
  text << in.rdbuf();
  json paper = json::parse(text.str());
  json c = paper["cases"][0];
  c.erase("paper");
  c["runs"] =
      json::array({{{"name", "rnn"}, {"controller", {{"variant", "rnn"}}}}});
  c["sweep"] = sweep;
  if (case_extra.is_object()) c.merge_patch(case_extra);
  const json study = {{"study", "sweep_test"},
                      {"defaults", paper["defaults"]},
                      {"cases", json::array({c})}};
  return ParseStudy(study.dump(), std::string(MFSTUDY_SOURCE_DIR) +
                                      "/data/studies/sweep_test.json");
}

TEST(SweepTest, GridIsTheProductInOrderWithReadableNames) {
  const StudyConfig study = SweptStudy(json::parse(R"({"grid": {
      "plant.stiffness_N_per_m": [1e3, 1e4, 1e5], "gains.k": [4, 8]}})"));
  ASSERT_EQ(study.runs.size(), 6u);
  std::set<std::pair<double, double>> seen;
  for (size_t i = 0; i < 6; ++i) {
    const RunConfig& r = study.runs[i];
    EXPECT_EQ(r.run_name, "rnn-g" + std::to_string(i));
    // Keys sorted (gains.k before plant.…), the last fastest.
    const double k = i < 3 ? 4 : 8, stiffness = std::pow(10, 3 + i % 3);
    EXPECT_EQ(r.gains.k, k) << r.run_name;
    EXPECT_EQ(r.plant.contact.stiffness_N_per_m, stiffness) << r.run_name;
    EXPECT_EQ(r.sweep_values["gains.k"], k);
    EXPECT_EQ(r.sweep_values["plant.stiffness_N_per_m"], stiffness);
    // The rerunnable config holds the swept values, and no sweep.
    EXPECT_EQ(r.resolved["cases"][0]["plant"]["stiffness_N_per_m"], stiffness);
    EXPECT_FALSE(r.resolved["cases"][0].contains("sweep"));
    seen.insert({k, stiffness});
  }
  EXPECT_EQ(seen.size(), 6u);
  // Swept runs draw no figures or frames of their own unless asked.
  EXPECT_FALSE(study.runs[0].report.run_figures);
  EXPECT_FALSE(study.runs[0].report.animation);
  ASSERT_TRUE(study.runs[0].frame_times_s.has_value());
  EXPECT_TRUE(study.runs[0].frame_times_s->empty());
  const StudyConfig asked =
      SweptStudy(json::parse(R"({"grid": {"gains.k": [4]}})"),
                 json::parse(R"({"report": {"run_figures": true},
                                 "frames_s": [1.0]})"));
  EXPECT_TRUE(asked.runs[0].report.run_figures);
  EXPECT_EQ(asked.runs[0].frame_times_s->size(), 1u);
}

// Random samples keep their bounds and the moments of their distributions
// (1000 samples: the sample mean within 5 standard errors), are the same for
// the same seed, and one key's values do not depend on the other keys.
TEST(SweepTest, RandomSamplesFollowTheirDistributions) {
  const json keys = json::parse(R"({
      "plant.stiffness_N_per_m": {"log_uniform": [1e2, 1e5]},
      "gains.k": {"uniform": [2, 10]},
      "gains.alpha": {"normal": [10, 2]},
      "control_rate_hz": {"choice": [250, 500, 1000]}})");
  auto random = [](const json& distributions, int seed) {
    json sweep = json::parse(R"({"random": {"n": 1000}})");
    sweep["random"]["seed"] = seed;
    sweep["random"]["keys"] = distributions;
    return sweep;
  };
  const StudyConfig study = SweptStudy(random(keys, 7));
  ASSERT_EQ(study.runs.size(), 1000u);
  EXPECT_EQ(study.runs[0].run_name, "rnn-r000");
  EXPECT_EQ(study.runs[999].run_name, "rnn-r999");
  double log_sum = 0, k_sum = 0, a_sum = 0, a_sq = 0;
  std::map<double, int> rates;
  for (const RunConfig& r : study.runs) {
    const double s = r.plant.contact.stiffness_N_per_m;
    ASSERT_GE(s, 1e2);
    ASSERT_LE(s, 1e5);
    ASSERT_GE(r.gains.k, 2);
    ASSERT_LT(r.gains.k, 10);
    log_sum += std::log10(s);
    k_sum += r.gains.k;
    a_sum += r.gains.alpha;
    a_sq += r.gains.alpha * r.gains.alpha;
    ++rates[r.control_rate_hz];
  }
  const double n = 1000;
  // log10 uniform on [2, 5]: mean 3.5, sd 3 / sqrt(12).
  EXPECT_NEAR(log_sum / n, 3.5, 5 * (3 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(k_sum / n, 6.0, 5 * (8 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(a_sum / n, 10.0, 5 * 2 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(a_sq / n - std::pow(a_sum / n, 2)), 2.0, 0.25);
  ASSERT_EQ(rates.size(), 3u);
  for (const auto& [rate, count] : rates)
    EXPECT_NEAR(count, n / 3, 5 * std::sqrt(n * (1 / 3.0) * (2 / 3.0))) << rate;
  // The same file, the same runs; a key left out, the same values of the
  // others; another seed, other values.
  json fewer = keys;
  fewer.erase("gains.alpha");
  const StudyConfig again = SweptStudy(random(keys, 7));
  const StudyConfig other_keys = SweptStudy(random(fewer, 7));
  const StudyConfig other_seed = SweptStudy(random(keys, 8));
  int other_seed_differs = 0;
  for (size_t i = 0; i < 1000; ++i) {
    EXPECT_EQ(again.runs[i].sweep_values, study.runs[i].sweep_values);
    EXPECT_EQ(other_keys.runs[i].gains.k, study.runs[i].gains.k);
    other_seed_differs += other_seed.runs[i].gains.k != study.runs[i].gains.k;
  }
  EXPECT_EQ(other_seed_differs, 1000);
}

TEST(SweepTest, GridAndRandomCombine) {
  const StudyConfig study = SweptStudy(json::parse(R"({
      "grid": {"gains.k": [4, 8]},
      "random": {"n": 3, "seed": 1,
                 "keys": {"gains.alpha": {"uniform": [5, 15]}}}})"));
  ASSERT_EQ(study.runs.size(), 6u);
  EXPECT_EQ(study.runs[0].run_name, "rnn-g0-r0");
  EXPECT_EQ(study.runs[5].run_name, "rnn-g1-r2");
  // The same three samples under each grid point.
  for (size_t j = 0; j < 3; ++j)
    EXPECT_EQ(study.runs[j].gains.alpha, study.runs[3 + j].gains.alpha);
}

// Every generated run is validated before anything runs; a bad one names
// itself, its swept values and the rule.
TEST(SweepTest, EveryGeneratedRunIsValidated) {
  auto error = [](const json& sweep, const json& extra = {}) {
    try {
      SweptStudy(sweep, extra);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string soft = error(
      json::parse(R"({"grid": {"plant.stiffness_N_per_m": [1e3, 0.5]}})"));
  EXPECT_NE(soft.find("runs[rnn-g1]"), std::string::npos) << soft;
  EXPECT_NE(soft.find("stiffness_N_per_m"), std::string::npos) << soft;
  EXPECT_NE(soft.find("0.5"), std::string::npos) << soft;
  // A typo in a key path is an unknown key of the generated run.
  const std::string typo =
      error(json::parse(R"({"grid": {"plant.stifness_N_per_m": [1e3]}})"));
  EXPECT_NE(typo.find("stifness_N_per_m"), std::string::npos) << typo;
  EXPECT_NE(typo.find("unknown key"), std::string::npos) << typo;
  const char* uniform = R"({"gains.k": {"uniform": [1, 2]}})";
  for (
      const std::string& bad : {
          std::string(R"({"grid": {"name": ["x"]}})"),
          std::string(R"({"grid": {"gains.k": []}})"),
          std::string(R"({"grid": {"gains..k": [1]}})"),
          std::string(R"({"grid": {"gains.k": [1]}, "steps": 3})"),
          std::string(R"({})"),
          R"({"random": {"n": 0, "seed": 1, "keys": )" + std::string(uniform) +
              "}}",
          R"({"random": {"n": 2, "seed": -1, "keys": )" + std::string(uniform) +
              "}}",
          R"({"random": {"n": 20001, "seed": 1, "keys": )" +
              std::string(uniform) + "}}",
          R"({"grid": {"gains.k": [1]}, "random": {"n": 2, "seed": 1, "keys": )" +
              std::string(uniform) + "}}",
          std::string(
              R"({"random": {"n": 2, "seed": 1, "keys": {"gains.k": {"uniform": [2, 1]}}}})"),
          std::string(
              R"({"random": {"n": 2, "seed": 1, "keys": {"gains.k": {"log_uniform": [0, 1]}}}})"),
          std::string(
              R"({"random": {"n": 2, "seed": 1, "keys": {"gains.k": {"gauss": [0, 1]}}}})"),
      })
    EXPECT_NE(error(json::parse(bad)).find("sweep"), std::string::npos) << bad;
  // A swept case cannot be compared with the paper.
  std::ifstream in(std::string(MFSTUDY_SOURCE_DIR) +
                   "/data/studies/paper.json");
  std::stringstream text;
  text << in.rdbuf();
  json extra;
  extra["paper"] = json::parse(text.str())["cases"][0]["paper"];
  EXPECT_NE(error(json::parse(R"({"grid": {"gains.k": [4]}})"), extra)
                .find("no single run to compare"),
            std::string::npos);
}

TEST(SweepTest, KeyPathsIntoObjectsAndArrays) {
  json config = json::parse(R"({"q0": [1, 2, 3], "plant": {"k": 1}})");
  SetKeyPath(&config, "q0.1", 5, "f", "w");
  SetKeyPath(&config, "plant.k", 2, "f", "w");
  SetKeyPath(&config, "sensors.force_noise_N", 0.1, "f", "w");
  EXPECT_EQ(config["q0"], json::parse("[1, 5, 3]"));
  EXPECT_EQ(config["plant"]["k"], 2);
  EXPECT_EQ(config["sensors"]["force_noise_N"], 0.1);
  EXPECT_THROW(SetKeyPath(&config, "q0.3", 1, "f", "w"), ConfigError);
  EXPECT_THROW(SetKeyPath(&config, "q0.x", 1, "f", "w"), ConfigError);
  EXPECT_THROW(SetKeyPath(&config, "plant.k.deeper", 1, "f", "w"), ConfigError);
}

}  // namespace
}  // namespace mfstudy::study
