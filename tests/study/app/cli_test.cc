// Tests for the mfstudy CLI (study/study_driver.h): exit codes, outputs, and
// that a failed run leaves the previous output folder as it was.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "model/plant.h"
#include "tests/study/app/cli_helpers.h"
#include "tests/test_utilities.h"

namespace {

namespace fs = std::filesystem;
using mfstudy::testing::CliTest;
using mfstudy::testing::CountSimulated;
using mfstudy::testing::ExpectSameFiles;
using mfstudy::testing::ReadResults;
using mfstudy::testing::RunCli;
using mfstudy::testing::RunCliOutput;
using mfstudy::testing::Slurp;
using mfstudy::testing::StartRun;
using mfstudy::testing::WithoutWallTimes;

// --help and --version exit 0; a bare `mfstudy` prints its usage, and it and
// every other usage error exit 2; help shows defaults.
TEST_F(CliTest, HelpVersionAndUsageErrors) {
  EXPECT_EQ(RunCli("--help"), 0);
  for (const char* sub : {"run", "identify", "make-mesh", "compare"})
    EXPECT_EQ(RunCli(std::string(sub) + " --help"), 0) << sub;
  const auto [version, version_rc] = RunCliOutput("--version");
  EXPECT_EQ(version_rc, 0);
  EXPECT_EQ(version.rfind("mfstudy 0.1.0 (commit ", 0), 0u) << version;
  const auto [usage, usage_rc] = RunCliOutput("");
  EXPECT_EQ(usage_rc, 2);
  EXPECT_NE(usage.find("Usage:"), std::string::npos) << usage;
  EXPECT_EQ(RunCli("nonsense"), 2);
  EXPECT_EQ(RunCli("run"), 2);
  EXPECT_EQ(RunCli("run s.json --jobs 0"), 2);
  const auto [help, help_rc] = RunCliOutput("run --help");
  EXPECT_NE(help.find("=2"), std::string::npos) << help;  // --jobs' default
}

// An empty option is a usage error, not the default; a folder where a file
// belongs, and a file to write in a folder that does not exist, are named
// as such, with exit code 2.
TEST_F(CliTest, EmptyOptionsAndFoldersAreNamed) {
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  for (const std::string& args :
       {"run " + s + " --shard ''", "run " + s + " --out ''",
        "run " + s + " --only ''", std::string("identify ''"),
        "merge " + s + " --out ''"}) {
    const auto [text, rc] = RunCliOutput(args);
    EXPECT_EQ(rc, 2) << args << ": " << text;
    EXPECT_NE(text.find("must not be empty"), std::string::npos) << text;
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  struct Case {
    std::string args, says;
  };
  for (const Case& c :
       {Case{"run " + dir_.string(), "is a folder, not a study file"},
        Case{"identify " + dir_.string(), "is a folder, not a log file"},
        Case{"make-mesh bumpy-plate --out " + (dir_ / "no/plate.off").string(),
             "the folder " + (dir_ / "no").string() + " does not exist"},
        Case{"make-mesh bumpy-plate --out " + dir_.string(),
             "is a folder; name the mesh file"}}) {
    const auto [text, rc] = RunCliOutput(c.args);
    EXPECT_EQ(rc, 2) << c.args << ": " << text;
    EXPECT_NE(text.find(c.says), std::string::npos) << c.args << ": " << text;
  }
}

// Not on a terminal: one plain line per finished run, the report stage, the
// last line; on one (a pseudo-terminal from script(1)), a status line
// rewritten in place with the runs done and the simulated time.
TEST_F(CliTest, ProgressIsALinePerRunOrOneStatusLine) {
  const std::string s = Write(study_, "s.json");
  const auto [plain, rc] =
      RunCliOutput("run " + s + " --out " + (dir_ / "a").string());
  ASSERT_EQ(rc, 0) << plain;
  for (const char* run : {"planar_fixed_point/rnn ok in ",
                          "planar_fixed_point/rnn_noopt ok in "}) {
    const size_t at = plain.find(run);
    EXPECT_NE(at, std::string::npos) << plain;
    EXPECT_EQ(plain.find(run, at + 1), std::string::npos) << plain;
  }
  EXPECT_EQ(plain.find('\r'), std::string::npos);
  EXPECT_NE(plain.find("writing the report"), std::string::npos);
  if (std::system("command -v script >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "script(1) is not installed";
  const fs::path log = dir_ / "tty.log";
  const std::string cmd = "script -qec '" + std::string(MFSTUDY_BINARY) +
                          " run " + s + " --out " + (dir_ / "b").string() +
                          "' " + log.string() + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(log);
  const std::string tty(std::istreambuf_iterator<char>(in), {});
  EXPECT_NE(tty.find("\r\x1b[Kmfstudy: 2/2 runs done, 1.4 of 1.4 s simulated"),
            std::string::npos)
      << tty;
  EXPECT_EQ(tty.find("planar_fixed_point/rnn ok in"), std::string::npos);
  EXPECT_NE(tty.find((dir_ / "b" / "index.html").string()), std::string::npos);
}

// The last line of a run names the report.
TEST_F(CliTest, TheLastLineNamesTheReport) {
  const fs::path out = dir_ / "out";
  const auto [text, rc] =
      RunCliOutput("run " + Write(study_, "s.json") + " --out " + out.string());
  ASSERT_EQ(rc, 0) << text;
  const std::string last =
      text.substr(text.find_last_of('\n', text.size() - 2) + 1);
  EXPECT_NE(last.find((out / "index.html").string()), std::string::npos)
      << last;
}

TEST_F(CliTest, RunWritesResultsCsvAndFigure) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + Write(study_, "s.json") + " --out " + out.string() +
                   " -q"),
            0);
  EXPECT_TRUE(fs::exists(out / "results.json"));
  EXPECT_TRUE(fs::exists(out / "runs/planar_fixed_point/rnn.csv"));
  EXPECT_TRUE(fs::exists(out / "runs/planar_fixed_point/rnn_noopt.csv"));
  EXPECT_GT(fs::file_size(out / "figures/planar_fixed_point_tau_norm.png"),
            1000u);
  std::ifstream in(out / "results.json");
  const nlohmann::json r = nlohmann::json::parse(in);
  const auto& m = r["cases"]["planar_fixed_point"]["runs"]["rnn"]["metrics"];
  for (const char* key : {"steady_tau_norm_Nm", "mean_tau_norm_Nm", "J_tau_Nms",
                          "max_position_error_m", "max_force_error_N",
                          "first_contact_s", "violations", "wall_s"})
    EXPECT_TRUE(m.contains(key)) << key;
  std::ifstream csv(out / "runs/planar_fixed_point/rnn.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,q1,q2,q3,q4,omega1,omega2,omega3,omega4,dq1,dq2,"
                         "dq3,dq4,px,py,pz,fx,fy,fz,depth,"
                         "tau1,tau2,tau3,tau4,motor1,motor2,motor3,motor4",
                         0),
            0u)
      << header;
  // No temporary folder is left beside the output.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".out.tmp"), std::string::npos);
}

