#include "study/app/study_driver.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <vector>

#include "study/app/publish.h"
#include "study/app/run_cache.h"
#include "study/app/version.h"
#include "study/case_report/case_figures.h"
#include "study/case_report/case_frames.h"
#include "study/case_report/not_ok_groups.h"
#include "study/case_report/paper_comparison.h"
#include "study/case_report/sweep_report.h"
#include "study/experiments/experiments.h"
#include "study/page/html_page.h"
#include "study/run/metrics.h"
#include "study/run/runner.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void WriteJson(const json& j, const fs::path& path) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  out.close();  // the last buffer is written here: check after it
  if (!out)
    throw std::runtime_error(path.string() + ": cannot write (disk full?)");
}

// What a study says on stderr while it runs (docs/outputs.md, "Progress"):
// on a terminal one status line rewritten in place (runs done, simulated
// time, an overall ETA, the report stage) with a line for each run that is
// not ok; otherwise one plain line per finished run. One writer at a time.
class Progress {
 public:
  Progress(const StudyConfig& study, bool status_line)
      : status_line_(status_line),
        start_(Clock::now()),
        simulated_(study.runs.size(), 0.0) {
    for (const RunConfig& r : study.runs) total_s_ += r.duration_s;
  }

  // The simulated time of run i, for the status line's ETA.
  ProgressFn ForRun(size_t i) {
    if (!status_line_) return {};
    return [this, i](double t, double) {
      std::lock_guard<std::mutex> lock(mutex_);
      simulated_[i] = t;
      if (SecondsSince(last_draw_) >= 0.25) Draw();
    };
  }

  void Finished(size_t i, const RunConfig& cfg, const RunOutcome& out) {
    std::string line = cfg.case_name + "/" + cfg.run_name + " " +
                       std::string(ToString(out.status)) + " in " +
                       Format(out.wall_s) + " s wall";
    if (!out.message.empty()) line += ": " + out.message;
    for (const std::string& reason : out.reasons) line += "\n  " + reason;
    std::lock_guard<std::mutex> lock(mutex_);
    simulated_[i] = cfg.duration_s;
    ++done_;
    // On a terminal the status line counts the ok runs; the others are told.
    if (!status_line_ || out.status != RunStatus::kOk) Line(line);
    if (status_line_) Draw();
  }

  // Run i was found in the run cache: done, without a line of its own.
  void FromCache(size_t i, const RunConfig& cfg) {
    std::lock_guard<std::mutex> lock(mutex_);
    simulated_[i] = cfg.duration_s;
    ++done_;
  }

  // A step after the runs (an experiment, the report).
  void Stage(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    stage_ = text;
    if (status_line_) {
      Draw();
    } else {
      Line(text);
    }
  }

  // A line of its own, also on a terminal (a cache entry replaced).
  void Note(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    Line(text);
  }

  // Ends the status line before the program's last line.
  void Close() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status_line_ && drawn_) std::fputs("\r\x1b[K", stderr);
    drawn_ = false;
  }

 private:
  static std::string Format(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  }
  void Line(const std::string& text) {
    if (status_line_ && drawn_) std::fputs("\r\x1b[K", stderr);
    std::fprintf(stderr, "mfstudy: %s\n", text.c_str());
    drawn_ = false;
    if (status_line_) Draw();
  }
  void Draw() {
    double simulated = 0;
    for (double t : simulated_) simulated += t;
    const double wall = SecondsSince(start_);
    char eta[48] = "";
    if (simulated > 0 && simulated < total_s_)
      std::snprintf(eta, sizeof eta, ", ETA %.0f s",
                    wall * (total_s_ - simulated) / simulated);
    std::fprintf(stderr,
                 "\r\x1b[Kmfstudy: %zu/%zu runs done, %.1f of %.1f s "
                 "simulated%s%s%s",
                 done_, simulated_.size(), simulated, total_s_, eta,
                 stage_.empty() ? "" : "; ", stage_.c_str());
    std::fflush(stderr);
    drawn_ = true;
    last_draw_ = Clock::now();
  }
  const bool status_line_;
  const Clock::time_point start_;
  Clock::time_point last_draw_{};
  std::vector<double> simulated_;
  double total_s_{0};
  size_t done_{0};
  std::string stage_;
  bool drawn_{false};
  std::mutex mutex_;
};

