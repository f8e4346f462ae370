#pragma once

// The strict JSON object reader behind every study-file block: each key read
// is remembered and Finish() rejects the rest; every message names the file,
// the key path, the value and the rule (ConfigError).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "study/config/config_error.h"

namespace mfstudy::study::internal {

using json = nlohmann::json;

inline constexpr const char* kNameRule =
    "must be a name of 1 to 64 characters from A-Z, a-z, 0-9, '_' and '-', "
    "starting with a letter or a digit";

/// Whether `s` follows kNameRule.
inline bool IsIdentifier(const std::string& s) {
  auto alnum = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
           (c >= '0' && c <= '9');
  };
  if (s.empty() || s.size() > 64 || !alnum(s[0])) return false;
  return std::all_of(s.begin(), s.end(),
                     [&](char c) { return alnum(c) || c == '_' || c == '-'; });
}

// Reads one JSON object strictly: every key read is remembered, Finish()
// rejects the rest. Messages carry file, key path, value and rule.
class Reader {
 public:
  Reader(const json& j, std::string file, std::string where)
      : j_(j), file_(std::move(file)), where_(std::move(where)) {
    if (!j_.is_object()) Fail("", "must be a JSON object");
  }

  [[noreturn]] void Fail(const std::string& key,
                         const std::string& rule) const {
    std::ostringstream msg;
    msg << file_ << ": " << Excerpt(Path(key));
    if (!key.empty() && j_.contains(key))
      msg << " = " << Excerpt(j_.at(key).dump());
    msg << ": " << rule;
    throw ConfigError(msg.str());
  }

  /// At most the first 60 bytes of `s` (cut at a UTF-8 character boundary)
  /// and its length, when it is longer than 80: a message quotes a value,
  /// it does not repeat a 100 KB one.
  static std::string Excerpt(const std::string& s) {
    if (s.size() <= 80) return s;
    size_t end = 60;
    while (end > 0 && (static_cast<unsigned char>(s[end]) & 0xC0) == 0x80)
      --end;
    return s.substr(0, end) + "… (" + std::to_string(s.size()) + " bytes)";
  }

  std::string Path(const std::string& key) const {
    return key.empty() ? where_ : (where_.empty() ? key : where_ + "." + key);
  }
  bool Has(const std::string& key) const { return j_.contains(key); }

  const json& Get(const std::string& key) {
    seen_.insert(key);
    if (!j_.contains(key)) Fail(key, "required key is missing");
    return j_.at(key);
  }

  double Number(const std::string& key,
                std::optional<double> fallback = std::nullopt) {
    if (!Has(key)) {
      seen_.insert(key);
      if (fallback) return *fallback;
      Fail(key, "required key is missing");
    }
    const json& v = Get(key);
    if (!v.is_number()) Fail(key, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(key, "must be finite");
    return x;
  }
  double Positive(const std::string& key,
                  std::optional<double> fallback = std::nullopt) {
    const double x = Number(key, fallback);
    if (!(x > 0)) Fail(key, "must be > 0");
    return x;
  }
  double NonNegative(const std::string& key,
                     std::optional<double> fallback = std::nullopt) {
    const double x = Number(key, fallback);
    if (!(x >= 0)) Fail(key, "must be >= 0");
    return x;
  }
  int Integer(const std::string& key, int fallback,
              int min_value = std::numeric_limits<int>::min()) {
    if (!Has(key)) {
      seen_.insert(key);
      return fallback;
    }
    const json& v = Get(key);
    if (!v.is_number_integer()) Fail(key, "must be an integer");
    const long long x = v.get<long long>();
    if (x < min_value || x > std::numeric_limits<int>::max()) {
      Fail(key, min_value == std::numeric_limits<int>::min()
                    ? std::string("must be an integer that fits in 32 bits")
                    : "must be an integer >= " + std::to_string(min_value));
    }
    return static_cast<int>(x);
  }
  /// One of `values`, spelled as ToString(value) spells it (found by ADL):
  /// the enum's own names are the file format, so there is no second table.
  template <typename E, size_t N>
  E Enum(const std::string& key, std::optional<std::common_type_t<E>> fallback,
         const std::array<E, N>& values) {
    std::vector<std::string> names;
    for (E v : values) names.emplace_back(ToString(v));
    const std::string s =
        String(key,
               fallback ? std::optional<std::string>(ToString(*fallback))
                        : std::nullopt,
               names);
    for (E v : values)
      if (ToString(v) == s) return v;
    Fail(key, "unknown value");
  }
  /// A study, case or run name: it becomes part of file names and nothing
  /// else, so it is an identifier (kNameRule).
  std::string Name(const std::string& key) {
    const std::string s = String(key);
    if (!IsIdentifier(s)) Fail(key, kNameRule);
    return s;
  }
  /// Turns a Ceres-style IsValid's "key: rule" into this block's error.
  void Require(bool ok, const std::string& error) const {
    if (ok) return;
    const size_t colon = error.find(": ");
    if (colon == std::string::npos) Fail("", error);
    Fail(error.substr(0, colon), error.substr(colon + 2));
  }
  std::string String(const std::string& key,
                     std::optional<std::string> fallback = std::nullopt,
                     const std::vector<std::string>& allowed = {}) {
    std::string s;
    if (!Has(key)) {
      seen_.insert(key);
      if (!fallback) Fail(key, "required key is missing");
      s = *fallback;
    } else {
      const json& v = Get(key);
      if (!v.is_string()) Fail(key, "must be a string");
      s = v.get<std::string>();
    }
    if (!allowed.empty() &&
        std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed)
        list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
      Fail(key, "must be one of " + list);
    }
    return s;
  }
  Eigen::VectorXd Vector(
      const std::string& key, int size,
      std::optional<Eigen::VectorXd> fallback = std::nullopt) {
    if (!Has(key)) {
      seen_.insert(key);
      if (fallback) return *fallback;
      Fail(key, "required key is missing");
    }
    const json& v = Get(key);
    if (!v.is_array() || static_cast<int>(v.size()) != size)
      Fail(key, "must be an array of " + std::to_string(size) + " numbers");
    Eigen::VectorXd out(size);
    for (int i = 0; i < size; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        Fail(key,
             "must be an array of " + std::to_string(size) + " finite numbers");
      out[i] = v[i].get<double>();
    }
    return out;
  }
  bool Bool(const std::string& key, bool fallback) {
    if (!Has(key)) {
      seen_.insert(key);
      return fallback;
    }
    const json& v = Get(key);
    if (!v.is_boolean()) Fail(key, "must be true or false");
    return v.get<bool>();
  }
  Reader Object(const std::string& key) {
    static const json kEmpty = json::object();
    seen_.insert(key);
    return Reader(Has(key) ? j_.at(key) : kEmpty, file_, Path(key));
  }
  void Finish() const {
    for (const auto& item : j_.items()) {
      if (!seen_.count(item.key())) Fail(item.key(), "unknown key");
    }
  }
  const std::string& file() const { return file_; }
  /// A file named by the study: absolute, or resolved against the folder of
  /// the study file.
  std::string FilePath(const std::string& key) {
    const std::filesystem::path p(String(key));
    if (p.is_absolute()) return p.string();
    return (std::filesystem::path(file_).parent_path() / p)
        .lexically_normal()
        .string();
  }

 private:
  const json& j_;
  std::string file_, where_;
  std::set<std::string> seen_;
};

}  // namespace mfstudy::study::internal
