// Tests for study/app/run_cache.h, through the CLI as a user meets it: what
// a run cache holds is evidence checked before it is used or published. An
// entry tampered with, truncated or linked elsewhere is simulated again and
// the output is the one a clean run publishes; merge refuses a shard's
// edited entry by name; nothing is written or read through a link.
#include "study/app/run_cache.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tests/study/app/cli_helpers.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CliTest;
using testing::CountSimulated;
using testing::ExpectSameFiles;
using testing::ReadResults;
using testing::RunCli;
using testing::RunCliOutput;
using testing::Slurp;
using testing::WithoutWallTimes;

using RunCacheTest = CliTest;

// results.json as two equal studies give it: without wall times, and
// without the account of the cache entries a run replaced.
json Comparable(const json& results) {
  json j = WithoutWallTimes(results);
  j.erase("cache_entries_replaced");
  return j;
}

void Overwrite(const fs::path& file, const std::string& text) {
  fs::permissions(file, fs::perms::owner_write, fs::perm_options::add);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

// Each kind of file of an entry, and the published CSV that links to one,
// damaged in each way a disk, an editor or an attacker would: the run is
// simulated again, said so on stderr and in results.json, and every
// published file equals a clean run's; the cache is whole again after.
TEST_F(RunCacheTest, ATamperedEntryIsSimulatedAgainAndPublishesTheCleanOutput) {
  const std::string s = Write(study_, "s.json");
  const fs::path clean = dir_ / "clean", out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + s + " --out " + clean.string() + " -q"), 0);
  ASSERT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 0);
  const json clean_results = Comparable(ReadResults(clean));
  const std::string hash =
      ReadResults(out)["cases"]["planar_fixed_point"]["runs"]["rnn"]["hash"];
  const fs::path entry = out / ".cache" / hash;
  const fs::path mine = dir_ / "mine.txt";
  std::ofstream(mine) << "my own file\n";
  auto resize_to = [](const fs::path& file, double fraction) {
    fs::resize_file(
        file, static_cast<uintmax_t>(fraction *
                                     static_cast<double>(fs::file_size(file))));
  };
  const std::vector<std::pair<std::string, std::function<void()>>> tampers = {
      {"CSV cut to a third", [&] { resize_to(entry / "run.csv", 1.0 / 3); }},
      {"CSV with one byte changed",
       [&] {
         std::string text = Slurp(entry / "run.csv");
         text[text.size() / 2] = text[text.size() / 2] == '1' ? '2' : '1';
         Overwrite(entry / "run.csv", text);
       }},
      {"CSV a link to a user's file",
       [&] {
         fs::remove(entry / "run.csv");
         fs::create_symlink(mine, entry / "run.csv");
       }},
      {"log cut in half", [&] { resize_to(entry / "log.msgpack.gz", 0.5); }},
      {"log garbage", [&] { Overwrite(entry / "log.msgpack.gz", "garbage"); }},
      {"log removed", [&] { fs::remove(entry / "log.msgpack.gz"); }},
      {"entry.json with a metric edited",
       [&] {
         json j = json::parse(Slurp(entry / "entry.json"));
         j["metrics"]["J_tau_Nms"] = 12345;
         Overwrite(entry / "entry.json", j.dump(2));
       }},
      {"entry.json cut in half", [&] { resize_to(entry / "entry.json", 0.5); }},
      {"the entry's folder a link",
       [&] {
         fs::rename(entry, dir_ / "moved");
         fs::create_directory_symlink(dir_ / "moved", entry);
       }},
      {"the published CSV edited in place",
       [&] {
         const fs::path csv = out / "runs/planar_fixed_point/rnn.csv";
         fs::permissions(csv, fs::perms::owner_write, fs::perm_options::add);
         std::ofstream(csv, std::ios::app) << "1,2,3\n";
       }},
  };
  for (const auto& [what, tamper] : tampers) {
    SCOPED_TRACE(what);
    tamper();
    const auto [text, rc] =
        RunCliOutput("run " + s + " --out " + out.string() + " -q");
    ASSERT_EQ(rc, 0) << text;
    EXPECT_NE(text.find("planar_fixed_point/rnn: its cache entry is not used"),
              std::string::npos)
        << text;
    EXPECT_EQ(CountSimulated(text), 1) << text;
    const json results = ReadResults(out);
    ASSERT_TRUE(results.contains("cache_entries_replaced"));
    EXPECT_EQ(results["cache_entries_replaced"][0]["run"], "rnn");
    EXPECT_EQ(results["cache_entries_replaced"][0]["entry"], hash);
    EXPECT_EQ(Comparable(results), clean_results);
    ExpectSameFiles(clean, out);
    EXPECT_EQ(Slurp(out / "runs/planar_fixed_point/rnn.csv"),
              Slurp(clean / "runs/planar_fixed_point/rnn.csv"));
    EXPECT_EQ(Slurp(mine), "my own file\n");
    EXPECT_FALSE(fs::is_symlink(entry));
  }
  // Whole again: nothing to simulate, nothing replaced.
  const auto [text, rc] =
      RunCliOutput("run " + s + " --out " + out.string() + " -q");
  ASSERT_EQ(rc, 0) << text;
  EXPECT_EQ(CountSimulated(text), 0) << text;
  EXPECT_FALSE(ReadResults(out).contains("cache_entries_replaced"));
}

