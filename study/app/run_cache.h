#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "study/config/config.h"
#include "study/run/run_log.h"
#include "study/run/runner.h"

namespace mfstudy::study {

/// A run's identity and a study's (docs/studies.md, "Resume and the run
/// cache"): SHA-256, in hex, of the program's version, the run's resolved
/// config (its one-run study: every key, input paths absolute) and the bytes
/// of every file the run reads (the URDF, a mesh). Any change to one of them
/// gives another hash; nothing else does.
class RunHasher {
 public:
  explicit RunHasher(std::string version) : version_(std::move(version)) {}
  std::string CalcRunHash(const RunConfig& run);
  /// Of the study's name and its runs' hashes in study order.
  std::string CalcStudyHash(const StudyConfig& study);

 private:
  std::string version_;
  /// Each input file is read once: path → digest of its bytes.
  std::map<std::string, std::string> file_digests_;
};

/// Finished runs kept by hash, one folder each, <cache>/<hash>/:
///   entry.json       the run's results entry (status, reasons, metrics, …);
///   log.msgpack.gz   its whole log (RunLogFileWriter), which the report draws
///                    (only for the runs the report reads: ReportReadsLog);
///   run.csv[.gz]     its CSV as the study's `log` asks (none for csv false).
/// A folder appears complete or not at all (assembled under another name,
/// then renamed), so a study killed at any point leaves only whole entries.
class RunCache {
 public:
  /// `dir` is written to and read; `also` are read too (merge: the shards'
  /// caches).
  explicit RunCache(std::filesystem::path dir,
                    std::vector<std::filesystem::path> also = {})
      : dir_(std::move(dir)), also_(std::move(also)) {}

  /// The folder of a complete entry for `hash` in any of the caches (one
  /// whose entry.json ReadCacheEntry refuses is not one).
  std::optional<std::filesystem::path> Find(const std::string& hash) const;

  /// A run's entry to write while it runs (PendingEntry).
  /// @throws std::runtime_error if its folder or files cannot be made.
  std::unique_ptr<class PendingEntry> Begin(const std::string& hash,
                                            const RunConfig& config) const;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> also_;
};

/// A run's entry being written as the run goes (the run's TickSink): its CSV
/// as the study's `log` asks and, when the report reads it (ReportReadsLog),
/// its whole log, into a hidden folder of the cache that Commit completes
/// and renames into place (replacing an older entry of the same hash). A
/// pending entry destroyed uncommitted removes its folder.
/// @throws std::runtime_error if a write fails.
class PendingEntry : public TickSink {
 public:
  PendingEntry(std::filesystem::path dir, std::string hash,
               const RunConfig& config);
  ~PendingEntry() override;
  void Add(const TickRecord& record) override;
  void Discard() override;
  /// Writes entry.json from the finished run's outcome and puts the folder
  /// in place; returns it.
  std::filesystem::path Commit(const RunOutcome& outcome);

 private:
  std::filesystem::path dir_, tmp_;
  std::string hash_;
  const RunConfig& config_;
  std::optional<RunCsvWriter> csv_;
  std::optional<RunLogFileWriter> log_;
  bool committed_{false};
};

/// entry.json of an entry's folder, checked to be that folder's (its hash
/// the folder's name, its CSV run.csv, run.csv.gz or none).
/// @throws std::runtime_error if unreadable or not such an entry.
nlohmann::json ReadCacheEntry(const std::filesystem::path& entry_dir);

/// Whether a file of an entry's folder is one Store writes (a regular file,
/// not a link, of one of its names): the only files copied from a cache.
bool IsCacheFile(const std::filesystem::directory_entry& file);

/// The run as the report needs it: status, message, reasons, solver,
/// metrics, limit events, wall time and the whole log. @throws std::runtime_error on a damaged entry.
RunOutcome ReadCachedOutcome(const std::filesystem::path& entry_dir);

/// A hard link to `from` at `to`, or a copy where a link cannot be made
/// (another file system). @throws std::filesystem::filesystem_error.
void LinkOrCopy(const std::filesystem::path& from,
                const std::filesystem::path& to);

}  // namespace mfstudy::study
