#pragma once

#include <string>

namespace mfstudy::study {

/// "mfstudy 0.1.0 (commit 1a2b3c4d5e6f)": the program's version and the git
/// commit it was built from ("-dirty" with uncommitted changes, "unknown"
/// outside a git checkout).
std::string VersionString();

}  // namespace mfstudy::study