// A shard is evidence from elsewhere: an entry of it that fails its check is
// refused by name (exit 2, nothing written), not quietly replaced, and the
// shard run again is merged.
TEST_F(RunCacheTest, MergeRefusesAShardWhoseEntryFailsItsCheck) {
  const std::string s = Write(study_, "s.json");
  const fs::path s1 = dir_ / "shard1", s2 = dir_ / "shard2",
                 merged = dir_ / "merged";
  ASSERT_EQ(RunCli("run " + s + " --shard 1/2 --out " + s1.string() + " -q"),
            0);
  ASSERT_EQ(RunCli("run " + s + " --shard 2/2 --out " + s2.string() + " -q"),
            0);
  const std::string merge =
      "merge " + s1.string() + " " + s2.string() + " --out " + merged.string();
  const std::string hash =
      ReadResults(s1)["cases"]["planar_fixed_point"]["runs"]["rnn"]["hash"];
  const fs::path entry = s1 / ".cache" / hash / "entry.json";
  json edited = json::parse(Slurp(entry));
  edited["metrics"]["J_tau_Nms"] = 12345;
  Overwrite(entry, edited.dump(2));
  auto [text, rc] = RunCliOutput(merge + " -q");
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("planar_fixed_point/rnn: " + entry.string()),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("entry_sha256"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(merged));
  // The other shard's log damaged: refused too.
  ASSERT_EQ(RunCli("run " + s + " --shard 1/2 --out " + s1.string() + " -q"),
            0);
  const std::string hash2 = ReadResults(
      s2)["cases"]["planar_fixed_point"]["runs"]["rnn_noopt"]["hash"];
  Overwrite(s2 / ".cache" / hash2 / "log.msgpack.gz", "damaged");
  std::tie(text, rc) = RunCliOutput(merge + " -q");
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("log.msgpack.gz"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(merged));
  ASSERT_EQ(RunCli("run " + s + " --shard 2/2 --out " + s2.string() + " -q"),
            0);
  std::tie(text, rc) = RunCliOutput(merge + " -q");
  EXPECT_EQ(rc, 0) << text;
  // A shard whose run cache is a link is refused before anything is read.
  fs::rename(s2 / ".cache", dir_ / "cache2");
  fs::create_directory_symlink(dir_ / "cache2", s2 / ".cache");
  std::tie(text, rc) = RunCliOutput(merge + " -q");
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("symbolic link"), std::string::npos) << text;
}