// Every image and link of index.html is a relative path that exists.
TEST_F(CliTest, ReportLinksResolve) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + Write(study_, "s.json") + " --out " + out.string() +
                   " -q"),
            0);
  std::ifstream in(out / "index.html");
  const std::string html(std::istreambuf_iterator<char>(in), {});
  ASSERT_NE(html.find("planar_fixed_point"), std::string::npos);
  int checked = 0;
  for (const std::string attr : {"src=\"", "href=\""}) {
    for (size_t pos = html.find(attr); pos != std::string::npos;
         pos = html.find(attr, pos + 1)) {
      const size_t start = pos + attr.size(), end = html.find('"', start);
      const std::string target = html.substr(start, end - start);
      if (target.rfind("#", 0) == 0) continue;  // in-page anchors
      EXPECT_EQ(target.find("://"), std::string::npos) << target;  // no network
      EXPECT_NE(target.front(), '/') << target;  // relative only
      EXPECT_TRUE(fs::exists(out / target)) << target;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
}

TEST_F(CliTest, SameConfigGivesByteIdenticalRunLogs) {
  const std::string s = Write(study_, "s.json");
  ASSERT_EQ(RunCli("run " + s + " --out " + (dir_ / "a").string() + " -q -j 1"),
            0);
  ASSERT_EQ(RunCli("run " + s + " --out " + (dir_ / "b").string() + " -q -j 2"),
            0);
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const char* f : {"runs/planar_fixed_point/rnn.csv",
                        "runs/planar_fixed_point/rnn_noopt.csv",
                        "figures/planar_fixed_point_tau_norm.png"})
    EXPECT_EQ(slurp(dir_ / "a" / f), slurp(dir_ / "b" / f)) << f;
}

// config/<case>/<run>.json is a one-run study: run from another folder, it
// reproduces its run's log byte for byte.
TEST_F(CliTest, AWrittenConfigRerunsItsRunByteForByte) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + Write(study_, "s.json") + " --out " + out.string() +
                   " -q"),
            0);
  const fs::path elsewhere = dir_ / "elsewhere";
  fs::create_directories(elsewhere);
  fs::copy_file(out / "config/planar_fixed_point/rnn_noopt.json",
                elsewhere / "rerun.json");
  ASSERT_EQ(RunCli("run " + (elsewhere / "rerun.json").string() + " --out " +
                   (dir_ / "again").string() + " -q"),
            0);
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string csv = "runs/planar_fixed_point/rnn_noopt.csv";
  EXPECT_GT(slurp(out / csv).size(), 1000u);
  EXPECT_EQ(slurp(out / csv), slurp(dir_ / "again" / csv));
  EXPECT_FALSE(fs::exists(dir_ / "again/runs/planar_fixed_point/rnn.csv"));
}

