#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mfstudy::study {

/// One generated run of a case's `sweep` (docs/studies.md, "Sweeps"): the
/// suffix of its name ("g03", "r0417", "g03-r0417") and the value of every
/// swept key path ({"plant.stiffness_N_per_m": 1e4, "gains.k": 8}).
struct SweepPoint {
  std::string suffix;
  nlohmann::json values = nlohmann::json::object();
};

/// The points of a case's `sweep` block: the product of its `grid` lists
/// (keys in sorted order, the last key varying fastest), each combined with
/// every one of its `random` samples; one point per combination, in that
/// order. Random values come from one std::mt19937_64 per key, seeded by
/// std::seed_seq from the block's `seed` and the key's path (both fully
/// specified by the C++ standard, so the same file gives the same runs
/// everywhere), turned into values by the formulas in docs/studies.md.
/// @throws ConfigError naming file, key, value and rule.
std::vector<SweepPoint> ReadSweep(const nlohmann::json& sweep,
                                  const std::string& file,
                                  const std::string& where);

/// Sets the dotted key path `path` of `config` to `value`: objects on the
/// way are created, a numeric segment indexes an existing array element.
/// @throws ConfigError (`where`, the path, the rule) if the path cannot be
/// set (a segment empty, a non-container on the way, an index out of range).
void SetKeyPath(nlohmann::json* config, const std::string& path,
                const nlohmann::json& value, const std::string& file,
                const std::string& where);

}  // namespace mfstudy::study