// body(0), …, body(count − 1) on a pool of `jobs` threads (the calling one
// among them); each body writes only its own results. The first exception a
// body throws stops the pool from taking more work and is rethrown here.
void ParallelFor(size_t count, int jobs,
                 const std::function<void(size_t)>& body) {
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (size_t i = next++; i < count; i = next++) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;
      }
    }
  };
  const int threads = std::max(1, std::min<int>(jobs, static_cast<int>(count)));
  std::vector<std::thread> pool;
  for (int j = 1; j < threads; ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// A cache entry that failed its check and was simulated again.
struct ReplacedEntry {
  const RunConfig* run;
  CacheRejection rejection;
};

struct FoundEntries {
  std::vector<fs::path> entries;
  std::vector<ReplacedEntry> replaced;
};

// What a shard's cache must not hold: an entry that fails its check is
// edited or damaged evidence, refused by name rather than quietly skipped.
void RefuseRejectedShardEntries(const StudyConfig& study,
                                const std::vector<CacheLookup>& lookups) {
  std::string names;
  size_t count = 0;
  for (size_t i = 0; i < lookups.size(); ++i)
    for (const CacheRejection& r : lookups[i].rejected) {
      if (r.own) continue;
      if (++count <= 5)
        names += "\n  " + study.runs[i].case_name + "/" +
                 study.runs[i].run_name + ": " + r.reason;
    }
  if (count == 0) return;
  throw std::invalid_argument(
      std::to_string(count) +
      " cache entries of the outputs given fail their check (edited or "
      "damaged); run their shards again:" +
      names + (count > 5 ? "\n  …" : ""));
}

std::string ListRuns(const StudyConfig& study,
                     const std::vector<size_t>& runs) {
  std::string names;
  for (size_t k = 0; k < runs.size() && k < 10; ++k)
    names += (k ? ", " : "") + study.runs[runs[k]].case_name + "/" +
             study.runs[runs[k]].run_name;
  if (runs.size() > 10) names += ", …";
  return names;
}

// Each run's cache entry: found in a cache (unless `force`) or simulated
// now and stored, on a pool of `jobs` threads. A run's log is on disk, not
// in memory, once it is stored. An entry of the output's own cache that
// fails its check is simulated again and said so; one of a shard's is
// refused (merge simulates nothing).
FoundEntries FindOrSimulate(const StudyConfig& study,
                            const std::vector<std::string>& hashes,
                            const RunCache& cache, const StudyOptions& options,
                            Progress* progress) {
  FoundEntries found;
  found.entries.resize(study.runs.size());
  std::vector<CacheLookup> lookups(study.runs.size());
  std::vector<size_t> to_simulate;
  for (size_t i = 0; i < study.runs.size(); ++i) {
    if (!options.force) lookups[i] = cache.Find(hashes[i]);
    if (lookups[i].found) {
      found.entries[i] = *lookups[i].found;
      progress->FromCache(i, study.runs[i]);
    } else {
      to_simulate.push_back(i);
    }
  }
  if (!options.simulate) {
    RefuseRejectedShardEntries(study, lookups);
    if (!to_simulate.empty())
      throw std::invalid_argument(std::to_string(to_simulate.size()) + " of " +
                                  std::to_string(study.runs.size()) +
                                  " runs are in none of the outputs given (" +
                                  ListRuns(study, to_simulate) + ")");
  }
  // Merge takes each run from a shard: an entry of its own older output
  // that fails is simply not used.
  for (size_t i = 0; i < lookups.size() && options.simulate; ++i)
    for (const CacheRejection& r : lookups[i].rejected) {
      found.replaced.push_back({&study.runs[i], r});
      progress->Note(study.runs[i].case_name + "/" + study.runs[i].run_name +
                     ": its cache entry is not used and the run is "
                     "simulated again: " +
                     r.reason);
    }
  if (found.entries.size() > to_simulate.size())
    progress->Stage(std::to_string(found.entries.size() - to_simulate.size()) +
                    " of " + std::to_string(found.entries.size()) +
                    " runs from the run cache, " +
                    std::to_string(to_simulate.size()) + " to simulate");
  std::atomic<size_t> simulated{0};
  ParallelFor(to_simulate.size(), options.jobs, [&](size_t k) {
    const size_t i = to_simulate[k];
    const RunConfig& cfg = study.runs[i];
    // The run's CSV and log go to its cache entry as it runs.
    const std::unique_ptr<PendingEntry> entry = cache.Begin(hashes[i], cfg);
    const RunOutcome out =
        StreamRun(cfg, entry.get(), ReportReadsLog(cfg), progress->ForRun(i));
    found.entries[i] = entry->Commit(out);
    progress->Finished(i, cfg, out);
    if (options.on_run_simulated)
      options.on_run_simulated(cfg.case_name + "/" + cfg.run_name, out.status,
                               ++simulated, to_simulate.size());
  });
  return found;
}

// results.json's account of the cache entries replaced (none: no key).
json DescribeReplaced(const std::vector<ReplacedEntry>& replaced) {
  json list = json::array();
  for (const ReplacedEntry& r : replaced)
    list.push_back({{"case", r.run->case_name},
                    {"run", r.run->run_name},
                    {"entry", r.rejection.dir.filename().string()},
                    {"reason", r.rejection.reason}});
  return list;
}

// The runs of each case, in file order.
struct CaseRuns {
  std::vector<const RunConfig*> configs;
  std::vector<fs::path> entries;
  CaseResults results;
  // The results in the order of `configs`.
  std::vector<const RunResult*> InOrder() const {
    std::vector<const RunResult*> list;
    for (const RunConfig* c : configs) list.push_back(&results.at(c->run_name));
    return list;
  }
};

// The plant a run ran on, for results.json: nothing for the ideal joints
// with exact timing on Simbody (the paper's plant, and every output before
// servo plants existed), else the servo, its rate, the delays, the force
// filter and MuJoCo's contact.
json DescribePlant(const RunConfig& cfg) {
  const model::PlantOptions& p = cfg.plant;
  const bool servo = p.tracking == model::Tracking::kServo;
  if (!servo && !cfg.delay.any() && cfg.sensors.force_cutoff_hz == 0 &&
      p.engine == model::Engine::kSimbody)
    return nullptr;
  json j = {{"tracking", std::string(model::ToString(p.tracking))},
            {"command_delay_ticks", cfg.delay.command_ticks},
            {"measurement_delay_ticks", cfg.delay.measurement_ticks},
            {"jitter_s", cfg.delay.jitter_s},
            {"force_cutoff_hz", cfg.sensors.force_cutoff_hz}};
  if (p.engine == model::Engine::kMujoco)
    j["mujoco_contact"] = std::string(model::ToString(p.mujoco_contact));
  if (!servo) return j;
  if (p.HasArmature())
    j["armature_kg_m2"] = std::vector<double>(
        p.armature_kg_m2.data(),
        p.armature_kg_m2.data() + p.armature_kg_m2.size());
  const model::ServoOptions& s = p.servo;
  j["servo"] = std::string(model::ToString(s.kind));
  j["rate_hz"] = s.rate_hz;
  j["integrator"] = std::string(model::ToString(p.integrator));
  if (s.kind == model::ServoKind::kComputedTorque) {
    j["gain_per_s"] = s.gain_per_s;
  } else {
    j["bandwidth_hz"] = s.bandwidth_hz;
  }
  if (s.kind == model::ServoKind::kPiVelocity) {
    j["integral_time_s"] = s.CalcIntegralTime();
    j["setpoint_weight"] = s.setpoint_weight;
  }
  if (s.kind == model::ServoKind::kPosition)
    j["damping_ratio"] = s.damping_ratio;
  return j;
}

struct Cases {
  std::vector<std::string> order;
  std::map<std::string, CaseRuns> runs;
};

// Each run's entry of results.json, its resolved config and its CSV (a link
// to the cache's), and the cache entries the output keeps: this study's.
Cases WriteRuns(const StudyConfig& study,
                const std::vector<std::string>& hashes,
                const std::vector<fs::path>& entries, const fs::path& tmp,
                json* results) {
  Cases cases;
  for (size_t i = 0; i < study.runs.size(); ++i) {
    const RunConfig& cfg = study.runs[i];
    const json entry = ReadCacheEntry(entries[i]);  // verified by Find
    const fs::path run_dir = tmp / "runs" / cfg.case_name;
    const fs::path cfg_dir = tmp / "config" / cfg.case_name;
    fs::create_directories(run_dir);
    fs::create_directories(cfg_dir);
    json csv;
    if (entry["csv"].is_string()) {
      const std::string file = entry["csv"];
      csv = "runs/" + cfg.case_name + "/" + cfg.run_name +
            file.substr(file.find('.'));
      LinkOrCopy(entries[i] / file, tmp / csv.get<std::string>(),
                 RecordedDigest(entry, file));
    }
    WriteJson(cfg.resolved, cfg_dir / (cfg.run_name + ".json"));
    json& r = (*results)["cases"][cfg.case_name]["runs"][cfg.run_name];
    if (!cfg.run_description.empty()) r["description"] = cfg.run_description;
    if (!cfg.sweep_values.empty()) r["sweep"] = cfg.sweep_values;
    RunResult result = RunResultFromJson(entry);
    r.update(ToJson(result));
    r["hash"] = hashes[i];
    r["csv"] = csv;
    r["config"] = "config/" + cfg.case_name + "/" + cfg.run_name + ".json";
    r["engine"] = model::ToString(cfg.plant.engine);
    if (json plant = DescribePlant(cfg); !plant.is_null()) r["plant"] = plant;
    if (!cases.runs.count(cfg.case_name)) {
      cases.order.push_back(cfg.case_name);
      if (!cfg.case_description.empty())
        (*results)["cases"][cfg.case_name]["description"] =
            cfg.case_description;
    }
    CaseRuns& case_runs = cases.runs[cfg.case_name];
    case_runs.configs.push_back(&cfg);
    case_runs.entries.push_back(entries[i]);
    case_runs.results[cfg.run_name] = std::move(result);
  }
  return cases;
}

// The published output's cache: the entries of its runs (wherever they were
// found) and the other entries of the output's own cache that belong to the
// study file (`keep`: runs left out by --only or --shard stay cached); the
// rest (changed configs or inputs, another version) goes with the old output.
void KeepCache(const std::vector<std::string>& hashes,
               const std::vector<fs::path>& entries, const RunCache& cache,
               const std::set<std::string>& keep, const fs::path& tmp) {
  std::map<std::string, fs::path> kept;
  for (size_t i = 0; i < hashes.size(); ++i) kept[hashes[i]] = entries[i];
  std::error_code ec;
  if (fs::is_directory(cache.dir(), ec))
    for (const auto& e : fs::directory_iterator(cache.dir())) {
      const std::string name = e.path().filename().string();
      if (keep.count(name) && !kept.count(name))
        if (const CacheLookup found = cache.Find(name); found.found)
          kept[name] = *found.found;
    }
  for (const auto& [hash, dir] : kept) {
    const fs::path to = tmp / kCacheFolder / hash;
    fs::create_directories(to);
    const json entry = ReadCacheEntry(dir);
    LinkOrCopy(dir / "entry.json", to / "entry.json",
               CalcFileDigest(dir / "entry.json"));
    for (const auto& file : entry.at("files").items())
      LinkOrCopy(dir / file.key(), to / file.key(),
                 RecordedDigest(entry, file.key()));
  }
}

// Each case's experiment, on the case's first run in the study file (an
// output without that run, a shard say, has none; merge runs it).
void RunExperiments(const Cases& cases, Progress* progress, json* results) {
  for (const std::string& name : cases.order) {
    const RunConfig& first = *cases.runs.at(name).configs.front();
    if (!first.experiment || !first.case_first) continue;
    progress->Stage(name + ": experiment \"" +
                    std::string(ToString(first.experiment->type)) + "\"");
    (*results)["cases"][name]["experiment"] =
        RunExperiment(first, *first.experiment);
  }
}

// The runs of a case the report draws from their logs (ReportReadsLog): all,
// unless the case is a large sweep; and whether the case's figures overlay
// them.
struct DetailRuns {
  std::vector<const RunConfig*> configs;
  std::vector<fs::path> entries;
  bool overlays{true};
};

DetailRuns SelectDetailRuns(const CaseRuns& runs) {
  DetailRuns d;
  for (size_t i = 0; i < runs.configs.size(); ++i) {
    if (InLargeSweep(*runs.configs[i])) d.overlays = false;
    if (!ReportReadsLog(*runs.configs[i])) continue;
    d.configs.push_back(runs.configs[i]);
    d.entries.push_back(runs.entries[i]);
  }
  return d;
}

// Figures, frames and the paper comparison of each case, drawn from the runs'
// cache entries (so a run read back draws what it drew when it ran); a swept
// case's summary and figures from its runs' results; the cases on a pool of
// `jobs` threads (each case its own gnuplot process and rendering contexts,
// the logs it draws in memory while it is drawn).
void WriteCaseReports(const Cases& cases, const fs::path& tmp, int jobs,
                      json* results) {
  fs::create_directories(tmp / "frames");
  std::vector<json> reports(cases.order.size());
  ParallelFor(cases.order.size(), jobs, [&](size_t i) {
    const std::string& name = cases.order[i];
    const CaseRuns& runs = cases.runs.at(name);
    const CaseResults& case_runs = runs.results;
    const bool swept = IsSwept(runs.configs);
    // A case whose figures cannot be drawn keeps its runs; the error is kept
    // with it and the study's exit code says so.
    try {
      if (swept) {
        reports[i]["sweep_summary"] = SummarizeSweep(runs.configs, case_runs);
        reports[i]["sweep_figures"] =
            WriteSweepFigures(name, runs.configs, case_runs,
                              reports[i]["sweep_summary"], tmp / "figures");
      }
      const DetailRuns detail = SelectDetailRuns(runs);
      std::vector<RunOutcome> outcomes;
      for (const fs::path& entry : detail.entries)
        outcomes.push_back(ReadCachedOutcome(entry));
      const std::vector<const RunConfig*>& cfgs = detail.configs;
      std::vector<const RunOutcome*> outs;
      for (const RunOutcome& o : outcomes) outs.push_back(&o);
      reports[i]["figures"] =
          WriteCaseFigures(name, cfgs, outs, tmp / "figures", detail.overlays);
      reports[i]["frames"] = WriteCaseFrames(name, cfgs, outs, tmp / "frames");
    } catch (const std::exception& e) {  // a write, gnuplot, a JSON value
      reports[i] = {{"report_error", e.what()}};
    }
  });
  std::vector<const RunConfig*> all_configs;
  std::vector<const RunResult*> all_runs;
  std::vector<CaseComparison> comparisons;
  for (size_t i = 0; i < cases.order.size(); ++i) {
    const std::string& name = cases.order[i];
    json& c = (*results)["cases"][name];
    c.update(reports[i]);
    const CaseRuns& runs = cases.runs.at(name);
    // JSON objects have no order: this gives the study file's, which the
    // report follows.
    std::vector<std::string> order;
    for (const RunConfig* cfg : runs.configs) order.push_back(cfg->run_name);
    const PaperSpec& paper = runs.configs.front()->paper;
    if (!paper.empty()) {
      comparisons.push_back(
          {name, order, &runs.results, ComparePaper(paper, runs.results)});
      c["comparison"] = ToJson(comparisons.back().rows);
    }
    const std::vector<const RunResult*> in_order = runs.InOrder();
    c["not_ok_by_reason"] = GroupNotOkRuns(runs.configs, in_order);
    c["run_order"] = order;
    all_configs.insert(all_configs.end(), runs.configs.begin(),
                       runs.configs.end());
    all_runs.insert(all_runs.end(), in_order.begin(), in_order.end());
  }
  (*results)["not_ok_by_reason"] = GroupNotOkRuns(all_configs, all_runs);
  (*results)["case_order"] = cases.order;
  (*results)["summary"] = SummarizeComparisons(comparisons);
}

}  // namespace

