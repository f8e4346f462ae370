#include "study/app/publish.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <string>

namespace mfstudy::study {

namespace fs = std::filesystem;

fs::path MakeStagingDirectory(const fs::path& target) {
  fs::create_directories(target.parent_path());
  // Staging folders of killed runs are removed when their process is gone
  // (best effort: a reused pid keeps one for a later run to remove).
  const std::string prefix = "." + target.filename().string() + ".tmp.";
  for (const auto& entry : fs::directory_iterator(target.parent_path())) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos)
      continue;
    if (kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) {
      std::error_code ec;
      fs::remove_all(entry.path(), ec);
    }
  }
  const fs::path tmp =
      target.parent_path() /
      ("." + target.filename().string() + ".tmp." + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  return tmp;
}

void PublishDirectory(const fs::path& staged, const fs::path& target) {
  if (fs::exists(target)) {
    const fs::path old =
        target.parent_path() /
        ("." + target.filename().string() + ".old." + std::to_string(getpid()));
    fs::rename(target, old);
    fs::rename(staged, target);
    fs::remove_all(old);
  } else {
    fs::rename(staged, target);
  }
}

}  // namespace mfstudy::study
