#include "study/app/cli.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/contact_law.h"
#include "study/app/compare_command.h"
#include "study/app/identify_command.h"
#include "study/app/merge_command.h"
#include "study/app/study_driver.h"
#include "study/app/version.h"
#include "study/config/config.h"
#include "study/config/config_error.h"
#include "study/identify/identify.h"
#include "study/run/run_status.h"
#include "surfaces/mesh_generators.h"

namespace mfstudy::study {
namespace {

struct RunArgs {
  std::string study_path, out_dir;
  std::vector<std::string> only;
  std::string shard;
  std::string engine;
  int jobs{2};
  bool quiet{false}, force{false};
};

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out_dir;
  int jobs{2};
  bool quiet{false};
};

struct MakeMeshArgs {
  std::string kind, out;
  int cells{60};
};

struct CompareArgs {
  std::string a_dir, b_dir, out_dir{"out/compare"};
};

struct IdentifyArgs {
  std::string log_path, model{"auto"}, out_dir{"out/identify"};
  bool quiet{false};
};

// An option or argument given as "" is a slip (an unset shell variable, say),
// not a request for the default: refused as a usage error.
const CLI::Validator kNonEmpty(
    [](std::string& s) {
      return s.empty() ? std::string("must not be empty") : std::string();
    },
    "", "non-empty");

CLI::App* AddRun(CLI::App& app, RunArgs* a) {
  CLI::App* run =
      app.add_subcommand("run", "Run a study file and publish its results");
  run->add_option("study", a->study_path, "Study file (JSON)")
      ->required()
      ->check(kNonEmpty);
  run->add_option("--out", a->out_dir,
                  "Output folder (default: out/<study name>)")
      ->check(kNonEmpty);
  run->add_option("--jobs,-j", a->jobs, "Runs simulated in parallel")
      ->check(CLI::Range(1, 64));
  run->add_option("--only", a->only,
                  "Run only CASE or CASE/RUN (fnmatch globs; repeatable; "
                  "default: every run)")
      ->allow_extra_args(false)
      ->default_str("")
      ->check(kNonEmpty);
  run->add_option("--shard", a->shard,
                  "Run shard K of N (K/N, K from 1): the runs whose place in "
                  "the study, counted from 0, is K-1 modulo N (default: a "
                  "Slurm array task's share, else every run)")
      ->check(kNonEmpty);
  run->add_option("--engine", a->engine,
                  "Simulate every run on this engine (simbody, mujoco), as "
                  "if the study's plant.engine said so; the output defaults "
                  "to out/<study name>-<engine>")
      ->check(CLI::IsMember({"simbody", "mujoco"}));
  run->add_flag("--force", a->force,
                "Simulate every run again, also those the output's run cache "
                "already holds");
  run->add_flag("--quiet,-q", a->quiet,
                "One plain line per finished run, no status line (the default "
                "when stderr is not a terminal)");
  return run;
}

CLI::App* AddMerge(CLI::App& app, MergeArgs* a) {
  CLI::App* merge = app.add_subcommand(
      "merge", "Combine the outputs of a study's shards into one output");
  merge->add_option("dirs", a->dirs, "The shards' output folders")
      ->required()
      ->check(kNonEmpty);
  merge->add_option("--out", a->out_dir, "Output folder")
      ->required()
      ->check(kNonEmpty);
  merge->add_option("--jobs,-j", a->jobs, "Cases reported in parallel")
      ->check(CLI::Range(1, 64));
  merge->add_flag("--quiet,-q", a->quiet, "No status line");
  return merge;
}

CLI::App* AddMakeMesh(CLI::App& app, MakeMeshArgs* a) {
  CLI::App* make_mesh =
      app.add_subcommand("make-mesh", "Generate a workpiece mesh (OFF)");
  make_mesh->add_option("kind", a->kind, "Mesh to make")
      ->required()
      ->check(CLI::IsMember({"bumpy-plate"}));
  make_mesh->add_option("--cells", a->cells, "Cells per side")
      ->check(CLI::Range(2, 2000));
  make_mesh->add_option("--out", a->out, "Output OFF file")
      ->required()
      ->check(kNonEmpty);
  return make_mesh;
}

CLI::App* AddIdentify(CLI::App& app, IdentifyArgs* a) {
  CLI::App* identify = app.add_subcommand(
      "identify",
      "Fit the contact law (stiffness, offset, damping, exponent) to a logged "
      "contact");
  identify
      ->add_option("log", a->log_path,
                   "CSV with columns depth [m], force [N], optional depth_rate "
                   "[m/s], t [s]")
      ->required()
      ->check(kNonEmpty);
  identify
      ->add_option("--model", a->model,
                   "Contact law (" + model::ContactLawNameList() +
                       "), or auto (lowest BIC)")
      ->check([](const std::string& s) {
        if (s == "auto" || model::ParseContactLaw(s)) return std::string();
        return "must be auto or one of " + model::ContactLawNameList();
      });
  identify
      ->add_option("--out", a->out_dir,
                   "Output folder (identify.json, identify_fit.png)")
      ->check(kNonEmpty);
  identify->add_flag("--quiet,-q", a->quiet, "No progress on stderr");
  return identify;
}

CLI::App* AddCompare(CLI::App& app, CompareArgs* a) {
  CLI::App* compare = app.add_subcommand(
      "compare", "Set two study outputs side by side, runs matched by name");
  compare->add_option("A", a->a_dir, "An output folder (with results.json)")
      ->required()
      ->check(kNonEmpty);
  compare->add_option("B", a->b_dir, "Another output folder")
      ->required()
      ->check(kNonEmpty);
  compare
      ->add_option("--out", a->out_dir,
                   "Output folder (compare.json, index.html)")
      ->check(kNonEmpty);
  return compare;
}

// A whole non-negative decimal number of at most 9 digits, or -1.
int ParseCount(const std::string& s) {
  if (s.empty() || s.size() > 9 ||
      s.find_first_not_of("0123456789") != std::string::npos)
    return -1;
  return std::stoi(s);
}

// The shard to run, {k, n}: --shard K/N, else a Slurm array task's place
// in its array (SLURM_ARRAY_TASK_ID, _MIN, _STEP, _COUNT), else {0, 0}.
std::array<int, 2> FindShard(const std::string& option) {
  if (!option.empty()) {
    const size_t slash = option.find('/');
    const int k =
        slash == std::string::npos ? -1 : ParseCount(option.substr(0, slash));
    const int n =
        slash == std::string::npos ? -1 : ParseCount(option.substr(slash + 1));
    if (k < 1 || n < 1 || k > n)
      throw ConfigError("--shard " + option +
                        ": must be K/N, whole numbers with 1 <= K <= N");
    return {k, n};
  }
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!id) return {0, 0};
  auto var = [](const char* name, const char* fallback) {
    const char* v = std::getenv(name);
    return std::string(v ? v : fallback);
  };
  const int task = ParseCount(id),
            first = ParseCount(var("SLURM_ARRAY_TASK_MIN", "")),
            step = ParseCount(var("SLURM_ARRAY_TASK_STEP", "1")),
            count = ParseCount(var("SLURM_ARRAY_TASK_COUNT", ""));
  if (task < 0 || first < 0 || step < 1 || count < 1 || task < first ||
      (task - first) % step != 0 || (task - first) / step >= count)
    throw ConfigError("SLURM_ARRAY_TASK_ID=" + std::string(id) +
                      " with SLURM_ARRAY_TASK_MIN, _STEP and _COUNT = " +
                      var("SLURM_ARRAY_TASK_MIN", "(unset)") + ", " +
                      var("SLURM_ARRAY_TASK_STEP", "(unset)") + ", " +
                      var("SLURM_ARRAY_TASK_COUNT", "(unset)") +
                      ": not a task of an array (give --shard K/N instead)");
  return {(task - first) / step + 1, count};
}

