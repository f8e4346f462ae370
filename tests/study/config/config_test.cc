// Tests for study/config.h: every class of bad study file is an error that
// names the file, the key, the value and the rule.
#include "study/config/config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace mfstudy::study {
namespace {

const std::string kStudyPath =
    std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json";

nlohmann::json PaperStudy() {
  std::ifstream in(kStudyPath);
  return nlohmann::json::parse(in);
}

// Parses `j` as if it were data/studies/paper.json and returns the error text.
std::string ErrorOf(const nlohmann::json& j) {
  try {
    ParseStudy(j.dump(), kStudyPath);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void ExpectError(const nlohmann::json& j,
                 const std::vector<std::string>& parts) {
  const std::string msg = ErrorOf(j);
  ASSERT_FALSE(msg.empty()) << "no error for " << j.dump();
  EXPECT_NE(msg.find("paper.json"), std::string::npos) << msg;  // the file
  for (const std::string& p : parts)
    EXPECT_NE(msg.find(p), std::string::npos) << msg;
}

TEST(ConfigTest, PaperStudyIsValid) {
  const StudyConfig study = LoadStudy(kStudyPath);
  ASSERT_GE(study.runs.size(), 2u);
  const RunConfig& rnn = study.runs[0];
  EXPECT_EQ(rnn.case_name, "planar_fixed_point");
  EXPECT_EQ(rnn.run_name, "rnn");
  EXPECT_EQ(rnn.q0.size(), 4);
  EXPECT_DOUBLE_EQ(rnn.plant.contact.stiffness_N_per_m, 1000.0);
  EXPECT_DOUBLE_EQ(rnn.controller.k_f_N_per_m,
                   1000.0);  // defaults to the plant's
  EXPECT_TRUE(rnn.controller.formulation.optimise);
  EXPECT_FALSE(
      study.runs[1].controller.formulation.optimise);  // the run's override
}

TEST(ConfigTest, UnknownKey) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["gains"]["kp"] = 3;
  ExpectError(j, {"gains.kp", "unknown key"});
  j = PaperStudy();
  j["cases"][0]["runs"][0]["controler"] = nlohmann::json::object();
  ExpectError(j, {"controler", "unknown key"});
  j["cases"][0]["runs"][0]["controler"] =
      nullptr;  // merge-patch would drop it silently
  ExpectError(j, {"controler", "null is not a value"});
}

TEST(ConfigTest, WrongType) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["duration_s"] = "five";
  ExpectError(j, {"duration_s", "\"five\"", "must be a number"});
  j = PaperStudy();
  j["cases"][0]["q0"] = {1, 2};
  ExpectError(j, {"q0", "array of 4 numbers"});
}

TEST(ConfigTest, NegativeStiffness) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["plant"]["stiffness_N_per_m"] = -1000;
  ExpectError(j, {"plant.stiffness_N_per_m", "-1000", "must be > 0"});
}

TEST(ConfigTest, MinAboveMaxLimits) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["limits"]["q_min"] = {-2, 3, -2, -2};
  ExpectError(j, {"limits.q_max", "entry 1", "min must be < max"});
}

TEST(ConfigTest, NonPositiveEps) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["gains"]["eps"] = 0;
  ExpectError(j, {"gains.eps", "must be > 0"});
}

TEST(ConfigTest, UnknownEnumValue) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["runs"][0]["controller"]["variant"] = "pid";
  ExpectError(j, {"controller.variant", "\"pid\"", "must be one of"});
}

TEST(ConfigTest, MissingFiles) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["robot"]["urdf"] = "../robots/nope.urdf";
  ExpectError(j, {"robot.urdf", "file not found"});
  try {
    LoadStudy("/nonexistent/study.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/study.json"),
              std::string::npos);
  }
}

TEST(ConfigTest, MissingRequiredKeyAndBadJson) {
  nlohmann::json j = PaperStudy();
  j["cases"][0].erase("duration_s");
  ExpectError(j, {"duration_s", "required key is missing"});
  try {
    ParseStudy("{ \"study\": ", kStudyPath);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos);
  }
}

TEST(ConfigTest, SettleMustPrecedeTheEnd) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["settle_s"] = 10;
  ExpectError(j, {"settle_s", "must be < duration_s"});
}

TEST(ConfigTest, BadPaperBlock) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["paper"][0]["ours"] =
      "jmpi.J_tau_Nms";  // the case has no jmpi run
  ExpectError(j, {"paper[0].ours", "no run named \"jmpi\""});
  j = PaperStudy();
  j["cases"][0]["paper"][0]["tolerence"] = 0.1;
  ExpectError(j, {"paper[0].tolerence", "unknown key"});
  j = PaperStudy();
  j["cases"][0]["paper"][0]["ours"] = "exceeds(rnn, three, q_min)";
  ExpectError(j, {"paper[0].ours", "JOINT number"});
}

TEST(ConfigTest, DuplicateRunName) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["runs"][1]["name"] = "rnn";
  ExpectError(j, {"runs[1].name", "duplicate run name"});
}

}  // namespace
}  // namespace mfstudy::study
