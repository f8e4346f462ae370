#include "study/study_driver.h"

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "report/html_report.h"
#include "report/plot.h"
#include "study/case_figures.h"
#include "study/case_frames.h"
#include "study/experiments.h"
#include "study/identify.h"
#include "study/paper_comparison.h"
#include "study/publish.h"
#include "study/runner.h"
#include "surfaces/mesh_generators.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void WriteJson(const json& j, const fs::path& path) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace

json RunStudy(const StudyConfig& study, const StudyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path target = fs::absolute(options.out_dir).lexically_normal();
  const fs::path tmp = MakeStagingDirectory(target);
  fs::create_directories(tmp / "figures");
  try {
    const size_t num_runs = study.runs.size();
    std::vector<RunOutcome> outcomes(num_runs);
    std::atomic<size_t> next{0};
    std::mutex err_mutex;
    auto worker = [&] {
      for (size_t i = next++; i < num_runs; i = next++) {
        const RunConfig& cfg = study.runs[i];
        if (!options.quiet) {
          std::lock_guard<std::mutex> lock(err_mutex);
          std::cerr << "mfstudy: " << cfg.case_name << "/" << cfg.run_name
                    << " started (" << cfg.duration_s << " s simulated)\n";
        }
        // Progress: simulated time and an ETA from this run's own pace.
        const auto run_start = std::chrono::steady_clock::now();
        ProgressFn progress;
        if (!options.quiet) {
          progress = [&, run_start](double t, double duration) {
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                              run_start)
                    .count();
            if (t <= 0 || wall < 2.0)
              return;  // short runs print only start and end
            std::lock_guard<std::mutex> lock(err_mutex);
            std::fprintf(stderr,
                         "mfstudy: %s/%s t = %.1f of %.1f s, ETA %.0f s\n",
                         cfg.case_name.c_str(), cfg.run_name.c_str(), t,
                         duration, wall * (duration - t) / t);
          };
        }
        outcomes[i] = ExecuteRun(cfg, progress);
        if (!options.quiet) {
          std::lock_guard<std::mutex> lock(err_mutex);
          std::cerr << "mfstudy: " << cfg.case_name << "/" << cfg.run_name
                    << " " << outcomes[i].status << " in " << outcomes[i].wall_s
                    << " s wall"
                    << (outcomes[i].message.empty()
                            ? ""
                            : ": " + outcomes[i].message)
                    << "\n";
        }
      }
    };
    const int jobs =
        std::max(1, std::min<int>(options.jobs, static_cast<int>(num_runs)));
    std::vector<std::thread> pool;
    for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();

    json results;
    results["study"] = study.name;
    results["source"] = study.source_path;
    std::map<std::string, std::pair<std::vector<const RunConfig*>,
                                    std::vector<const RunOutcome*>>>
        by_case;
    std::vector<std::string> case_order;
    for (size_t i = 0; i < num_runs; ++i) {
      const RunConfig& cfg = study.runs[i];
      const RunOutcome& out = outcomes[i];
      const fs::path run_dir = tmp / "runs" / cfg.case_name;
      const fs::path cfg_dir = tmp / "config" / cfg.case_name;
      fs::create_directories(run_dir);
      fs::create_directories(cfg_dir);
      WriteRunCsv(out.log, (run_dir / (cfg.run_name + ".csv")).string());
      WriteJson(cfg.resolved, cfg_dir / (cfg.run_name + ".json"));
      json& r = results["cases"][cfg.case_name]["runs"][cfg.run_name];
      r["status"] = out.status;
      r["message"] = out.message;
      r["metrics"] = CalcRunMetrics(cfg, out);
      r["solver"] = out.solver;
      r["limit_events"] = CalcLimitEvents(cfg, out);
      r["csv"] = "runs/" + cfg.case_name + "/" + cfg.run_name + ".csv";
      r["config"] = "config/" + cfg.case_name + "/" + cfg.run_name + ".json";
      if (!by_case.count(cfg.case_name)) case_order.push_back(cfg.case_name);
      by_case[cfg.case_name].first.push_back(&cfg);
      by_case[cfg.case_name].second.push_back(&out);
    }
    for (const std::string& name : case_order) {
      const RunConfig& first = *by_case[name].first.front();
      if (first.experiment.is_null()) continue;
      if (!options.quiet)
        std::cerr << "mfstudy: " << name << ": experiment "
                  << first.experiment["type"] << "\n";
      results["cases"][name]["experiment"] =
          RunExperiment(first, first.experiment);
    }
    const auto report_start = std::chrono::steady_clock::now();
    fs::create_directories(tmp / "frames");
    for (const std::string& name : case_order) {
      const auto& [cfgs, outs] = by_case[name];
      json& c = results["cases"][name];
      c["figures"] = WriteCaseFigures(name, cfgs, outs, tmp / "figures");
      c["frames"] = WriteCaseFrames(name, cfgs, outs, tmp / "frames");
      if (!cfgs.front()->paper.empty())
        c.update(ComparePaper(cfgs.front()->paper, c["runs"]));
    }
    results["report_wall_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                      report_start)
            .count();
    results["study_wall_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    WriteJson(results, tmp / "results.json");
    report::WriteIndexHtml(results, (tmp / "index.html").string());
    PublishDirectory(tmp, target);
    return results;
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
}

int Main(int argc, char** argv) {
  CLI::App app{
      "mfstudy: studies of the projection-RNN motion-force controller"};
  app.require_subcommand(1);
  std::string study_path, out_dir;
  int jobs = 2;
  bool quiet = false;
  CLI::App* run =
      app.add_subcommand("run", "Run a study file and publish its results");
  run->add_option("study", study_path, "Study file (JSON)")->required();
  run->add_option("--out", out_dir,
                  "Output folder (default: out/<study name>)");
  run->add_option("--jobs,-j", jobs, "Runs simulated in parallel")
      ->check(CLI::Range(1, 64));
  run->add_flag("--quiet,-q", quiet, "No progress on stderr");
  std::string mesh_kind, mesh_out;
  int cells = 60;
  CLI::App* make_mesh =
      app.add_subcommand("make-mesh", "Generate a workpiece mesh (OFF)");
  make_mesh->add_option("kind", mesh_kind, "Mesh to make")
      ->required()
      ->check(CLI::IsMember({"bumpy-plate"}));
  make_mesh->add_option("--cells", cells, "Cells per side")
      ->check(CLI::Range(2, 2000));
  make_mesh->add_option("--out", mesh_out, "Output OFF file")->required();
  std::string log_path, law_model = "auto", identify_out = "out/identify";
  bool identify_quiet = false;
  CLI::App* identify =
      app.add_subcommand("identify",
                         "Fit the contact law (stiffness, offset, damping, "
                         "exponent) to a logged contact");
  identify
      ->add_option("log", log_path,
                   "CSV with columns depth [m], force [N], optional depth_rate "
                   "[m/s], t [s]")
      ->required();
  identify
      ->add_option("--model", law_model, "Contact law, or auto (lowest BIC)")
      ->check(
          CLI::IsMember({"linear", "kelvin-voigt", "hunt-crossley", "auto"}));
  identify->add_option("--out", identify_out,
                       "Output folder (identify.json, identify_fit.png)");
  identify->add_flag("--quiet,-q", identify_quiet, "No progress on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (identify->parsed()) {
    try {
      RunIdentify(log_path, law_model, identify_out, identify_quiet);
      return 0;
    } catch (const std::invalid_argument& e) {
      std::cerr << "mfstudy: error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "mfstudy: error: " << e.what() << "\n";
      return 1;
    }
  }
  if (make_mesh->parsed()) {
    try {
      surfaces::WriteMeshOff(surfaces::MakeBumpyPlate(cells), mesh_out);
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "mfstudy: error: " << e.what() << "\n";
      return 1;
    }
  }
  try {
    const StudyConfig study = LoadStudy(study_path);
    StudyOptions options;
    options.out_dir = out_dir.empty() ? "out/" + study.name : out_dir;
    options.jobs = jobs;
    options.quiet = quiet;
    const json results = RunStudy(study, options);
    int failed = 0;
    for (const auto& c : results["cases"].items())
      for (const auto& r : c.value()["runs"].items())
        failed += r.value()["status"] == "failed";
    if (!quiet) {
      std::cerr << "mfstudy: wrote " << options.out_dir << "/results.json ("
                << study.runs.size() << " runs, " << failed << " failed)\n";
    }
    return 0;
  } catch (const ConfigError& e) {
    std::cerr << "mfstudy: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mfstudy: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mfstudy::study
