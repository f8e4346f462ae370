#include "study/publish.h"

#include <unistd.h>

#include <string>

namespace mfstudy::study {

namespace fs = std::filesystem;

fs::path MakeStagingDirectory(const fs::path& target) {
  fs::create_directories(target.parent_path());
  const fs::path tmp = target.parent_path() /
                       ("." + target.filename().string() + ".tmp." + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  return tmp;
}

void PublishDirectory(const fs::path& staged, const fs::path& target) {
  if (fs::exists(target)) {
    const fs::path old = target.parent_path() /
                         ("." + target.filename().string() + ".old." + std::to_string(getpid()));
    fs::rename(target, old);
    fs::rename(staged, target);
    fs::remove_all(old);
  } else {
    fs::rename(staged, target);
  }
}

}  // namespace mfstudy::study
