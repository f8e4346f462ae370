#include "study/config/sweep.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "study/config/json_reader.h"

namespace mfstudy::study {
namespace {

using internal::Reader;
using nlohmann::json;

// Points of one case's sweep (each run validated and held in memory with its
// resolved config; the study as a whole is bounded in config.cc).
constexpr size_t kMaxPoints = 20000;

// Keys that name, compare or generate runs: not sweepable.
bool IsReservedKey(const std::string& path) {
  const std::string first = path.substr(0, path.find('.'));
  for (const char* key :
       {"name", "runs", "paper", "experiment", "description", "sweep"})
    if (first == key) return true;
  return false;
}

// 32-bit FNV-1a of a key path, to seed that key's own stream.
std::uint32_t Fnv1a(const std::string& s) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : s) h = (h ^ c) * 16777619u;
  return h;
}

// The key's stream: u in [0, 1) from the top 53 bits of each draw.
class Stream {
 public:
  Stream(std::uint64_t seed, const std::string& key) {
    std::seed_seq seq{static_cast<std::uint32_t>(seed),
                      static_cast<std::uint32_t>(seed >> 32), Fnv1a(key)};
    gen_.seed(seq);
  }
  double Uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 gen_;
};

// A number pair [a, b] of a distribution, checked.
std::array<double, 2> ReadPair(Reader* r, const std::string& key) {
  const json& v = r->Get(key);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    r->Fail(key, "must be a pair of numbers [a, b]");
  const std::array<double, 2> p{v[0].get<double>(), v[1].get<double>()};
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
    r->Fail(key, "must be finite");
  return p;
}

// The values of one random key over `n` samples.
std::vector<json> DrawKey(const json& spec, const std::string& key, int n,
                          std::uint64_t seed, const std::string& file,
                          const std::string& where) {
  Reader r(spec, file, where);
  const char* kinds[] = {"uniform", "log_uniform", "normal", "choice"};
  int given = 0;
  for (const char* k : kinds) given += r.Has(k);
  if (given != 1)
    r.Fail("", "must hold exactly one of uniform, log_uniform, normal, choice");
  Stream stream(seed, key);
  std::vector<json> values;
  if (r.Has("choice")) {
    const json& options = r.Get("choice");
    if (!options.is_array() || options.empty())
      r.Fail("choice", "must be a non-empty array of values");
    for (int j = 0; j < n; ++j) {
      const auto k = static_cast<size_t>(stream.Uniform() * options.size());
      values.push_back(options[std::min(k, options.size() - 1)]);
    }
  } else if (r.Has("normal")) {
    const auto [mean, sd] = ReadPair(&r, "normal");
    if (!(sd >= 0)) r.Fail("normal", "the standard deviation must be >= 0");
    for (int j = 0; j < n; ++j) {  // Box–Muller, the cosine branch
      const double u1 = 1.0 - stream.Uniform(), u2 = stream.Uniform();
      values.push_back(mean + sd * std::sqrt(-2.0 * std::log(u1)) *
                                  std::cos(2.0 * M_PI * u2));
    }
  } else {
    const bool log = r.Has("log_uniform");
    const char* name = log ? "log_uniform" : "uniform";
    const auto [a, b] = ReadPair(&r, name);
    if (!(a <= b)) r.Fail(name, "must be [a, b] with a <= b");
    if (log && !(a > 0)) r.Fail(name, "must be [a, b] with 0 < a <= b");
    for (int j = 0; j < n; ++j) {
      const double u = stream.Uniform();
      values.push_back(
          log ? std::exp(std::log(a) + (std::log(b) - std::log(a)) * u)
              : a + (b - a) * u);
    }
  }
  r.Finish();
  return values;
}

std::string Padded(size_t i, size_t count) {
  const std::string digits = std::to_string(count > 0 ? count - 1 : 0);
  std::string s = std::to_string(i);
  return std::string(digits.size() - std::min(digits.size(), s.size()), '0') +
         s;
}

void CheckKeyPath(const Reader& r, const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.' ||
      key.find("..") != std::string::npos)
    r.Fail(key, "must be a dotted key path like plant.stiffness_N_per_m");
  if (IsReservedKey(key))
    r.Fail(key,
           "names, runs, paper, experiment, description and sweep "
           "cannot be swept");
}

}  // namespace