int DoRun(const RunArgs& a) {
  StudyOverrides overrides;
  overrides.engine = model::ParseEngine(a.engine);  // CLI11 checked the name
  const StudyConfig full = LoadStudy(a.study_path, overrides);
  StudyOptions options;
  options.force = a.force;
  std::string default_out = "out/" + full.name;
  if (overrides.engine) default_out += "-" + a.engine;
  options.out_dir = a.out_dir.empty() ? default_out : a.out_dir;
  options.jobs = a.jobs;
  // A status line only where someone watches it: a terminal, not --quiet.
  options.status_line = !a.quiet && isatty(STDERR_FILENO);
  const nlohmann::json results =
      RunSelection(full, a.only, FindShard(a.shard), options);
  size_t runs = 0;
  for (const auto& c : results["cases"].items())
    runs += c.value()["runs"].size();
  const int failed = CountFailed(results);
  std::cerr << "mfstudy: " << runs << " runs, " << failed
            << " failed; the report: " << options.out_dir << "/index.html\n";
  return failed > 0 ? 1 : 0;  // the others are published all the same
}

int DoMerge(const MergeArgs& a) {
  const nlohmann::json results =
      RunMerge({a.dirs, a.out_dir, a.jobs, !a.quiet && isatty(STDERR_FILENO)});
  const int failed = CountFailed(results);
  size_t runs = 0;
  for (const auto& c : results["cases"].items())
    runs += c.value()["runs"].size();
  std::cerr << "mfstudy: merged " << a.dirs.size() << " outputs, " << runs
            << " runs, " << failed << " failed; the report: " << a.out_dir
            << "/index.html\n";
  return failed > 0 ? 1 : 0;
}