void SetStudyIdentity(const StudyConfig& full,
                      const std::vector<std::string>& selection,
                      StudyOptions* options) {
  RunHasher hasher(VersionString());
  options->study_hash = hasher.CalcStudyHash(full);
  options->selection = selection;
  options->keep.clear();
  for (const RunConfig& run : full.runs)
    options->keep.insert(hasher.CalcRunHash(run));
}

json RunStudy(const StudyConfig& study, const StudyOptions& options) {
  const Clock::time_point start = Clock::now();
  const fs::path target = ResolveOutputPath(options.out_dir);
  CheckOutputTarget(target);  // before hours of simulation, not after
  RunHasher hasher(VersionString());
  std::vector<std::string> hashes;
  for (const RunConfig& run : study.runs)
    hashes.push_back(hasher.CalcRunHash(run));
  std::vector<fs::path> also;
  for (const std::string& dir : options.cache_sources)
    also.push_back(ResolveOutputPath(dir) / kCacheFolder);
  const RunCache cache(target / kCacheFolder, also);
  cache.CheckFolders();
  const bool created = !fs::exists(fs::symlink_status(target));
  Progress progress(study, options.status_line);
  fs::path tmp;
  MarkOutputFolder(target);  // where the cache grows, and the lock is
  std::optional<OutputLock> lock;
  try {
    lock.emplace(target);
    cache.CheckFolders();  // again, now that no other writer changes it
    cache.RemoveUnfinished();
    const FoundEntries found =
        FindOrSimulate(study, hashes, cache, options, &progress);
    const std::vector<fs::path>& entries = found.entries;
    tmp = MakeStagingDirectory(target);
    fs::create_directories(tmp / "figures");
    json results;
    results["study"] = study.name;
    results["source"] = study.source_path;
    results["version"] = VersionString();
    results["study_hash"] = options.study_hash;
    results["selection"] = options.selection;
    if (study.overrides.engine)
      results["overrides"] = {
          {"engine", model::ToString(*study.overrides.engine)}};
    if (!study.description.empty()) results["description"] = study.description;
    if (options.shard[1] > 0)
      results["shard"] = {{"k", options.shard[0]}, {"n", options.shard[1]}};
    if (!found.replaced.empty())
      results["cache_entries_replaced"] = DescribeReplaced(found.replaced);
    const Cases cases = WriteRuns(study, hashes, entries, tmp, &results);
    KeepCache(hashes, entries, cache, options.keep, tmp);
    RunExperiments(cases, &progress, &results);
    const Clock::time_point report_start = Clock::now();
    progress.Stage("writing the report (figures, frames, index.html)");
    WriteCaseReports(cases, tmp, options.jobs, &results);
    results["report_wall_s"] = SecondsSince(report_start);
    results["study_wall_s"] = SecondsSince(start);
    WriteJson(results, tmp / "results.json");
    WriteIndexHtml(results, (tmp / "index.html").string());
    PublishDirectory(tmp, target);
    progress.Close();
    return results;
  } catch (...) {
    progress.Close();
    std::error_code ec;
    if (!tmp.empty()) fs::remove_all(tmp, ec);
    // A merge that failed leaves no folder where there was none; a run
    // keeps what it simulated in its cache, to resume from.
    if (created && !options.simulate && lock) {
      lock.reset();
      fs::remove_all(target, ec);
    }
    throw;
  }
}

json RunSelection(const StudyConfig& full, const std::vector<std::string>& only,
                  const std::array<int, 2>& shard, StudyOptions options) {
  StudyConfig study = only.empty() ? full : SelectRuns(full, only);
  if (shard[1] > 0) study = SelectShard(study, shard[0], shard[1]);
  SetStudyIdentity(full, only, &options);
  options.shard = shard;
  return RunStudy(study, options);
}

int CountFailed(const json& results) {
  int failed = 0;
  for (const auto& c : results["cases"].items()) {
    failed += c.value().contains("report_error");
    for (const auto& r : c.value()["runs"].items())
      failed += ParseRunStatus(r.value().at("status").get<std::string>()) ==
                RunStatus::kFailed;
  }
  return failed;
}

}  // namespace mfstudy::study
