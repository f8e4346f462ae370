#include "study/app/run_cache.h"

#include <openssl/evp.h>
#include <unistd.h>

#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>
#include <system_error>

#include "study/case_report/sweep_report.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// SHA-256 (OpenSSL's EVP interface), fed piece by piece.
class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw std::runtime_error("SHA-256: OpenSSL cannot start a digest");
  }
  void Add(const void* data, size_t size) {
    if (EVP_DigestUpdate(ctx_.get(), data, size) != 1)
      throw std::runtime_error("SHA-256: OpenSSL digest failed");
  }
  // Each piece with its length first, so ("ab","c") and ("a","bc") differ.
  void AddPiece(const std::string& s) {
    const std::string size = std::to_string(s.size()) + ":";
    Add(size.data(), size.size());
    Add(s.data(), s.size());
  }
  std::string Hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int size = 0;
    if (EVP_DigestFinal_ex(ctx_.get(), md, &size) != 1)
      throw std::runtime_error("SHA-256: OpenSSL digest failed");
    static const char kHex[] = "0123456789abcdef";
    std::string hex;
    for (unsigned int i = 0; i < size; ++i) {
      hex += kHex[md[i] >> 4];
      hex += kHex[md[i] & 15];
    }
    return hex;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx_;
};

std::string DigestFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read (to hash the run)");
  Sha256 sha;
  std::vector<char> buffer(1 << 16);
  while (in.read(buffer.data(), buffer.size()) || in.gcount() > 0)
    sha.Add(buffer.data(), static_cast<size_t>(in.gcount()));
  if (in.bad()) throw std::runtime_error(path + ": read failed");
  return sha.Hex();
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
      it = file_digests_.emplace(path, DigestFile(path)).first;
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

std::optional<fs::path> RunCache::Find(const std::string& hash) const {
  std::vector<fs::path> dirs = {dir_};
  dirs.insert(dirs.end(), also_.begin(), also_.end());
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (!fs::is_regular_file(d / hash / "entry.json", ec)) continue;
    try {
      ReadCacheEntry(d / hash);  // a damaged entry is no entry: rerun it
      return d / hash;
    } catch (const std::runtime_error&) {
    }
  }
  return std::nullopt;
}

std::unique_ptr<PendingEntry> RunCache::Begin(const std::string& hash,
                                              const RunConfig& cfg) const {
  return std::make_unique<PendingEntry>(dir_, hash, cfg);
}

PendingEntry::PendingEntry(fs::path dir, std::string hash, const RunConfig& cfg)
    : dir_(std::move(dir)), hash_(std::move(hash)), config_(cfg) {
  fs::create_directories(dir_);
  // Unique per process and run: two runs never share a hash in one study.
  tmp_ = dir_ / ("." + hash_ + ".tmp." + std::to_string(getpid()));
  fs::remove_all(tmp_);
  fs::create_directories(tmp_);
  if (cfg.log.csv)
    csv_.emplace((tmp_ / (cfg.log.gzip ? "run.csv.gz" : "run.csv")).string(),
                 cfg.robot_model().num_dofs(),
                 CsvOptions{cfg.log.every_ticks, cfg.log.gzip});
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

fs::path PendingEntry::Commit(const RunOutcome& out) {
  json csv;
  if (csv_) {
    csv_->Close();
    csv = config_.log.gzip ? "run.csv.gz" : "run.csv";
  }
  if (log_) log_->Close();
  const json entry = {{"hash", hash_},
                      {"case", config_.case_name},
                      {"run", config_.run_name},
                      {"status", ToString(out.status)},
                      {"message", out.message},
                      {"reasons", out.reasons},
                      {"metrics", out.metrics},
                      {"solver", out.solver},
                      {"limit_events", out.limit_events},
                      {"wall_s", out.wall_s},
                      {"csv", csv},
                      {"log", log_.has_value()}};
  WriteJsonFile(entry, tmp_ / "entry.json");
  const fs::path final_dir = dir_ / hash_;
  fs::remove_all(final_dir);  // --force: the older entry of the same hash
  fs::rename(tmp_, final_dir);
  committed_ = true;
  return final_dir;
}

json ReadCacheEntry(const fs::path& entry_dir) {
  const fs::path file = entry_dir / "entry.json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  json entry;
  try {
    // An entry is flat but for its metrics: deeper is no entry.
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
  return entry;
}

bool IsCacheFile(const fs::directory_entry& file) {
  static const std::set<std::string> kNames = {"entry.json", "log.msgpack.gz",
                                               "run.csv", "run.csv.gz"};
  std::error_code ec;
  return file.is_regular_file(ec) && !file.is_symlink(ec) &&
         kNames.count(file.path().filename().string()) > 0;
}

RunOutcome ReadCachedOutcome(const fs::path& entry_dir) {
  const json entry = ReadCacheEntry(entry_dir);
  RunOutcome out;
  try {
    const std::optional<RunStatus> status =
        ParseRunStatus(entry.at("status").get<std::string>());
    if (!status) throw std::runtime_error("unknown status");
    out.status = *status;
    out.message = entry.at("message").get<std::string>();
    out.reasons = entry.at("reasons").get<std::vector<std::string>>();
    out.solver = entry.at("solver");
    out.metrics = entry.at("metrics");
    out.limit_events = entry.at("limit_events");
    out.wall_s =
        entry.at("wall_s").is_number() ? entry.at("wall_s").get<double>() : 0.0;
  } catch (const std::exception& e) {
    throw std::runtime_error((entry_dir / "entry.json").string() +
                             ": damaged (" + e.what() + ")");
  }
  if (entry.value("log", true))
    out.log = ReadRunLogFile((entry_dir / "log.msgpack.gz").string());
  return out;
}

void LinkOrCopy(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_hard_link(from, to, ec);
  if (ec) fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

}  // namespace mfstudy::study
