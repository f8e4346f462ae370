// libFuzzer target: the run cache's entry reader (VerifyCacheEntry, then the
// outcome the report reads) on an arbitrary entry.json, as a shard someone
// sent would hold it. Each input is tried twice: as it is, and, where it is
// a JSON object, sealed with the SHA-256 of its own content (a forger's
// entry), so the checks behind that digest are reached too. Any outcome but
// an entry or std::runtime_error is a finding.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "study/app/file_digest.h"
#include "study/app/run_cache.h"

namespace {

namespace fs = std::filesystem;

void Read(const fs::path& entry, const std::string& text) {
  std::ofstream(entry / "entry.json", std::ios::binary | std::ios::trunc)
      << text;
  try {
    mfstudy::study::VerifyCacheEntry(entry);
    mfstudy::study::ReadCachedOutcome(entry);
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The folder's name is the hash the corpus's entries carry.
  static const fs::path entry =
      fs::path("/tmp/mfstudy_cache_fuzz." + std::to_string(getpid())) /
      "4b9ad7054bbd6690b04c5e8ae3d47751e338db4a77819cc7d26b495fd2847e7b";
  static const bool made = fs::create_directories(entry) || true;
  (void)made;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Read(entry, text);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object()) return 0;
  j.erase("entry_sha256");
  j["entry_sha256"] = mfstudy::study::CalcSha256(j.dump());
  Read(entry, j.dump());
  return 0;
}
