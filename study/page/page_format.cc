#include <sys/utsname.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "study/page/page_parts.h"

namespace mfstudy::study::page {

using nlohmann::json;

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Format(const json& v) {
  if (v.is_null() || (v.is_number_float() && !std::isfinite(v.get<double>())))
    return "–";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    return buf;
  }
  if (v.is_string()) return Escape(v.get<std::string>());
  return Escape(v.dump());
}

std::string Machine() {
  utsname u{};
  if (uname(&u) != 0) return "unknown";
  return std::string(u.sysname) + " " + u.release + " " + u.machine;
}

const char* const kStyle =
    "body{font-family:'DejaVu Sans',sans-serif;margin:2em;max-width:1400px;"
    "color:#222}\n"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
    "padding:3px 8px;text-align:right}th{background:#f3f3f3}"
    "td:first-child{text-align:left}\n"
    ".reproduced{color:#1a7f37;font-weight:bold}.deviates{color:#b35900;"
    "font-weight:bold}\n"
    ".figs{display:flex;flex-wrap:wrap}.figs figure{width:640px;margin:4px}"
    ".figs img{width:640px;border:1px solid #ddd}"
    ".figs figcaption{font-size:0.85em;color:#444}\n"
    ".wide{overflow-x:auto}\n";

namespace {

// The keys of holder[objects] in the study file's order, holder[order]
// (results.json's `case_order`, a case's `run_order`): JSON objects keep none.
std::vector<std::string> InFileOrder(const json& holder, const char* order,
                                     const char* objects) {
  if (holder.contains(order))
    return holder[order].get<std::vector<std::string>>();
  std::vector<std::string> names;
  for (const auto& item : holder.at(objects).items())
    names.push_back(item.key());
  return names;
}

}  // namespace

std::vector<std::string> CaseOrder(const json& results) {
  return InFileOrder(results, "case_order", "cases");
}

std::vector<std::string> RunOrder(const json& cs) {
  return InFileOrder(cs, "run_order", "runs");
}

std::string Join(const std::vector<std::string>& texts,
                 const std::string& separator) {
  std::string out;
  for (const std::string& t : texts)
    out += (out.empty() ? "" : separator) + Format(json(t));
  return out;
}

CaseResults ReadCaseResults(const json& cs) {
  CaseResults runs;
  for (const auto& [name, run] : cs.at("runs").items()) {
    try {
      runs[name] = RunResultFromJson(run);
    } catch (const std::exception& e) {
      throw std::runtime_error("run " + name + ": " + e.what());
    }
  }
  return runs;
}

}  // namespace mfstudy::study::page