// --only runs what it names and no more; a pattern naming nothing is a usage
// error before anything runs. Descriptions reach results.json and the page.
TEST_F(CliTest, OnlyRunsTheSelectedRunsAndDescriptionsAreKept) {
  study_["cases"][0]["description"] = "pressing on a plane";
  study_["cases"][0]["runs"][0]["description"] = "with optimisation";
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + s + " --only 'planar_fixed_point/*opt' --out " +
                   out.string() + " -q"),
            0);
  EXPECT_FALSE(fs::exists(out / "runs/planar_fixed_point/rnn.csv"));
  EXPECT_TRUE(fs::exists(out / "runs/planar_fixed_point/rnn_noopt.csv"));
  EXPECT_EQ(
      RunCli("run " + s + " --only nothing --out " + (dir_ / "none").string()),
      2);
  EXPECT_FALSE(fs::exists(dir_ / "none"));
  ASSERT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 0);
  std::ifstream in(out / "results.json");
  const nlohmann::json r = nlohmann::json::parse(in);
  EXPECT_EQ(r["description"], study_["description"]);
  const auto& c = r["cases"]["planar_fixed_point"];
  EXPECT_EQ(c["description"], "pressing on a plane");
  EXPECT_EQ(c["runs"]["rnn"]["description"], "with optimisation");
  EXPECT_FALSE(c["runs"]["rnn_noopt"].contains("description"));
  std::ifstream page(out / "index.html");
  const std::string html(std::istreambuf_iterator<char>(page), {});
  for (const char* text : {"pressing on a plane", "with optimisation"})
    EXPECT_NE(html.find(text), std::string::npos) << text;
}

// A sweep runs as generated runs whose swept values reach results.json; a
// run's `log` keeps every k-th tick gzip-compressed, or no CSV at all (and
// the report then links none).
TEST_F(CliTest, ASweepAndWhatItsLogsKeep) {
  nlohmann::json& c = study_["cases"][0];
  c.erase("paper");
  c["runs"] =
      nlohmann::json::array({{{"name", "rnn"},
                              {"controller", {{"variant", "rnn"}}},
                              {"log", {{"every_ticks", 10}, {"gzip", true}}}},
                             {{"name", "quiet"},
                              {"controller", {{"variant", "rnn"}}},
                              {"log", {{"csv", false}}}}});
  c["sweep"] = {{"grid", {{"gains.k", {6, 8}}}}};
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + s + " --only planar_fixed_point --out " +
                   out.string() + " -q"),
            0);
  std::ifstream in(out / "results.json");
  const nlohmann::json r = nlohmann::json::parse(in);
  const auto& runs = r["cases"]["planar_fixed_point"]["runs"];
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs["rnn-g1"]["sweep"]["gains.k"], 8);
  EXPECT_EQ(runs["rnn-g0"]["csv"], "runs/planar_fixed_point/rnn-g0.csv.gz");
  EXPECT_TRUE(fs::exists(out / "runs/planar_fixed_point/rnn-g0.csv.gz"));
  EXPECT_TRUE(runs["quiet-g0"]["csv"].is_null());
  EXPECT_FALSE(fs::exists(out / "runs/planar_fixed_point/quiet-g0.csv"));
  EXPECT_TRUE(runs["quiet-g0"].contains("metrics"));
  std::ifstream page(out / "index.html");
  const std::string html(std::istreambuf_iterator<char>(page), {});
  EXPECT_EQ(html.find("quiet-g0.csv"), std::string::npos);
  EXPECT_NE(html.find("rnn-g0.csv.gz"), std::string::npos);
}

