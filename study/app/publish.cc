#include "study/app/publish.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;

// Removes hidden siblings `.<name>.<kind>.<pid>` of `target` whose process is
// gone (a killed run's staging folder, an older version's `.old` folder).
void RemoveStaleSiblings(const fs::path& target, const std::string& kind) {
  const std::string prefix =
      "." + target.filename().string() + "." + kind + ".";
  for (const auto& entry : fs::directory_iterator(target.parent_path())) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.size() > 9 ||
        pid.find_first_not_of("0123456789") != std::string::npos)
      continue;
    // Best effort: a reused pid keeps its folder for a later run to remove.
    if (kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) {
      std::error_code ec;
      fs::remove_all(entry.path(), ec);
    }
  }
}

}  // namespace

fs::path ResolveOutputPath(const fs::path& out) {
  fs::path p = fs::absolute(out).lexically_normal();
  while (p.filename().empty() && p != p.root_path()) p = p.parent_path();
  return p;
}

void CheckOutputTarget(const fs::path& target) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw std::invalid_argument(
        target.string() +
        ": --out names something that is not a folder; it is left as it is");
  // The marker must be a file of the folder's own: a link named like it
  // proves nothing.
  if (fs::is_regular_file(fs::symlink_status(target / kOutputMarker, ec)) ||
      fs::is_empty(target))
    return;
  throw std::invalid_argument(
      target.string() +
      ": --out names a folder that is not an mfstudy output (no " +
      kOutputMarker + "); it is left as it is: name another folder");
}

namespace {

[[noreturn]] void FailWrite(const fs::path& file) {
  throw std::runtime_error(file.string() + ": cannot write (" +
                           std::strerror(errno) + ")");
}

// A new file, or an existing regular one, of `dir`, opened without following
// a link (a link planted under the output's name must not be written
// through).
int OpenInOutput(const fs::path& file, int flags) {
  const int fd = open(file.c_str(), flags | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0 && errno == ELOOP)
    throw std::invalid_argument(
        file.string() +
        ": is a symbolic link (mfstudy writes a file of its own there); "
        "remove it, or name another --out");
  if (fd < 0) FailWrite(file);
  return fd;
}

void WriteMarker(const fs::path& dir) {
  const fs::path file = dir / kOutputMarker;
  const int fd = OpenInOutput(file, O_WRONLY | O_CREAT | O_TRUNC);
  static const char kText[] = "mfstudy output\n";
  const bool ok = write(fd, kText, sizeof kText - 1) ==
                  static_cast<ssize_t>(sizeof kText - 1);
  if (close(fd) != 0 || !ok) FailWrite(file);
}

}  // namespace

void MarkOutputFolder(const fs::path& target) {
  fs::create_directories(target);
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(target / kOutputMarker, ec)))
    WriteMarker(target);
}

OutputLock::OutputLock(const fs::path& target) {
  const fs::path file = target / kLockFile;
  // The file locked must still be the one at `file` once the lock is held:
  // a writer that published meanwhile left it in a folder now gone.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = OpenInOutput(file, O_RDWR | O_CREAT);
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      char pid[32] = "";
      const ssize_t got = pread(fd, pid, sizeof pid - 1, 0);
      close(fd);
      if (error != EWOULDBLOCK) FailWrite(file);
      const std::string holder =
          got > 0 ? std::string(pid, static_cast<size_t>(got)) : "";
      throw std::invalid_argument(
          target.string() + " is being written by process " +
          (holder.empty() ? std::string("(unknown)") : holder) +
          ": wait for it to finish, or name another --out");
    }
    struct stat locked {}, named {};
    if (fstat(fd, &locked) == 0 && lstat(file.c_str(), &named) == 0 &&
        locked.st_ino == named.st_ino && locked.st_dev == named.st_dev) {
      const std::string pid = std::to_string(getpid());
      if (ftruncate(fd, 0) != 0 ||
          pwrite(fd, pid.data(), pid.size(), 0) !=
              static_cast<ssize_t>(pid.size())) {
        close(fd);
        FailWrite(file);
      }
      fd_ = fd;
      return;
    }
    close(fd);
  }
  throw std::runtime_error(file.string() + ": cannot be locked");
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) close(fd_);
}

fs::path MakeStagingDirectory(const fs::path& target) {
  fs::create_directories(target.parent_path());
  RemoveStaleSiblings(target, "tmp");
  RemoveStaleSiblings(target, "old");
  const fs::path tmp =
      target.parent_path() /
      ("." + target.filename().string() + ".tmp." + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  return tmp;
}

void PublishDirectory(const fs::path& staged, const fs::path& target) {
  CheckOutputTarget(target);
  WriteMarker(staged);
  if (!fs::exists(target)) {
    fs::rename(staged, target);
    return;
  }
  // One atomic step: the new output takes the old one's place, the old one
  // lands at the staging path, which is removed next (or, if this process is
  // killed first, by the next run as a stale staging folder).
  if (renameat2(AT_FDCWD, staged.c_str(), AT_FDCWD, target.c_str(),
                RENAME_EXCHANGE) != 0) {
    throw std::system_error(
        errno, std::generic_category(),
        "cannot put " + staged.string() + " in place of " + target.string());
  }
  fs::remove_all(staged);
}

namespace {

using nlohmann::json;

[[noreturn]] void Fail(const fs::path& file, const std::string& rule) {
  throw std::invalid_argument(file.string() + ": " + rule);
}

}  // namespace

json ReadOutputResults(const fs::path& dir) {
  const fs::path file = dir / "results.json";
  std::ifstream in(file);
  if (!in) Fail(file, "cannot open (is this an mfstudy output folder?)");
  json j;
  // Deeper documents are no results.json, and freeing one recurses into it.
  constexpr int kMaxDepth = 32;
  const json::parser_callback_t bounded = [&](int depth, json::parse_event_t,
                                              json&) {
    if (depth > kMaxDepth)
      Fail(file, "JSON nested deeper than " + std::to_string(kMaxDepth) +
                     " levels: not a study's results");
    return true;
  };
  try {
    j = json::parse(in, bounded);
  } catch (const json::exception& e) {
    Fail(file, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("cases") || !j["cases"].is_object())
    Fail(file, "has no \"cases\" object: not a study's results");
  for (const auto& c : j["cases"].items())
    if (!c.value().is_object() || !c.value().contains("runs") ||
        !c.value()["runs"].is_object())
      Fail(file, "case \"" + c.key() + "\" has no \"runs\" object");
  return j;
}

}  // namespace mfstudy::study
