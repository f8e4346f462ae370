#pragma once

#include <exception>

namespace mfstudy::study {

/// The exit codes of every subcommand (docs/outputs.md):
///   0  everything asked for was done;
///   1  a run failed (the others are published), or the file system did;
///   2  bad input: a study file, a log, a mesh or the command line.
/// Bad input is std::invalid_argument (ConfigError for study files).
int ExitCodeFor(const std::exception& error);

/// The CLI (`mfstudy run|identify|make-mesh ...`); the program's only catch
/// site.
int Main(int argc, char** argv);

}  // namespace mfstudy::study