// --shard K/N and a Slurm array task's variables run the same share; a shard
// spelled wrong or a task outside its array is exit 2 with nothing written.
TEST_F(CliTest, ShardsFromTheOptionOrFromSlurm) {
  const std::string s = Write(study_, "s.json");
  auto runs_in = [](const fs::path& out) {
    std::ifstream in(out / "results.json");
    const nlohmann::json r = nlohmann::json::parse(in);
    std::vector<std::string> names;
    for (const auto& c : r["cases"].items())
      for (const auto& run : c.value()["runs"].items())
        names.push_back(c.key() + "/" + run.key());
    return std::pair{names, r["shard"]};
  };
  ASSERT_EQ(RunCli("run " + s + " --shard 2/2 --out " + (dir_ / "a").string() +
                   " -q"),
            0);
  const auto [a, a_shard] = runs_in(dir_ / "a");
  EXPECT_EQ(a, (std::vector<std::string>{"planar_fixed_point/rnn_noopt"}));
  EXPECT_EQ(a_shard, (nlohmann::json{{"k", 2}, {"n", 2}}));
  // Array 10-12 step 2, task 12: the second of two.
  ASSERT_EQ(RunCli("run " + s + " --out " + (dir_ / "b").string() + " -q",
                   "SLURM_ARRAY_TASK_ID=12 SLURM_ARRAY_TASK_MIN=10 "
                   "SLURM_ARRAY_TASK_STEP=2 SLURM_ARRAY_TASK_COUNT=2"),
            0);
  EXPECT_EQ(runs_in(dir_ / "b").first, a);
  for (const char* bad : {"0/2", "3/2", "1/0", "a/2", "1", "1/2/3"})
    EXPECT_EQ(RunCli("run " + s + " --shard " + std::string(bad) + " --out " +
                     (dir_ / "bad").string()),
              2)
        << bad;
  EXPECT_EQ(RunCli("run " + s + " --out " + (dir_ / "bad").string(),
                   "SLURM_ARRAY_TASK_ID=13 SLURM_ARRAY_TASK_MIN=10 "
                   "SLURM_ARRAY_TASK_STEP=2 SLURM_ARRAY_TASK_COUNT=2"),
            2);
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// A study killed after its first run resumes from the run cache: the run
// is not simulated again and the output equals an uninterrupted one's.
TEST_F(CliTest, AnInterruptedStudyResumesToTheSameResults) {
  nlohmann::json& c = study_["cases"][0];
  c["runs"].push_back({{"name", "rnn_slow"}, {"gains", {{"k", 6}}}});
  c["runs"][1]["duration_s"] = 4.0;  // ~1 s of work each: killed in them
  c["runs"][2]["duration_s"] = 4.0;
  const std::string s = Write(study_, "s.json");
  const fs::path whole = dir_ / "whole", resumed = dir_ / "resumed";
  ASSERT_EQ(RunCli("run " + s + " --out " + whole.string() + " -q -j 1"), 0);
  const pid_t pid = StartRun(s, resumed);
  auto entries = [&] {
    int n = 0;
    std::error_code ec;
    // Entries in place only: a hidden folder is one being written.
    for (const auto& e : fs::directory_iterator(resumed / ".cache", ec))
      n += e.path().filename().string()[0] != '.' &&
           fs::exists(e.path() / "entry.json");
    return n;
  };
  for (int i = 0; i < 3000 && entries() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the study ended before it was killed";
  EXPECT_EQ(entries(), 1);
  EXPECT_FALSE(fs::exists(resumed / "results.json"));
  const auto [text, rc] =
      RunCliOutput("run " + s + " --out " + resumed.string() + " -q -j 1");
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("1 of 3 runs from the run cache, 2 to simulate"),
            std::string::npos)
      << text;
  EXPECT_EQ(CountSimulated(text), 2) << text;
  EXPECT_EQ(WithoutWallTimes(ReadResults(resumed)),
            WithoutWallTimes(ReadResults(whole)));
  ExpectSameFiles(whole, resumed);
}

// A run is simulated again when its config, an input file it reads or
// --force says so, and only then; runs left out by --only stay cached.
TEST_F(CliTest, TheRunCacheRerunsWhatChanged) {
  const fs::path urdf = dir_ / "arm.urdf";
  fs::copy_file(std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/planar4.urdf",
                urdf);
  study_["cases"].push_back(study_["cases"][0]);
  study_["cases"][1]["name"] = "copy";
  study_["cases"][1].erase("paper");
  study_["cases"][1]["robot"]["urdf"] = urdf.string();
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  auto simulated = [&](const std::string& extra) {
    const auto [text, rc] =
        RunCliOutput("run " + s + " --out " + out.string() + " -q " + extra);
    EXPECT_EQ(rc, 0) << text;
    return CountSimulated(text);
  };
  EXPECT_EQ(simulated(""), 4);
  EXPECT_EQ(simulated(""), 0);
  std::ofstream(urdf, std::ios::app) << "<!-- edited -->\n";
  EXPECT_EQ(simulated(""), 2);  // the case that reads it
  study_["cases"][0]["runs"][0]["gains"]["k"] = 7;
  Write(study_, "s.json");
  EXPECT_EQ(simulated(""), 1);
  EXPECT_EQ(simulated("--only copy"), 0);
  EXPECT_EQ(simulated(""), 0);  // --only kept the others' entries
  EXPECT_EQ(simulated("--force"), 4);
  const nlohmann::json r = ReadResults(out);
  const std::string hash = r["cases"]["copy"]["runs"]["rnn"]["hash"];
  EXPECT_EQ(hash.size(), 64u);
  ASSERT_TRUE(fs::exists(out / ".cache" / hash / "entry.json"));
  // A damaged entry, or one naming a file outside its folder, is no entry.
  std::ofstream(out / ".cache" / hash / "entry.json") << "{\"hash\": 1";
  EXPECT_EQ(simulated(""), 1);
  nlohmann::json entry =
      nlohmann::json::parse(Slurp(out / ".cache" / hash / "entry.json"));
  entry["csv"] = "run.csv/../../../../escaped.csv";
  std::ofstream(out / ".cache" / hash / "entry.json") << entry.dump();
  EXPECT_EQ(simulated(""), 1);
  EXPECT_FALSE(fs::exists(dir_ / "escaped.csv"));
}

// One study on both engines: --engine sets every run's engine (and the
// default output folder), results.json names it, merge of shards run with
// it equals the whole, and compare of the two outputs matches every run,
// names both engines and finds the servo plant's torques equal to
// round-off (both engines step semi-explicit Euler under the same forces).
TEST_F(CliTest, OneStudyOnBothEnginesCompared) {
  if (!mfstudy::model::IsAvailable(mfstudy::model::Engine::kMujoco))
    GTEST_SKIP() << "this build has no MuJoCo (libmujoco-dev)";
  study_["cases"][0]["plant"]["tracking"] = "servo";
  const std::string s = Write(study_, "s.json");
  const fs::path a = dir_ / "a", b = dir_ / "b", merged = dir_ / "merged",
                 page = dir_ / "compare";
  ASSERT_EQ(RunCli("run " + s + " --out " + a.string() + " -q"), 0);
  ASSERT_EQ(RunCli("run " + s + " --engine mujoco --out " + b.string() + " -q"),
            0);
  std::string shards;
  for (int k = 1; k <= 2; ++k) {
    const fs::path d = dir_ / ("shard" + std::to_string(k));
    ASSERT_EQ(RunCli("run " + s + " --engine mujoco --shard " +
                     std::to_string(k) + "/2 --out " + d.string() + " -q"),
              0);
    shards += " " + d.string();
  }
  ASSERT_EQ(RunCli("merge" + shards + " --out " + merged.string() + " -q"), 0);
  EXPECT_EQ(WithoutWallTimes(ReadResults(merged)),
            WithoutWallTimes(ReadResults(b)));
  const nlohmann::json ra = ReadResults(a), rb = ReadResults(b);
  EXPECT_FALSE(ra.contains("overrides"));
  EXPECT_EQ(rb["overrides"]["engine"], "mujoco");
  for (const auto& [results, engine] :
       {std::pair{&ra, "simbody"}, std::pair{&rb, "mujoco"}})
    for (const auto& run : (*results)["cases"]["planar_fixed_point"]["runs"])
      EXPECT_EQ(run["engine"], engine);
  ASSERT_EQ(RunCli("compare " + a.string() + " " + b.string() + " --out " +
                   page.string()),
            0);
  std::ifstream in(page / "compare.json");
  const nlohmann::json c = nlohmann::json::parse(in);
  EXPECT_EQ(c["summary"]["matched_runs"], 2);
  EXPECT_EQ(c["summary"]["status_changes"], 0);
  for (const auto& run : c["runs"]) {
    EXPECT_EQ(run["engine_a"], "simbody");
    EXPECT_EQ(run["engine_b"], "mujoco");
    bool seen = false;
    for (const auto& m : run["metrics"])
      if (m["metric"] == "steady_tau_norm_Nm") {
        seen = true;
        EXPECT_LT(std::abs(m["relative"].get<double>()), 1e-9) << m;
      }
    EXPECT_TRUE(seen);
  }
  EXPECT_NE(Slurp(page / "index.html").find("mujoco"), std::string::npos);
}

// Shards merged equal the whole study; merge refuses an incomplete or mixed
// set of shards, and an --out that is one of them, with exit 2.
TEST_F(CliTest, MergedShardsEqualTheWholeStudy) {
  study_["cases"].push_back(study_["cases"][0]);
  study_["cases"][1]["name"] = "second";
  study_["cases"][1]["gains"]["k"] = 6;
  const std::string s = Write(study_, "s.json");
  const fs::path whole = dir_ / "whole", merged = dir_ / "merged";
  ASSERT_EQ(RunCli("run " + s + " --out " + whole.string() + " -q"), 0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const fs::path d = dir_ / ("shard" + std::to_string(k));
    ASSERT_EQ(RunCli("run " + s + " --shard " + std::to_string(k) +
                     "/3 --out " + d.string() + " -q"),
              0);
    shards += " " + d.string();
  }
  const auto [text, rc] =
      RunCliOutput("merge" + shards + " --out " + merged.string() + " -q");
  ASSERT_EQ(rc, 0) << text;
  EXPECT_EQ(CountSimulated(text), 0) << text;
  EXPECT_EQ(WithoutWallTimes(ReadResults(merged)),
            WithoutWallTimes(ReadResults(whole)));
  ExpectSameFiles(whole, merged);
  const std::string s1 = (dir_ / "shard1").string(),
                    s2 = (dir_ / "shard2").string();
  const fs::path bad = dir_ / "bad";
  EXPECT_EQ(RunCli("merge " + s1 + " " + s2 + " --out " + bad.string()), 2);
  EXPECT_EQ(RunCli("merge" + shards + " " + s1 + " --out " + bad.string()), 2);
  EXPECT_EQ(RunCli("merge" + shards + " --out " + s1), 2);
  EXPECT_EQ(RunCli("merge" + shards + " " + whole.string() + " --out " +
                   bad.string()),
            2);
  study_["cases"][1]["gains"]["k"] = 7;  // the study changed: a stale shard
  const std::string other = Write(study_, "other.json");
  const fs::path o1 = dir_ / "o1";
  ASSERT_EQ(
      RunCli("run " + other + " --shard 1/3 --out " + o1.string() + " -q"), 0);
  EXPECT_EQ(RunCli("merge " + o1.string() + " " + s2 + " " +
                   (dir_ / "shard3").string() + " --out " + bad.string()),
            2);
  Write(study_, "s.json");
  EXPECT_EQ(RunCli("merge" + shards + " --out " + bad.string()), 2);
  EXPECT_FALSE(fs::exists(bad));
}

// A sweep of more than twelve runs is reported as a sweep: its summary and
// figures, no curve per run, and figures of its own (and a log kept) only
// for a run that asks; the page folds the table of every run.
TEST_F(CliTest, ALargeSweepIsReportedAsASweep) {
  nlohmann::json& c = study_["cases"][0];
  c.erase("paper");
  c["sweep"] = {{"grid", {{"gains.k", {2, 3, 4, 5, 6, 7, 8}}}}};
  c["runs"][0]["report"] = {{"run_figures", true}};  // the rnn-g… runs ask
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 0);
  const nlohmann::json r = ReadResults(out);
  const nlohmann::json& cs = r["cases"]["planar_fixed_point"];
  ASSERT_EQ(cs["runs"].size(), 14u);
  const nlohmann::json& sum = cs["sweep_summary"];
  EXPECT_EQ(sum["runs"], 14);
  int not_ok = 0;
  for (const auto& run : cs["runs"].items())
    not_ok += run.value()["status"] != "ok";
  ASSERT_GT(not_ok, 0) << "the test needs runs that are not ok";
  EXPECT_EQ(sum["failing"].size(), static_cast<size_t>(not_ok));
  EXPECT_EQ(sum["torque_reduction"]["pairs"].get<int>() > 0, true);
  EXPECT_GE(cs["sweep_figures"].size(), 6u);
  int detailed = 0;
  for (const nlohmann::json& f : cs["figures"]) {
    const std::string src = f;
    EXPECT_EQ(src.find("tau_norm"), std::string::npos) << src;
    EXPECT_EQ(src.find("rnn_noopt"), std::string::npos) << src;
    detailed +=
        src.size() > 11 && src.compare(src.size() - 11, 11, "_joints.png") == 0;
  }
  EXPECT_EQ(detailed, 7);  // rnn-g0 … rnn-g6
  for (const auto& run : cs["runs"].items()) {
    const fs::path entry =
        out / ".cache" / run.value()["hash"].get<std::string>();
    EXPECT_EQ(fs::exists(entry / "log.msgpack.gz"),
              run.key().rfind("rnn_noopt", 0) != 0)
        << run.key();
  }
  for (const nlohmann::json& f : cs["sweep_figures"])
    EXPECT_TRUE(fs::exists(out / f["src"].get<std::string>())) << f["src"];
  const std::string html = Slurp(out / "index.html");
  for (const char* text :
       {"<h3>The sweep</h3>", "<details><summary>Every run (14)",
        "runs not ok (each config reruns its run alone)"})
    EXPECT_NE(html.find(text), std::string::npos) << text;
}

