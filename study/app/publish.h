#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

namespace mfstudy::study {

/// The file that marks a folder as an mfstudy output: `--out` replaces such a
/// folder (or an empty one, or nothing) and refuses anything else.
inline constexpr const char* kOutputMarker = ".mfstudy-output";

/// The output's run cache, out_dir/.cache (run_cache.h).
inline constexpr const char* kCacheFolder = ".cache";

/// `--out` as given, made absolute, with "." and trailing slashes resolved
/// ("out/" and "out" name the same folder).
std::filesystem::path ResolveOutputPath(const std::filesystem::path& out);

/// Checks, before any work, that `target` may be published to: absent, an
/// empty folder, or an earlier mfstudy output (it has kOutputMarker).
/// @throws std::invalid_argument naming the folder otherwise (exit code 2):
///         nothing of the user's is ever replaced.
void CheckOutputTarget(const std::filesystem::path& target);

/// Makes `target` (checked by CheckOutputTarget) an mfstudy output, creating
/// it if absent, so that a study's run cache can grow in it before the rest
/// is published.
void MarkOutputFolder(const std::filesystem::path& target);

/// The output's lock file, out_dir/.mfstudy-lock: it holds the pid of the
/// process writing the output.
inline constexpr const char* kLockFile = ".mfstudy-lock";

/// One writer per output: an advisory lock (flock) on out_dir's lock file,
/// held from before the first write into out_dir until the object goes
/// (after publishing). `target` must exist (MarkOutputFolder).
class OutputLock {
 public:
  /// @throws std::invalid_argument "OUT is being written by process N" if
  ///         another process holds it (exit code 2), std::runtime_error if
  ///         the lock file cannot be made.
  explicit OutputLock(const std::filesystem::path& target);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_{-1};
};

/// A fresh hidden sibling of `target` (".<name>.tmp.<pid>") to assemble the
/// output in; staging folders of dead processes are removed first.
std::filesystem::path MakeStagingDirectory(const std::filesystem::path& target);

/// Marks `staged` as an mfstudy output and puts it in place of `target` in one
/// atomic step (renameat2 RENAME_EXCHANGE where `target` exists), then removes
/// the previous output: a reader sees either the old output or the new one.
/// Checks the target again first (CheckOutputTarget).
void PublishDirectory(const std::filesystem::path& staged,
                      const std::filesystem::path& target);

/// DIR/results.json of an output folder, checked to be a study's results
/// (a "cases" object of objects with "runs" objects, nesting bounded).
/// @throws std::invalid_argument naming the file and what is wrong.
nlohmann::json ReadOutputResults(const std::filesystem::path& dir);

}  // namespace mfstudy::study