int DoIdentify(const IdentifyArgs& a) {
  IdentifyCommandOptions options;
  options.log_path = a.log_path;
  if (a.model != "auto") options.law = model::ParseContactLaw(a.model);
  options.out_dir = a.out_dir;
  options.quiet = a.quiet;
  // Published either way; a fit that did not converge, or that the log
  // cannot determine, is not a result to use.
  return RunIdentify(options)["status"] == ToString(LawFit::Status::kConverged)
             ? 0
             : 1;
}

int DoMakeMesh(const MakeMeshArgs& a) {
  const std::filesystem::path out = std::filesystem::absolute(a.out);
  std::error_code ec;
  if (std::filesystem::is_directory(out, ec))
    throw std::invalid_argument("--out " + a.out +
                                ": is a folder; name the mesh file to write");
  if (!std::filesystem::is_directory(out.parent_path(), ec))
    throw std::invalid_argument("--out " + a.out + ": the folder " +
                                out.parent_path().string() + " does not exist");
  surfaces::WriteMeshOff(surfaces::MakeBumpyPlate(a.cells), a.out);
  return 0;
}

}  // namespace

int ExitCodeFor(const std::exception& error) {
  return dynamic_cast<const std::invalid_argument*>(&error) ? 2 : 1;
}

int Main(int argc, char** argv) {
  CLI::App app{
      "mfstudy: studies of the projection-RNN motion-force controller"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", VersionString());
  // Help texts show each option's default.
  app.option_defaults()->always_capture_default();
  RunArgs run_args;
  MakeMeshArgs mesh_args;
  IdentifyArgs identify_args;
  CLI::App* run = AddRun(app, &run_args);
  CLI::App* make_mesh = AddMakeMesh(app, &mesh_args);
  CLI::App* identify = AddIdentify(app, &identify_args);
  CompareArgs compare_args;
  CLI::App* compare = AddCompare(app, &compare_args);
  MergeArgs merge_args;
  CLI::App* merge = AddMerge(app, &merge_args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // A usage error is exit code 2 (docs/outputs.md); --help and --version 0.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (app.get_subcommands().empty()) {  // bare `mfstudy`: usage, a usage error
    std::cerr << app.help();
    return 2;
  }
  try {
    if (identify->parsed()) return DoIdentify(identify_args);
    if (compare->parsed()) {
      RunCompare(
          {compare_args.a_dir, compare_args.b_dir, compare_args.out_dir});
      return 0;
    }
    if (make_mesh->parsed()) return DoMakeMesh(mesh_args);
    if (merge->parsed()) return DoMerge(merge_args);
    if (run->parsed()) return DoRun(run_args);
    return 2;  // unreachable: one subcommand was parsed
  } catch (const std::exception& e) {
    std::cerr << "mfstudy: error: " << e.what() << "\n";
    return ExitCodeFor(e);
  }
}

}  // namespace mfstudy::study