// Nothing is written through a link planted in an output: a linked run
// cache is refused (exit 2) with or without --force and the folder it names
// stays empty; a linked marker proves nothing and one to a missing file is
// not created; a linked lock file is not written through.
TEST_F(RunCacheTest, NothingIsWrittenThroughALink) {
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out", elsewhere = dir_ / "elsewhere";
  ASSERT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 0);
  fs::create_directories(elsewhere);
  fs::rename(out / ".cache", dir_ / "cache");
  fs::create_directory_symlink(elsewhere, out / ".cache");
  for (const char* extra : {"", " --force"}) {
    const auto [text, rc] =
        RunCliOutput("run " + s + " --out " + out.string() + " -q" + extra);
    EXPECT_EQ(rc, 2) << text;
    EXPECT_NE(text.find(".cache: the run cache is a symbolic link"),
              std::string::npos)
        << text;
    EXPECT_TRUE(fs::is_empty(elsewhere)) << extra;
  }
  fs::remove(out / ".cache");
  fs::rename(dir_ / "cache", out / ".cache");
  const fs::path planted = dir_ / "planted";
  fs::remove(out / ".mfstudy-output");
  fs::create_symlink(planted, out / ".mfstudy-output");
  EXPECT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 2);
  EXPECT_FALSE(fs::exists(planted));
  fs::remove(out / ".mfstudy-output");
  std::ofstream(out / ".mfstudy-output") << "mfstudy output\n";
  fs::remove(out / ".mfstudy-lock");
  fs::create_symlink(planted, out / ".mfstudy-lock");
  const auto [text, rc] = RunCliOutput("run " + s + " --out " + out.string());
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find(".mfstudy-lock: is a symbolic link"), std::string::npos)
      << text;
  EXPECT_FALSE(fs::exists(planted));
}

// A run killed while its entry was being written leaves a hidden folder in
// the cache; the next run (holding the output's lock) removes it.
TEST_F(RunCacheTest, AnUnfinishedEntryIsRemovedByTheNextRun) {
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 0);
  const fs::path unfinished = out / ".cache" / ".0123abcd.tmp.999999999";
  fs::create_directories(unfinished);
  std::ofstream(unfinished / "run.csv") << "t\n0\n";
  ASSERT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 0);
  EXPECT_FALSE(fs::exists(unfinished));
}

// The reader on its own: an entry records each file's size and SHA-256 and
// its own content's SHA-256; each is checked, and a file the entry does not
// record is not one of it.
TEST_F(RunCacheTest, VerifyCacheEntryChecksEveryRecordedFile) {
  const std::string s = Write(study_, "s.json");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(RunCli("run " + s + " --out " + out.string() + " -q"), 0);
  const std::string hash =
      ReadResults(out)["cases"]["planar_fixed_point"]["runs"]["rnn"]["hash"];
  const fs::path entry = out / ".cache" / hash;
  const json e = VerifyCacheEntry(entry);
  EXPECT_EQ(EntryFiles(e), (std::vector<std::string>{
                               "entry.json", "log.msgpack.gz", "run.csv"}));
  EXPECT_EQ(RecordedDigest(e, "run.csv"), CalcFileDigest(entry / "run.csv"));
  EXPECT_EQ(CalcFileDigest(entry / "run.csv").size_bytes,
            fs::file_size(entry / "run.csv"));
  // The SHA-256 of "abc" (FIPS 180-2, appendix B.1).
  EXPECT_EQ(CalcSha256("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  json edited = e;
  edited["files"]["run.csv"]["size_bytes"] = 1;
  Overwrite(entry / "entry.json", edited.dump());
  EXPECT_TRUE(testing::ThrowsContaining<std::runtime_error>(
      [&] { VerifyCacheEntry(entry); }, {"entry.json", "entry_sha256"}));
  json other_file = e;
  other_file["files"]["../escaped.csv"] = e["files"]["run.csv"];
  other_file.erase("entry_sha256");
  other_file["entry_sha256"] = CalcSha256(other_file.dump());
  Overwrite(entry / "entry.json", other_file.dump());
  EXPECT_TRUE(testing::ThrowsContaining<std::runtime_error>(
      [&] { VerifyCacheEntry(entry); },
      {"files.../escaped.csv", "not a file of an entry"}));
}

}  // namespace
}  // namespace mfstudy::study
