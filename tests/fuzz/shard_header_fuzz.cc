// libFuzzer target: merge's reader of a shard's results.json (the output's
// results and the header every shard must agree on), on arbitrary file
// contents. Any outcome but a header or std::invalid_argument is a finding.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "study/app/merge_command.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir =
      "/tmp/mfstudy_shard_fuzz." + std::to_string(getpid());
  static const bool made = std::filesystem::create_directories(dir) || true;
  (void)made;
  std::ofstream(dir / "results.json", std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), size);
  try {
    mfstudy::study::ReadShardHeader(dir);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
