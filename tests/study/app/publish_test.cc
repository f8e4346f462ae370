// Tests for study/app/publish.h: one writer per output. A second `run` on an
// output being written exits 2 naming the writer's process, and the first
// publishes what a run alone publishes.
#include "study/app/publish.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "tests/study/app/cli_helpers.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using testing::CliTest;
using testing::ExpectSameFiles;
using testing::ReadResults;
using testing::RunCli;
using testing::RunCliOutput;
using testing::Slurp;
using testing::StartRun;
using testing::WithoutWallTimes;

using PublishTest = CliTest;

TEST_F(PublishTest, ASecondWriterIsToldWhichProcessIsWriting) {
  // Two runs of about a second of work each, one at a time: the first
  // writer holds the output for a few seconds.
  nlohmann::json& c = study_["cases"][0];
  c["duration_s"] = 4.0;
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out", alone = dir_ / "alone";
  const pid_t pid = StartRun(s, out);
  const std::string holder = std::to_string(pid);
  for (int i = 0; i < 6000 && Slurp(out / kLockFile) != holder; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(Slurp(out / kLockFile), holder) << "the first writer never locked";
  const auto [text, rc] =
      RunCliOutput("run " + s + " --out " + out.string() + " -q -j 1");
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find(out.string() + " is being written by process " + holder),
            std::string::npos)
      << text;
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the first writer failed";
  // What the first writer published is a run alone's.
  ASSERT_EQ(RunCli("run " + s + " --out " + alone.string() + " -q"), 0);
  EXPECT_EQ(WithoutWallTimes(ReadResults(out)),
            WithoutWallTimes(ReadResults(alone)));
  ExpectSameFiles(alone, out);
  // The lock goes with its writer: the next run writes.
  EXPECT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 0);
}

}  // namespace
}  // namespace mfstudy::study
