#include "study/app/run_cache.h"

#include <unistd.h>

#include <fstream>
#include <memory>
#include <stdexcept>
#include <system_error>

#include "study/case_report/sweep_report.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// An input file the study names (a URDF, a mesh): a link to it is the
// user's to make, so it is followed to the file it names.
std::string DigestInputFile(const std::string& path) {
  std::error_code ec;
  const fs::path file = fs::canonical(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot read (to hash the run)");
  return CalcFileDigest(file).sha256;
}

void WriteJsonFile(const json& j, const fs::path& path) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace

std::string RunHasher::CalcRunHash(const RunConfig& run) {
  Sha256 sha;
  sha.AddPiece("mfstudy run");
  sha.AddPiece(version_);
  sha.AddPiece(run.resolved.dump());
  std::vector<std::string> inputs = {run.robot.urdf_path};
  if (run.surface.type == SurfaceType::kMesh)
    inputs.push_back(run.surface.mesh_path);
  for (const std::string& path : inputs) {
    auto it = file_digests_.find(path);
    if (it == file_digests_.end())
      it = file_digests_.emplace(path, DigestInputFile(path)).first;
    sha.AddPiece(it->second);
  }
  return sha.Hex();
}

std::string RunHasher::CalcStudyHash(const StudyConfig& study) {
  Sha256 sha;
  sha.AddPiece("mfstudy study");
  sha.AddPiece(study.name);
  for (const RunConfig& run : study.runs) sha.AddPiece(CalcRunHash(run));
  return sha.Hex();
}

void RunCache::CheckFolders() const {
  std::vector<fs::path> dirs = {dir_};
  dirs.insert(dirs.end(), also_.begin(), also_.end());
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (fs::exists(fs::symlink_status(d, ec)) && !IsPlainFolder(d))
      throw std::invalid_argument(
          d.string() +
          ": the run cache is a symbolic link or not a folder (mfstudy "
          "makes it a plain folder); remove it, or name another --out");
  }
}

void RunCache::RemoveUnfinished() const {
  if (!IsPlainFolder(dir_)) return;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' &&
        name.find(".tmp.") != std::string::npos) {
      std::error_code ec;
      fs::remove_all(e.path(), ec);  // a link goes, not what it names
    }
  }
}

CacheLookup RunCache::Find(const std::string& hash) const {
  CacheLookup lookup;
  std::vector<fs::path> dirs = {dir_};
  dirs.insert(dirs.end(), also_.begin(), also_.end());
  for (size_t i = 0; i < dirs.size(); ++i) {
    const fs::path entry = dirs[i] / hash;
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(entry, ec))) continue;
    try {
      if (!IsPlainFolder(entry))
        throw std::runtime_error(entry.string() +
                                 ": is a symbolic link or not a folder");
      VerifyCacheEntry(entry);
      lookup.found = entry;
      return lookup;
    } catch (const std::runtime_error& e) {
      lookup.rejected.push_back({entry, e.what(), i == 0});
    }
  }
  return lookup;
}

std::unique_ptr<PendingEntry> RunCache::Begin(const std::string& hash,
                                              const RunConfig& cfg) const {
  return std::make_unique<PendingEntry>(dir_, hash, cfg);
}

PendingEntry::PendingEntry(fs::path dir, std::string hash, const RunConfig& cfg)
    : dir_(std::move(dir)), hash_(std::move(hash)), config_(cfg) {
  fs::create_directories(dir_);
  if (!IsPlainFolder(dir_))
    throw std::runtime_error(dir_.string() +
                             ": the run cache is not a plain folder");
  // Unique per process and run: two runs never share a hash in one study.
  tmp_ = dir_ / ("." + hash_ + ".tmp." + std::to_string(getpid()));
  fs::remove_all(tmp_);
  fs::create_directory(tmp_);
  if (cfg.log.csv)
    csv_.emplace((tmp_ / (cfg.log.gzip ? "run.csv.gz" : "run.csv")).string(),
                 cfg.robot_model().num_dofs(),
                 cfg.log);
  // The report reads no log of a large sweep's runs (unless one asks):
  // keeping them would be most of the output's size.
  if (ReportReadsLog(cfg))
    log_.emplace((tmp_ / "log.msgpack.gz").string(),
                 cfg.robot_model().num_dofs());
}