// A URDF with a continuous joint (no position limits) runs and is reported
// like any other: no infinite limit reaches a figure or results.json.
TEST_F(CliTest, AContinuousJointRunsAndIsReported) {
  std::ifstream in(std::string(MFSTUDY_SOURCE_DIR) +
                   "/data/robots/planar4.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), {});
  const std::string joint1 = "<joint name=\"joint1\" type=\"revolute\">";
  ASSERT_NE(urdf.find(joint1), std::string::npos);
  urdf.replace(urdf.find(joint1), joint1.size(),
               "<joint name=\"joint1\" type=\"continuous\">");
  std::ofstream(dir_ / "continuous.urdf") << urdf;
  for (auto& c : study_["cases"])
    c["robot"]["urdf"] = (dir_ / "continuous.urdf").string();
  // The study's own position limits would hide the URDF's: none here.
  ASSERT_TRUE(study_["defaults"]["limits"].contains("q_min"));
  study_["defaults"]["limits"].erase("q_min");
  study_["defaults"]["limits"].erase("q_max");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + Write(study_, "s.json") + " --out " + out.string() +
                   " -q"),
            0);
  std::ifstream r(out / "results.json");
  const nlohmann::json results = nlohmann::json::parse(r);
  EXPECT_EQ(results["cases"]["planar_fixed_point"]["runs"]["rnn"]["status"],
            "ok");
  EXPECT_GT(fs::file_size(out / "figures/planar_fixed_point_rnn_joints.png"),
            1000u);
}

