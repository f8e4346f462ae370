// libFuzzer target: the study reader on arbitrary bytes. Any outcome but a
// study or a ConfigError (a crash, a hang, another exception, a sanitizer
// report) is a finding. Relative paths resolve against data/studies/, so the
// corpus reaches the robots and meshes shipped there.
#include <cstdint>
#include <string>

#include "study/config/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mfstudy::study::ParseStudy(
        text, std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/fuzz.json");
  } catch (const mfstudy::study::ConfigError&) {
  }
  return 0;
}
