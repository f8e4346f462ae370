#include "study/app/merge_command.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "study/app/publish.h"
#include "study/app/study_driver.h"
#include "study/app/version.h"
#include "study/config/config.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

[[noreturn]] void Refuse(const fs::path& dir, const std::string& rule) {
  throw std::invalid_argument(dir.string() + ": " + rule);
}

std::string Text(const json& results, const char* key) {
  const auto it = results.find(key);
  return it != results.end() && it->is_string() ? it->get<std::string>() : "";
}

// All shards of one study by one version, each once, none missing.
void CheckShards(const std::vector<ShardHeader>& shards) {
  const ShardHeader& first = shards.front();
  std::map<int, fs::path> seen;
  for (const ShardHeader& h : shards) {
    if (h.version != VersionString())
      Refuse(h.dir, "made by " + h.version + "; this is " + VersionString() +
                        ": merge with the version that ran the shards");
    if (h.study_hash != first.study_hash || h.source != first.source)
      Refuse(h.dir, "holds study " + h.study + " from " + h.source +
                        " (study hash " + h.study_hash.substr(0, 12) +
                        "), but " + first.dir.string() + " holds " +
                        first.study + " from " + first.source + " (" +
                        first.study_hash.substr(0, 12) + ")");
    if (h.selection != first.selection)
      Refuse(h.dir, "ran --only " + h.selection.dump() + ", but " +
                        first.dir.string() + " ran --only " +
                        first.selection.dump());
    if (h.n != first.n)
      Refuse(h.dir, "is shard " + std::to_string(h.k) + "/" +
                        std::to_string(h.n) + ", but " + first.dir.string() +
                        " is shard " + std::to_string(first.k) + "/" +
                        std::to_string(first.n));
    if (h.n == 0) continue;  // a whole study (merged or unsharded)
    const auto [it, fresh] = seen.emplace(h.k, h.dir);
    if (!fresh)
      Refuse(h.dir, "is shard " + std::to_string(h.k) + "/" +
                        std::to_string(h.n) + " again (also " +
                        it->second.string() + ")");
  }
  for (int k = 1; k <= first.n; ++k)
    if (!seen.count(k))
      throw std::invalid_argument("shard " + std::to_string(k) + "/" +
                                  std::to_string(first.n) + " of study " +
                                  first.study + " is missing");
}

}  // namespace

ShardHeader ReadShardHeader(const fs::path& dir) {
  const json results = ReadOutputResults(dir);
  ShardHeader h;
  h.dir = dir;
  h.study = Text(results, "study");
  h.source = Text(results, "source");
  h.version = Text(results, "version");
  h.study_hash = Text(results, "study_hash");
  h.selection = results.value("selection", json::array());
  if (!h.selection.is_array() ||
      !std::all_of(h.selection.begin(), h.selection.end(),
                   [](const json& p) { return p.is_string(); }))
    Refuse(dir, "results.json's selection is not a list of --only patterns");
  if (const auto o = results.find("overrides"); o != results.end()) {
    const json engine = o->is_object() ? o->value("engine", json()) : json();
    if (engine.is_string())
      h.overrides.engine = model::ParseEngine(engine.get<std::string>());
    if (!o->is_object() || o->size() != 1 || !h.overrides.engine)
      Refuse(dir,
             "results.json's overrides is not {\"engine\": \"simbody\" or "
             "\"mujoco\"}");
  }
  if (h.study_hash.empty() || h.source.empty())
    Refuse(dir,
           "results.json has no study_hash or source (made by an older "
           "mfstudy?): run the shard again");
  if (const auto s = results.find("shard"); s != results.end()) {
    if (!s->is_object() || !s->value("k", json()).is_number_integer() ||
        !s->value("n", json()).is_number_integer())
      Refuse(dir, "results.json's shard is not {\"k\": K, \"n\": N}");
    // A study of at most kMaxShards shards: more would have empty ones.
    constexpr long long kMaxShards = 1000000;
    const long long k = (*s)["k"].get<long long>(),
                    n = (*s)["n"].get<long long>();
    if (!(n >= 1 && n <= kMaxShards && k >= 1 && k <= n))
      Refuse(dir, "results.json's shard " + std::to_string(k) + "/" +
                      std::to_string(n) +
                      " is not K/N with 1 <= K <= N <= 1000000");
    h.k = static_cast<int>(k);
    h.n = static_cast<int>(n);
  }
  return h;
}

json RunMerge(const MergeCommandOptions& options) {
  if (options.dirs.empty())
    throw std::invalid_argument("merge: name the shards' output folders");
  const fs::path target = ResolveOutputPath(options.out_dir);
  std::vector<ShardHeader> shards;
  for (const std::string& dir : options.dirs) {
    const fs::path d = ResolveOutputPath(dir);
    if (d == target)
      throw std::invalid_argument("--out " + target.string() +
                                  ": is one of the outputs merged");
    shards.push_back(ReadShardHeader(d));
  }
  CheckShards(shards);
  const ShardHeader& first = shards.front();
  const StudyConfig full = LoadStudy(first.source, first.overrides);
  const std::vector<std::string> selection =
      first.selection.get<std::vector<std::string>>();
  StudyOptions study_options;
  SetStudyIdentity(full, selection, &study_options);
  if (study_options.study_hash != first.study_hash)
    throw std::invalid_argument(
        first.source +
        ": the study file or an input it reads changed since "
        "the shards ran (study hash " +
        study_options.study_hash.substr(0, 12) + ", the shards' " +
        first.study_hash.substr(0, 12) + "): run the shards again");
  study_options.out_dir = options.out_dir;
  study_options.jobs = options.jobs;
  study_options.status_line = options.status_line;
  study_options.simulate = false;
  for (const ShardHeader& h : shards)
    study_options.cache_sources.push_back(h.dir.string());
  return RunStudy(selection.empty() ? full : SelectRuns(full, selection),
                  study_options);
}

}  // namespace mfstudy::study