TEST_F(CliTest, BadConfigExitsNonZeroAndKeepsThePreviousOutput) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + Write(study_, "good.json") + " --out " +
                   out.string() + " -q"),
            0);
  const auto stamp = fs::last_write_time(out / "results.json");
  nlohmann::json bad = study_;
  bad["cases"][0]["gains"]["eps"] = -1;
  EXPECT_EQ(RunCli("run " + Write(bad, "bad.json") + " --out " + out.string() +
                   " -q"),
            2);
  EXPECT_EQ(fs::last_write_time(out / "results.json"), stamp);
  const fs::path fresh = dir_ / "fresh";
  EXPECT_EQ(RunCli("run " + Write(bad, "bad.json") + " --out " +
                   fresh.string() + " -q"),
            2);
  EXPECT_FALSE(fs::exists(fresh));
}

// A run killed midway (SIGKILL: no chance to clean up) leaves the previous
// output exactly as it was: everything is staged in a hidden sibling first.
TEST_F(CliTest, KilledRunLeavesThePreviousOutputIntact) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + Write(study_, "s.json") + " --out " + out.string() +
                   " -q"),
            0);
  const auto stamp = fs::last_write_time(out / "results.json");
  nlohmann::json longer = study_;
  longer["cases"][0]["duration_s"] =
      60.0;  // ~10 s of work: killed long before the end
  const std::string cmd = "timeout -s KILL 1 " + std::string(MFSTUDY_BINARY) +
                          " run " + Write(longer, "long.json") + " --out " +
                          out.string() + " -q >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 137);  // timeout's status for a killed child
  EXPECT_EQ(fs::last_write_time(out / "results.json"), stamp);
  EXPECT_TRUE(fs::exists(out / "index.html"));
  EXPECT_TRUE(fs::exists(out / "runs/planar_fixed_point/rnn.csv"));
}

