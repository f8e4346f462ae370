// libFuzzer target: identify's CSV reader and, when it accepts a log, the fit
// of the linear law. Any outcome but a log, a fit or std::invalid_argument is
// a finding.
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "study/identify/identify.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const mfstudy::study::ContactLog log =
        mfstudy::study::ParseContactLog(in, "fuzz.csv");
    if (log.force_N.size() <= 200)  // keeps each input fast
      mfstudy::study::FitContactLaw(log, mfstudy::model::ContactLaw::kLinear,
                                    mfstudy::study::IdentifyOptions{});
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
