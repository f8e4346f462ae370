#pragma once

// What the CLI's tests share: running the program, a short study to run,
// and comparing two outputs.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "tests/test_utilities.h"

namespace mfstudy::testing {

namespace fs = std::filesystem;

// `env`: VAR=value assignments for the command, e.g. a Slurm task's.
inline int RunCli(const std::string& args, const std::string& env = "") {
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") +
                          std::string(MFSTUDY_BINARY) + " " + args +
                          " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The output of the CLI with `args` (stdout and stderr) and its exit code.
inline std::pair<std::string, int> RunCliOutput(const std::string& args) {
  const std::string cmd = std::string(MFSTUDY_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  for (size_t got; (got = fread(buf, 1, sizeof buf, pipe)) > 0;)
    text.append(buf, got);
  const int rc = pclose(pipe);
  return {text, WIFEXITED(rc) ? WEXITSTATUS(rc) : -1};
}

// `mfstudy run STUDY --out OUT -q -j 1` started in a child process (its
// stderr to /dev/null), not waited for: its pid.
inline pid_t StartRun(const std::string& study, const fs::path& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stderr)) _exit(126);
    execl(MFSTUDY_BINARY, MFSTUDY_BINARY, "run", study.c_str(), "--out",
          out.c_str(), "-q", "-j", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// A folder of the test's own and a short copy of the paper study (its first
// case, 0.7 s), with absolute paths to the robot.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = UniqueTempDir(
        "mfstudy_cli_" +
        std::string(
            ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // A short copy of the paper study, with absolute paths to the robot.
    std::ifstream in(std::string(MFSTUDY_SOURCE_DIR) +
                     "/data/studies/paper.json");
    study_ = nlohmann::json::parse(in);
    study_["cases"] =
        nlohmann::json::array({study_["cases"][0]});  // planar_fixed_point
    for (auto& c : study_["cases"]) {
      c["robot"]["urdf"] =
          std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/planar4.urdf";
      c["duration_s"] = 0.7;  // first contact at 0.54 s: a run that never
      c["settle_s"] = 0.6;    // touched the surface would not be ok
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const nlohmann::json& j, const std::string& name) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << j.dump(2);
    return p.string();
  }
  fs::path dir_;
  nlohmann::json study_;
};

// results.json without what differs between equal studies: wall times.
inline nlohmann::json WithoutWallTimes(nlohmann::json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& key = it.key();
      if (key.size() >= 6 && key.compare(key.size() - 6, 6, "wall_s") == 0) {
        it = j.erase(it);
      } else {
        *it = WithoutWallTimes(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) v = WithoutWallTimes(v);
  }
  return j;
}

inline nlohmann::json ReadResults(const fs::path& out) {
  std::ifstream in(out / "results.json");
  return nlohmann::json::parse(in);
}

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Every file of the two outputs' runs/, figures/ and frames/ byte for byte.
inline void ExpectSameFiles(const fs::path& a, const fs::path& b) {
  size_t files = 0;
  for (const char* sub : {"runs", "figures", "frames", "config"})
    for (const auto& e : fs::recursive_directory_iterator(a / sub)) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), a);
      EXPECT_TRUE(fs::exists(b / rel)) << rel;
      EXPECT_TRUE(Slurp(e.path()) == Slurp(b / rel)) << rel;
      ++files;
    }
  EXPECT_GT(files, 10u);
}

// How many runs a -q study simulated: one "… in X s wall" line each.
inline int CountSimulated(const std::string& text) {
  int n = 0;
  for (size_t at = 0; (at = text.find(" s wall", at)) != std::string::npos;
       ++at)
    ++n;
  return n;
}

}  // namespace mfstudy::testing