// --out replaces only an earlier mfstudy output (or an empty folder), and
// says so before simulating anything; run and identify alike.
TEST_F(CliTest, OutRefusesToReplaceWhatIsNotAnOutput) {
  const std::string study = Write(study_, "s.json");
  const fs::path file = dir_ / "notes.txt";
  std::ofstream(file) << "my notes\n";
  EXPECT_EQ(RunCli("run " + study + " --out " + file.string() + " -q"), 2);
  const fs::path thesis = dir_ / "thesis";
  fs::create_directories(thesis);
  std::ofstream(thesis / "thesis.tex") << "\\documentclass{book}\n";
  EXPECT_EQ(RunCli("run " + study + " --out " + thesis.string() + " -q"), 2);
  std::ofstream(dir_ / "log.csv") << "depth,force\n0.001,1\n0.002,2\n0.003,3\n";
  EXPECT_EQ(RunCli("identify " + (dir_ / "log.csv").string() +
                   " --model linear --out " + thesis.string() + " -q"),
            2);
  std::ifstream notes(file);
  std::string line;
  std::getline(notes, line);
  EXPECT_EQ(line, "my notes");
  EXPECT_TRUE(fs::exists(thesis / "thesis.tex"));
  EXPECT_EQ(std::distance(fs::directory_iterator(thesis), {}), 1);
}

// A trailing slash and "." name the folder itself; an earlier output is
// replaced in one step, leaving no hidden sibling behind, and the leftovers of
// dead processes are removed.
TEST_F(CliTest, OutWithSlashOrDotAndRepeatedPublishing) {
  const std::string study = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + study + " --out " + out.string() + "/ -q"), 0);
  EXPECT_TRUE(fs::exists(out / "results.json"));
  for (const char* stale : {".out.tmp.999999999", ".out.old.999999999"})
    fs::create_directories(dir_ / stale / "runs");
  ASSERT_EQ(RunCli("run " + study + " --out " + out.string() + " -q"), 0);
  EXPECT_TRUE(fs::exists(out / "results.json"));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
  const fs::path here = dir_ / "here";
  fs::create_directories(here);
  const std::string cmd = "cd " + here.string() + " && " +
                          std::string(MFSTUDY_BINARY) + " run " + study +
                          " --out . -q >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  EXPECT_TRUE(fs::exists(here / "results.json"));
}

