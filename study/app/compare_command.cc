#include "study/app/compare_command.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include "study/app/publish.h"
#include "study/page/html_page.h"

namespace mfstudy::study {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Numeric leaves under `prefix`, keys dotted; arrays by their length. Wall
// times are the machine's, not the run's: left out.
void FlattenNumbers(const json& j, const std::string& prefix,
                    std::map<std::string, json>* out) {
  if (j.is_object()) {
    for (const auto& item : j.items()) {
      if (item.key().size() >= 6 &&
          item.key().compare(item.key().size() - 6, 6, "wall_s") == 0)
        continue;
      FlattenNumbers(item.value(),
                     prefix.empty() ? item.key() : prefix + "." + item.key(),
                     out);
    }
  } else if (j.is_array()) {
    (*out)[prefix + ".count"] = j.size();
  } else if (j.is_number() || j.is_null() || j.is_boolean()) {
    (*out)[prefix] = j;
  }
}

// The study's case order, then its runs' order, where results.json has them.
std::vector<std::string> OrderOf(const json& j, const char* order_key,
                                 const json& object) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  if (j.contains(order_key) && j[order_key].is_array())
    for (const json& n : j[order_key])
      if (n.is_string() && object.contains(n.get<std::string>()) &&
          seen.insert(n.get<std::string>()).second)
        names.push_back(n);
  for (const auto& item : object.items())
    if (seen.insert(item.key()).second) names.push_back(item.key());
  return names;
}

json CompareMetrics(const json& a, const json& b) {
  std::map<std::string, json> fa, fb;
  FlattenNumbers(a, "", &fa);
  FlattenNumbers(b, "", &fb);
  std::set<std::string> keys;
  for (const auto& [k, v] : fa) keys.insert(k);
  for (const auto& [k, v] : fb) keys.insert(k);
  json rows = json::array();
  for (const std::string& k : keys) {
    const json va = fa.count(k) ? fa[k] : json(),
               vb = fb.count(k) ? fb[k] : json();
    json row = {{"metric", k},
                {"a", va},
                {"b", vb},
                {"delta", nullptr},
                {"relative", nullptr},
                {"differs", va != vb}};
    if (va.is_number() && vb.is_number()) {
      const double x = va.get<double>(), y = vb.get<double>();
      row["delta"] = y - x;
      if (x != 0) row["relative"] = (y - x) / std::abs(x);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

json ComparePaperRows(const std::string& case_name, const json& ca,
                      const json& cb) {
  json rows = json::array();
  if (!ca.contains("comparison") || !cb.contains("comparison")) return rows;
  for (const json& ra : ca["comparison"]) {
    for (const json& rb : cb["comparison"]) {
      if (!ra.is_object() || !rb.is_object() ||
          ra.value("figure", json()) != rb.value("figure", json()))
        continue;
      rows.push_back({{"case", case_name},
                      {"figure", ra.value("figure", json())},
                      {"ours_a", ra.value("ours", json())},
                      {"ours_b", rb.value("ours", json())},
                      {"verdict_a", ra.value("verdict", json())},
                      {"verdict_b", rb.value("verdict", json())},
                      {"changed", ra.value("verdict", json()) !=
                                      rb.value("verdict", json())}});
    }
  }
  return rows;
}

}  // namespace

json CompareResults(const json& a, const json& b) {
  json out = {{"a", {{"study", a.value("study", json())}}},
              {"b", {{"study", b.value("study", json())}}},
              {"runs", json::array()},
              {"only_in_a", json::array()},
              {"only_in_b", json::array()},
              {"paper", json::array()}};
  int status_changes = 0, paper_changes = 0, matched = 0;
  for (const std::string& c : OrderOf(a, "case_order", a["cases"])) {
    const json& ca = a["cases"][c];
    const bool in_b = b["cases"].contains(c);
    for (const std::string& r : OrderOf(ca, "run_order", ca["runs"])) {
      const json& ra = ca["runs"][r];
      if (!in_b || !b["cases"][c]["runs"].contains(r)) {
        out["only_in_a"].push_back(c + "/" + r);
        continue;
      }
      const json& rb = b["cases"][c]["runs"][r];
      const json sa = ra.value("status", json()),
                 sb = rb.value("status", json());
      status_changes += sa != sb;
      ++matched;
      out["runs"].push_back(
          {{"case", c},
           {"run", r},
           {"status_a", sa},
           {"status_b", sb},
           // Outputs from before a second engine existed ran on Simbody.
           {"engine_a", ra.value("engine", "simbody")},
           {"engine_b", rb.value("engine", "simbody")},
           {"status_changed", sa != sb},
           {"reasons_a", ra.value("reasons", json::array())},
           {"reasons_b", rb.value("reasons", json::array())},
           {"metrics", CompareMetrics(ra.value("metrics", json::object()),
                                      rb.value("metrics", json::object()))}});
    }
    if (in_b) {
      for (json& row : ComparePaperRows(c, ca, b["cases"][c])) {
        paper_changes += row["changed"].get<bool>();
        out["paper"].push_back(std::move(row));
      }
    }
  }
  for (const std::string& c : OrderOf(b, "case_order", b["cases"])) {
    const json& cb = b["cases"][c];
    for (const std::string& r : OrderOf(cb, "run_order", cb["runs"]))
      if (!a["cases"].contains(c) || !a["cases"][c]["runs"].contains(r))
        out["only_in_b"].push_back(c + "/" + r);
  }
  out["summary"] = {{"matched_runs", matched},
                    {"status_changes", status_changes},
                    {"paper_verdict_changes", paper_changes},
                    {"only_in_a", out["only_in_a"].size()},
                    {"only_in_b", out["only_in_b"].size()}};
  return out;
}

json RunCompare(const CompareCommandOptions& options) {
  const fs::path a = ResolveOutputPath(options.a_dir),
                 b = ResolveOutputPath(options.b_dir),
                 target = ResolveOutputPath(options.out_dir);
  if (target == a || target == b)
    throw std::invalid_argument("--out " + target.string() +
                                ": is one of the outputs compared");
  json comparison = CompareResults(ReadOutputResults(a), ReadOutputResults(b));
  comparison["a"]["dir"] = a.string();
  comparison["b"]["dir"] = b.string();
  CheckOutputTarget(target);
  const fs::path tmp = MakeStagingDirectory(target);
  try {
    {
      std::ofstream out(tmp / "compare.json");
      out << comparison.dump(2) << '\n';
      out.close();
      if (!out)
        throw std::runtime_error((tmp / "compare.json").string() +
                                 ": cannot write (disk full?)");
    }
    WriteCompareHtml(comparison, (tmp / "index.html").string());
    PublishDirectory(tmp, target);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  return comparison;
}

}  // namespace mfstudy::study
