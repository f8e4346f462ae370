#include "study/app/version.h"

#include "mfstudy_version.h"

namespace mfstudy::study {

std::string VersionString() {
  return std::string("mfstudy ") + MFSTUDY_VERSION + " (commit " +
         MFSTUDY_COMMIT + ")";
}

}  // namespace mfstudy::study
