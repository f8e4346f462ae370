#pragma once

#include <filesystem>

namespace mfstudy::study {

/// A fresh hidden sibling of `target` (".<name>.tmp.<pid>") to assemble output
/// in.
std::filesystem::path MakeStagingDirectory(const std::filesystem::path& target);

/// Moves `staged` onto `target`; a previous `target` is removed only once the
/// new one is in place, so readers see either the old output or the new one.
void PublishDirectory(const std::filesystem::path& staged,
                      const std::filesystem::path& target);

}  // namespace mfstudy::study