std::vector<SweepPoint> ReadSweep(const json& sweep, const std::string& file,
                                  const std::string& where) {
  Reader r(sweep, file, where);
  if (!r.Has("grid") && !r.Has("random"))
    r.Fail("", "must hold a grid, a random block, or both");
  // The grid: keys in sorted order (json objects keep them sorted).
  std::vector<std::string> grid_keys;
  std::vector<std::vector<json>> grid_values;
  size_t grid_count = 1;
  if (r.Has("grid")) {
    const json& grid = r.Get("grid");
    Reader gr(grid, file, where + ".grid");
    if (grid.empty()) r.Fail("grid", "must hold at least one key path");
    for (const auto& item : grid.items()) {
      CheckKeyPath(gr, item.key());
      if (!item.value().is_array() || item.value().empty())
        gr.Fail(item.key(), "must be a non-empty array of values");
      grid_keys.push_back(item.key());
      grid_values.emplace_back(item.value().begin(), item.value().end());
      grid_count *= item.value().size();
      if (grid_count > kMaxPoints)
        r.Fail("grid", "gives more than " + std::to_string(kMaxPoints) +
                           " runs per run of the case");
      gr.Get(item.key());
    }
    gr.Finish();
  }
  // The random samples: each key its own stream.
  int n = 0;
  std::vector<std::string> random_keys;
  std::vector<std::vector<json>> random_values;
  if (r.Has("random")) {
    Reader rr(r.Get("random"), file, where + ".random");
    n = rr.Integer("n", 0, 1);
    if (!rr.Has("n")) rr.Fail("n", "required key is missing");
    if (static_cast<size_t>(n) * grid_count > kMaxPoints)
      rr.Fail("n", "with the grid gives more than " +
                       std::to_string(kMaxPoints) +
                       " runs per run of the case");
    const json& seed_value = rr.Get("seed");
    if (!seed_value.is_number_unsigned())
      rr.Fail("seed", "must be an integer >= 0");
    const std::uint64_t seed = seed_value.get<std::uint64_t>();
    const json& keys = rr.Get("keys");
    if (!keys.is_object() || keys.empty())
      rr.Fail("keys", "must be an object of key paths and distributions");
    Reader kr(keys, file, where + ".random.keys");
    for (const auto& item : keys.items()) {
      CheckKeyPath(kr, item.key());
      if (std::find(grid_keys.begin(), grid_keys.end(), item.key()) !=
          grid_keys.end())
        kr.Fail(item.key(), "is swept by the grid already");
      random_keys.push_back(item.key());
      random_values.push_back(DrawKey(item.value(), item.key(), n, seed, file,
                                      where + ".random.keys." + item.key()));
      kr.Get(item.key());
    }
    kr.Finish();
    rr.Finish();
  }
  r.Finish();
  std::vector<SweepPoint> points;
  const size_t samples = n > 0 ? static_cast<size_t>(n) : 1;
  for (size_t g = 0; g < grid_count; ++g) {
    // Mixed radix, the last key fastest.
    std::vector<size_t> index(grid_keys.size());
    for (size_t k = grid_keys.size(), rest = g; k-- > 0;) {
      index[k] = rest % grid_values[k].size();
      rest /= grid_values[k].size();
    }
    for (size_t j = 0; j < samples; ++j) {
      SweepPoint p;
      if (!grid_keys.empty()) p.suffix = "g" + Padded(g, grid_count);
      if (n > 0)
        p.suffix += (p.suffix.empty() ? "r" : "-r") + Padded(j, samples);
      for (size_t k = 0; k < grid_keys.size(); ++k)
        p.values[grid_keys[k]] = grid_values[k][index[k]];
      for (size_t k = 0; k < random_keys.size(); ++k)
        p.values[random_keys[k]] = random_values[k][j];
      points.push_back(std::move(p));
    }
  }
  return points;
}

void SetKeyPath(json* config, const std::string& path, const json& value,
                const std::string& file, const std::string& where) {
  auto fail = [&](const std::string& rule) {
    throw ConfigError(file + ": " + where + ": sweep key " + path + ": " +
                      rule);
  };
  json* node = config;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string seg = path.substr(start, dot - start);
    if (seg.empty()) fail("has an empty segment");
    const bool last = dot == std::string::npos;
    json* next = nullptr;
    if (node->is_array()) {
      if (seg.find_first_not_of("0123456789") != std::string::npos ||
          seg.size() > 9)
        fail("segment " + seg + " must index the array there");
      const size_t i = std::stoul(seg);
      if (i >= node->size())
        fail("index " + seg + " is beyond the array's " +
             std::to_string(node->size()) + " elements");
      next = &(*node)[i];
    } else if (node->is_object()) {
      if (last || node->contains(seg))
        next = &(*node)[seg];
      else
        next = &((*node)[seg] = json::object());
    } else {
      fail("goes through " + seg +
           ", but the value before it is neither "
           "an object nor an array");
    }
    if (last) {
      *next = value;
      return;
    }
    node = next;
    start = dot + 1;
  }
}

}  // namespace mfstudy::study
