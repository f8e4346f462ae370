#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "study/app/file_digest.h"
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

/// Why an entry of a run cache was not used: its folder and what failed.
struct CacheRejection {
  std::filesystem::path dir;
  std::string reason;
  /// In the cache the output writes (else in one it only reads: a shard's).
  bool own{true};
};

/// A run's entry looked up in the caches: the first that passed
/// VerifyCacheEntry, and every one of its hash that did not.
struct CacheLookup {
  std::optional<std::filesystem::path> found;
  std::vector<CacheRejection> rejected;
};

/// Finished runs kept by hash, one folder each, <cache>/<hash>/:
///   entry.json       the run's results entry (status, reasons, metrics, …),
///                    the size and SHA-256 of each other file of the folder,
///                    and the SHA-256 of its own content;
///   log.msgpack.gz   its whole log (RunLogFileWriter), which the report draws
///                    (only for the runs the report reads: ReportReadsLog);
///   run.csv[.gz]     its CSV as the study's `log` asks (none for csv false).
/// A folder appears complete or not at all (assembled under another name,
/// then renamed), so a study killed at any point leaves only whole entries.
/// What is read back is checked before it is used (VerifyCacheEntry): an
/// entry damaged, edited or linked elsewhere is no entry.
class RunCache {
 public:
  /// `dir` is written to and read; `also` are read too (merge: the shards'
  /// caches).
  explicit RunCache(std::filesystem::path dir,
                    std::vector<std::filesystem::path> also = {})
      : dir_(std::move(dir)), also_(std::move(also)) {}

  /// Every cache this one reads must be a plain folder (or absent): a link
  /// would have the output write, or read, elsewhere.
  /// @throws std::invalid_argument naming the folder otherwise.
  void CheckFolders() const;

  /// Removes the folders of entries that were being written when their
  /// process was killed (hidden `.<hash>.tmp.<pid>` folders). Only while the
  /// output is locked (OutputLock): no other writer's folder is then there.
  void RemoveUnfinished() const;

  /// The folder of a verified entry for `hash` in the caches, own first, and
  /// the entries of that hash that failed verification.
  CacheLookup Find(const std::string& hash) const;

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
  /// Writes entry.json from the finished run's outcome and the digests of
  /// the files written and puts the folder in place; returns it.
  std::filesystem::path Commit(const RunOutcome& outcome);

 private:
  std::filesystem::path dir_, tmp_;
  std::string hash_;
  const RunConfig& config_;
  std::optional<RunCsvWriter> csv_;
  std::optional<RunLogFileWriter> log_;
  bool committed_{false};
};

/// entry.json of an entry's folder, checked to be that folder's and intact:
/// its hash the folder's name, its CSV run.csv, run.csv.gz or none, each file
/// it names one of the entry's, and its content the one its SHA-256 records.
/// The other files are not read (VerifyCacheEntry reads them).
/// @throws std::runtime_error saying what is wrong.
nlohmann::json ReadCacheEntry(const std::filesystem::path& entry_dir);

/// ReadCacheEntry, and every file entry.json records is a regular file (not
/// a link) of the recorded size and SHA-256.
/// @throws std::runtime_error naming the first file that is not.
nlohmann::json VerifyCacheEntry(const std::filesystem::path& entry_dir);

/// The size and SHA-256 that an entry records for its file `name`.
/// @throws std::runtime_error if it records none.
FileDigest RecordedDigest(const nlohmann::json& entry, const std::string& name);

/// The files of an entry (entry.json first, then those it records): the only
/// files copied or linked from a cache.
std::vector<std::string> EntryFiles(const nlohmann::json& entry);

/// The run as the report needs it: status, message, reasons, solver,
/// metrics, limit events, wall time and the whole log. @throws std::runtime_error on a damaged entry.
RunOutcome ReadCachedOutcome(const std::filesystem::path& entry_dir);

/// A file of a verified entry (VerifyCacheEntry) put at `to`: a hard link
/// where one can be made (the entry's files are read-only, and verified
/// again before every later use, so an edit made through the link is found
/// and the run simulated again), else a copy checked against `expected` as
/// it is written (CopyVerified).
/// @throws std::runtime_error if neither can be made.
void LinkOrCopy(const std::filesystem::path& from,
                const std::filesystem::path& to, const FileDigest& expected);

}  // namespace mfstudy::study