PendingEntry::~PendingEntry() {
  if (committed_) return;
  csv_.reset();  // close the files before their folder goes
  log_.reset();
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void PendingEntry::Add(const TickRecord& r) {
  if (csv_) csv_->Add(r);
  if (log_) log_->Add(r);
}

void PendingEntry::Discard() {
  if (csv_) csv_->Discard();
  if (log_) log_->Discard();
}

namespace {

constexpr const char* kEntryFile = "entry.json";
constexpr const char* kLogFile = "log.msgpack.gz";
constexpr const char* kEntryDigestKey = "entry_sha256";

// The SHA-256 an entry records of itself: of its JSON text without that key.
std::string CalcEntryDigest(json entry) {
  entry.erase(kEntryDigestKey);
  return CalcSha256(entry.dump());
}

json ToJson(const FileDigest& d) {
  return {{"size_bytes", d.size_bytes}, {"sha256", d.sha256}};
}

}  // namespace

fs::path PendingEntry::Commit(const RunOutcome& out) {
  json csv;
  json files = json::object();
  if (csv_) {
    csv_->Close();
    csv = config_.log.gzip ? "run.csv.gz" : "run.csv";
    files[csv.get<std::string>()] =
        ToJson(CalcFileDigest(tmp_ / csv.get<std::string>()));
  }
  if (log_) {
    log_->Close();
    files[kLogFile] = ToJson(CalcFileDigest(tmp_ / kLogFile));
  }
  json entry = ToJson(static_cast<const RunResult&>(out));
  entry.update({{"hash", hash_},
                {"case", config_.case_name},
                {"run", config_.run_name},
                {"wall_s", out.wall_s},
                {"csv", csv},
                {"log", log_.has_value()},
                {"files", files}});
  // Parsed back, as a reader will see it (a NaN metric is written as null).
  entry = json::parse(entry.dump());
  entry[kEntryDigestKey] = CalcEntryDigest(entry);
  WriteJsonFile(entry, tmp_ / kEntryFile);
  // Read-only: the published CSV is a link to the entry's, and an editor
  // should say so before it changes the cache's copy.
  for (const std::string& name : EntryFiles(entry))
    fs::permissions(tmp_ / name,
                    fs::perms::owner_read | fs::perms::group_read |
                        fs::perms::others_read);
  const fs::path final_dir = dir_ / hash_;
  fs::remove_all(final_dir);  // --force, or a rejected entry of this hash
  fs::rename(tmp_, final_dir);
  committed_ = true;
  return final_dir;
}

json ReadCacheEntry(const fs::path& entry_dir) {
  const fs::path file = entry_dir / kEntryFile;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec)))
    throw std::runtime_error(file.string() + ": not a file (or a link)");
  // An entry is flat but for its metrics and its files: a larger or deeper
  // one is no entry.
  constexpr std::uint64_t kMaxEntryBytes = 64 << 20;
  if (fs::file_size(file, ec) > kMaxEntryBytes || ec)
    throw std::runtime_error(file.string() + ": larger than any entry");
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  json entry;
  try {
    constexpr int kMaxDepth = 16;
    entry = json::parse(in, [&](int depth, json::parse_event_t, json&) {
      if (depth > kMaxDepth)
        throw std::runtime_error(file.string() + ": nested too deep");
      return true;
    });
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": damaged (" + e.what() + ")");
  }
  // A cache read from another output (merge) is checked like any input: the
  // entry is the folder's, and its CSV one of the two names Store writes.
  const json csv = entry.is_object() ? entry.value("csv", json()) : json();
  if (!entry.is_object() ||
      entry.value("hash", "") != entry_dir.filename().string() ||
      !(csv.is_null() || csv == "run.csv" || csv == "run.csv.gz"))
    throw std::runtime_error(file.string() +
                             ": not an entry of this run cache");
  const json recorded = entry.value(kEntryDigestKey, json());
  if (!recorded.is_string() || recorded != CalcEntryDigest(entry))
    throw std::runtime_error(
        file.string() +
        ": its content is not the one its entry_sha256 records (edited or "
        "damaged)");
  const json files = entry.value("files", json());
  if (!files.is_object())
    throw std::runtime_error(file.string() + ": records no files");
  for (const auto& f : files.items())
    if ((f.key() != kLogFile && f.key() != "run.csv" &&
         f.key() != "run.csv.gz") ||
        !f.value().is_object() ||
        !f.value().value("size_bytes", json()).is_number_unsigned() ||
        !f.value().value("sha256", json()).is_string())
      throw std::runtime_error(file.string() + ": files." + f.key() +
                               " is not a file of an entry");
  if ((csv.is_string() && !files.contains(csv.get<std::string>())) ||
      (entry.value("log", false) == true && !files.contains(kLogFile)))
    throw std::runtime_error(file.string() +
                             ": names a file it records no digest of");
  // What the report reads of every run, whether or not it reads its log.
  const json status = entry.value("status", json());
  const json reasons = entry.value("reasons", json());
  size_t kinds = 0;
  try {
    kinds = ReasonKindsFromJson(entry.value("reason_kinds", json())).size();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  if (!status.is_string() || !ParseRunStatus(status.get<std::string>()) ||
      !reasons.is_array() || kinds != reasons.size())
    throw std::runtime_error(file.string() +
                             ": its status or reasons are not a run's");
  return entry;
}

