#pragma once

// Helpers shared by the test suites.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mfstudy::testing {

/// A folder for one test's files under the system's temporary folder, named
/// by `name` and this process's id: two test runs on one machine (a CI job
/// beside a developer's ctest) never share, nor delete, each other's files.
inline std::filesystem::path UniqueTempDir(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         (name + "_" + std::to_string(::getpid()));
}

/// Checks the block of the repository's `doc` (a path from its root, e.g.
/// "docs/engines.md") between `<!-- results: NAME -->` and
/// `<!-- end results -->` against `expected`, the table the runs give; the
/// failure prints the block to paste.
inline void ExpectDocumentedTable(const std::string& doc,
                                  const std::string& name,
                                  const std::string& expected) {
  std::ifstream in(std::string(MFSTUDY_SOURCE_DIR) + "/" + doc);
  std::stringstream text;
  text << in.rdbuf();
  const std::string docs = text.str();
  const std::string begin = "<!-- results: " + name + " -->\n";
  const std::string block = begin + expected + "<!-- end results -->";
  const size_t a = docs.find(begin);
  const size_t b = docs.find("<!-- end results -->", a);
  if (a == std::string::npos || b == std::string::npos) {
    ADD_FAILURE() << doc << " lacks\n" << block;
    return;
  }
  EXPECT_EQ(docs.substr(a + begin.size(), b - a - begin.size()), expected)
      << "the runs give\n"
      << block;
}

/// Whether `f` throws an E whose what() contains every one of `parts`; the
/// failure message says what was thrown instead.
template <typename E>
::testing::AssertionResult ThrowsContaining(
    const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
  } catch (const E& e) {
    const std::string what = e.what();
    for (const std::string& p : parts)
      if (what.find(p) == std::string::npos)
        return ::testing::AssertionFailure()
               << "the message \"" << what << "\" lacks \"" << p << "\"";
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure()
           << "threw another type of exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "threw nothing";
}

/// The run `run_name` of case `case_name` of a loaded study (a StudyConfig),
/// found by name, not by its place in the file.
template <typename Study>
const auto& FindRun(const Study& study, const std::string& case_name,
                    const std::string& run_name) {
  for (const auto& r : study.runs)
    if (r.case_name == case_name && r.run_name == run_name) return r;
  throw std::logic_error("no run " + case_name + "/" + run_name);
}

/// The first run of case `case_name`.
template <typename Study>
const auto& FindCase(const Study& study, const std::string& case_name) {
  for (const auto& r : study.runs)
    if (r.case_name == case_name) return r;
  throw std::logic_error("no case " + case_name);
}

}  // namespace mfstudy::testing
