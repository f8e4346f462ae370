// Tests for study/app/compare_command.h on hand-written results: differences
// are B − A of the values written, runs are matched by name, and the
// command never writes over one of its inputs.
#include "study/app/compare_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json Results(double tau, const char* status, const char* verdict,
             const char* extra_run) {
  json r = {
      {"study", "s"},
      {"case_order", {"c"}},
      {"cases",
       {{"c",
         {{"run_order", {"rnn", extra_run}},
          {"comparison",
           {{{"figure", "steady"}, {"ours", tau}, {"verdict", verdict}}}},
          {"runs",
           {{"rnn",
             {{"status", status},
              {"reasons", json::array()},
              {"metrics",
               {{"steady_tau_norm_Nm", tau},
                {"violations", {{"joint_position", 0}}},
                {"wall_s", tau * 7},
                {"link_penetrations", json::array()}}}}},
            {extra_run, {{"status", "ok"}, {"metrics", json::object()}}}}}}}}}};
  return r;
}

const json* FindMetric(const json& run, const std::string& key) {
  for (const json& m : run["metrics"])
    if (m["metric"] == key) return &m;
  return nullptr;
}

TEST(CompareCommandTest, DifferencesStatusesAndUnmatchedRuns) {
  const json c = CompareResults(Results(4.0, "ok", "reproduced", "only_a"),
                                Results(3.0, "degraded", "deviates", "only_b"));
  EXPECT_EQ(c["summary"]["matched_runs"], 1);
  EXPECT_EQ(c["summary"]["status_changes"], 1);
  EXPECT_EQ(c["summary"]["paper_verdict_changes"], 1);
  EXPECT_EQ(c["only_in_a"], json({"c/only_a"}));
  EXPECT_EQ(c["only_in_b"], json({"c/only_b"}));
  const json& run = c["runs"][0];
  EXPECT_EQ(run["status_a"], "ok");
  EXPECT_EQ(run["status_b"], "degraded");
  const json* tau = FindMetric(run, "steady_tau_norm_Nm");
  ASSERT_NE(tau, nullptr);
  EXPECT_DOUBLE_EQ((*tau)["delta"].get<double>(), -1.0);
  EXPECT_DOUBLE_EQ((*tau)["relative"].get<double>(), -0.25);
  const json* joint = FindMetric(run, "violations.joint_position");
  ASSERT_NE(joint, nullptr);
  EXPECT_FALSE((*joint)["differs"].get<bool>());
  EXPECT_NE(FindMetric(run, "link_penetrations.count"), nullptr);
  EXPECT_EQ(FindMetric(run, "wall_s"),
            nullptr);  // the machine's, not the run's
}

TEST(CompareCommandTest, WritesOnePageAndNeverOverAnInput) {
  const fs::path dir = testing::UniqueTempDir("mfstudy_compare_test");
  fs::remove_all(dir);
  for (const char* side : {"a", "b"}) {
    fs::create_directories(dir / side);
    std::ofstream(dir / side / "results.json")
        << Results(side[0] == 'a' ? 4.0 : 3.0, "ok", "reproduced", "x").dump();
  }
  const json c = RunCompare(
      {(dir / "a").string(), (dir / "b").string(), (dir / "out").string()});
  EXPECT_EQ(c["summary"]["status_changes"], 0);
  EXPECT_TRUE(fs::exists(dir / "out/compare.json"));
  std::ifstream page(dir / "out/index.html");
  const std::string html(std::istreambuf_iterator<char>(page), {});
  EXPECT_NE(html.find("steady_tau_norm_Nm"), std::string::npos);
  EXPECT_THROW(RunCompare({(dir / "a").string(), (dir / "b").string(),
                           (dir / "a/").string()}),
               std::invalid_argument);
  EXPECT_THROW(RunCompare({(dir / "none").string(), (dir / "b").string(),
                           (dir / "out2").string()}),
               std::invalid_argument);
  std::ofstream(dir / "b" / "results.json")
      << std::string(100000, '[') + std::string(100000, ']');
  EXPECT_THROW(RunCompare({(dir / "a").string(), (dir / "b").string(),
                           (dir / "out2").string()}),
               std::invalid_argument);
  std::ofstream(dir / "b" / "results.json") << "{\"cases\": 3}";
  EXPECT_THROW(RunCompare({(dir / "a").string(), (dir / "b").string(),
                           (dir / "out2").string()}),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "out2"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mfstudy::study