FileDigest RecordedDigest(const json& entry, const std::string& name) {
  const json& files = entry.at("files");
  if (!files.contains(name))
    throw std::runtime_error("the cache entry records no file " + name);
  return {files[name]["size_bytes"].get<std::uint64_t>(),
          files[name]["sha256"].get<std::string>()};
}

json VerifyCacheEntry(const fs::path& entry_dir) {
  json entry = ReadCacheEntry(entry_dir);
  for (const auto& f : entry["files"].items()) {
    const fs::path path = entry_dir / f.key();
    const FileDigest recorded = RecordedDigest(entry, f.key());
    const FileDigest got = CalcFileDigest(path);
    if (got.size_bytes != recorded.size_bytes)
      throw std::runtime_error(path.string() + ": " +
                               std::to_string(got.size_bytes) +
                               " bytes, not the " +
                               std::to_string(recorded.size_bytes) +
                               " its entry records");
    if (got.sha256 != recorded.sha256)
      throw std::runtime_error(path.string() +
                               ": its SHA-256 is not the one its entry "
                               "records (edited or damaged)");
  }
  return entry;
}

std::vector<std::string> EntryFiles(const json& entry) {
  std::vector<std::string> names = {kEntryFile};
  for (const auto& f : entry.at("files").items()) names.push_back(f.key());
  return names;
}

RunOutcome ReadCachedOutcome(const fs::path& entry_dir) {
  const json entry = ReadCacheEntry(entry_dir);
  RunOutcome out;
  try {
    static_cast<RunResult&>(out) = RunResultFromJson(entry);
    out.wall_s =
        entry.at("wall_s").is_number() ? entry.at("wall_s").get<double>() : 0.0;
  } catch (const std::exception& e) {
    throw std::runtime_error((entry_dir / kEntryFile).string() +
                             ": damaged (" + e.what() + ")");
  }
  if (entry.value("log", true))
    out.log = ReadRunLogFile((entry_dir / kLogFile).string());
  return out;
}

void LinkOrCopy(const fs::path& from, const fs::path& to,
                const FileDigest& expected) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (ec) CopyVerified(from, to, expected);
}

}  // namespace mfstudy::study