// The exit code of the CLI with `args`, every file it (or gnuplot) writes
// limited to `limit_kb` kilobytes: writes past it fail as on a full disk.
int RunCliOnAFullDisk(const std::string& args, int limit_kb) {
  const std::string cmd = "bash -c 'trap \"\" XFSZ; ulimit -f " +
                          std::to_string(limit_kb) + "; exec " +
                          std::string(MFSTUDY_BINARY) + " " + args +
                          "' >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// A write that fails is exit code 1 with nothing published: the previous
// output stays, no staging folder is left, no truncated file is kept.
TEST_F(CliTest, FullDiskIsAnErrorAndPublishesNothing) {
  const std::string study = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + study + " --out " + out.string() + " -q"), 0);
  const auto stamp = fs::last_write_time(out / "results.json");
  // --force: the runs are written again (the run cache holds them).
  EXPECT_EQ(RunCliOnAFullDisk(
                "run " + study + " --out " + out.string() + " -q --force", 64),
            1);
  EXPECT_EQ(fs::last_write_time(out / "results.json"), stamp);
  // identify: a small identify.json, a figure cut short.
  std::string log = "t,depth,force,depth_rate\n";
  for (int i = 0; i < 2000; ++i)
    log += std::to_string(1e-3 * i) + "," + std::to_string(1e-6 * i) + "," +
           std::to_string(2e-3 * i) + ",0.001\n";
  std::ofstream(dir_ / "log.csv") << log;
  const fs::path id_out = dir_ / "id";
  EXPECT_EQ(
      RunCliOnAFullDisk("identify " + (dir_ / "log.csv").string() +
                            " --model linear --out " + id_out.string() + " -q",
                        8),
      1);
  EXPECT_FALSE(fs::exists(id_out));
  const fs::path mesh = dir_ / "plate.off";
  EXPECT_EQ(RunCliOnAFullDisk(
                "make-mesh bumpy-plate --cells 200 --out " + mesh.string(), 64),
            1);
  EXPECT_FALSE(fs::exists(mesh));
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
}

// A run that fails (here its log would not fit in memory) fails alone: the
// study is published with the others, exit code 1, whatever --jobs.
TEST_F(CliTest, AFailingRunFailsAloneWithAnyJobs) {
  nlohmann::json two = study_;
  two["cases"].push_back(study_["cases"][0]);
  two["cases"][1]["name"] = "too_long";
  two["cases"][1]["duration_s"] = 3e4;  // 3e7 ticks
  two["cases"][1].erase("paper");
  const std::string study = Write(two, "two.json");
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = dir_ / (std::string("out") + jobs);
    EXPECT_EQ(RunCli("run " + study + " --jobs " + jobs + " --out " +
                     out.string() + " -q"),
              1)
        << jobs;
    std::ifstream in(out / "results.json");
    ASSERT_TRUE(in) << jobs;
    const nlohmann::json r = nlohmann::json::parse(in);
    const nlohmann::json& runs = r["cases"];
    EXPECT_EQ(runs["planar_fixed_point"]["runs"]["rnn"]["status"], "ok");
    EXPECT_EQ(runs["too_long"]["runs"]["rnn"]["status"], "failed");
    EXPECT_NE(
        runs["too_long"]["runs"]["rnn"]["message"].get<std::string>().find(
            "duration_s * control_rate_hz"),
        std::string::npos);
  }
}

// A case whose figures cannot be drawn (here gnuplot, found on PATH, fails)
// keeps its runs: the study is published with the case's report_error, and
// the exit code is 1.
TEST_F(CliTest, ACaseWhoseFiguresFailIsPublishedWithItsReason) {
  const fs::path bin = dir_ / "bin";
  fs::create_directories(bin);
  std::ofstream(bin / "gnuplot")
      << "#!/bin/sh\necho broken gnuplot >&2\nexit 1\n";
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  const std::string study = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  const std::string cmd = "PATH=" + bin.string() + ":\"$PATH\" " +
                          MFSTUDY_BINARY + " run " + study + " --out " +
                          out.string() + " -q >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  std::ifstream in(out / "results.json");
  ASSERT_TRUE(in);
  const nlohmann::json c =
      nlohmann::json::parse(in)["cases"]["planar_fixed_point"];
  EXPECT_EQ(c["runs"]["rnn"]["status"], "ok");
  ASSERT_TRUE(c.contains("report_error"));
  EXPECT_NE(c["report_error"].get<std::string>().find("broken gnuplot"),
            std::string::npos)
      << c["report_error"];
  EXPECT_TRUE(fs::exists(out / "index.html"));
}

}  // namespace
