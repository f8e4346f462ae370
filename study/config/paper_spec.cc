#include "study/config/paper_spec.h"

#include <algorithm>
#include <regex>

#include "study/config/json_reader.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;
using Kind = PaperExpression::Kind;

// The arguments of "fn(a, b, …)", trimmed.
std::vector<std::string> SplitArguments(const std::string& rest) {
  std::vector<std::string> args;
  size_t start = 0;
  for (size_t i = 0; i <= rest.size(); ++i) {
    if (i == rest.size() || rest[i] == ',') {
      std::string a = rest.substr(start, i - start);
      a.erase(0, a.find_first_not_of(' '));
      a.erase(a.find_last_not_of(' ') + 1);
      args.push_back(a);
      start = i + 1;
    }
  }
  return args;
}

bool ParseExpression(const std::string& s, PaperExpression* e) {
  static const std::regex call(R"(^\s*(\w+)\s*\((.*)\)\s*$)");
  static const std::regex path(R"(^\s*([\w-]+)\.(\w+)\s*$)");
  std::smatch m;
  if (std::regex_match(s, m, call)) {
    const std::string fn = m[1];
    e->args = SplitArguments(m[2]);
    if (fn == "reduction") {
      e->kind = Kind::kReduction;
      return e->args.size() == 2;
    }
    if (fn == "exceeds" || fn == "reaches") {
      e->kind = fn == "exceeds" ? Kind::kExceeds : Kind::kReaches;
      return e->args.size() == 3;
    }
    if (fn == "keeps_bounds" || fn == "status") {
      e->kind = fn == "status" ? Kind::kStatus : Kind::kKeepsBounds;
      return e->args.size() == 1;
    }
    return false;
  }
  if (std::regex_match(s, m, path)) {
    e->kind = Kind::kMetric;
    e->args = {s};
    return true;
  }
  return false;
}

bool IsJointBoundCall(Kind kind) {
  return kind == Kind::kExceeds || kind == Kind::kReaches;
}

// A status entry's `reasons`: reason kinds, each once.
std::vector<ReasonKind> ReadReasonKinds(internal::Reader* r) {
  const json& list = r->Get("reasons");
  std::vector<ReasonKind> kinds;
  std::string names;
  for (ReasonKind k : kReasonKinds)
    names += (names.empty() ? "" : ", ") + std::string(ToString(k));
  if (!list.is_array() || list.empty())
    r->Fail("reasons", "must be a non-empty list of reason kinds (" + names +
                           ")");
  for (const json& name : list) {
    const std::optional<ReasonKind> k =
        name.is_string() ? ParseReasonKind(name.get<std::string>())
                         : std::nullopt;
    if (!k) r->Fail("reasons", "each must be one of " + names);
    if (std::find(kinds.begin(), kinds.end(), *k) != kinds.end())
      r->Fail("reasons", "names " + name.get<std::string>() + " twice");
    kinds.push_back(*k);
  }
  return kinds;
}

}  // namespace


std::vector<std::string> PaperExpression::Runs() const {
  std::vector<std::string> runs;
  switch (kind) {
    case Kind::kMetric:
    case Kind::kReduction:
      for (const std::string& a : args)
        runs.push_back(a.substr(0, a.find('.')));
      break;
    case Kind::kExceeds:
    case Kind::kReaches:
    case Kind::kKeepsBounds:
    case Kind::kStatus:
      runs.push_back(args[0]);
      break;
  }
  return runs;
}

PaperSpec ReadPaperSpec(const json& spec,
                        const std::vector<std::string>& run_names,
                        const std::string& file, const std::string& where) {
  if (!spec.is_array())
    throw ConfigError(file + ": " + where +
                      ".paper: must be an array of figures");
  PaperSpec out;
  for (size_t i = 0; i < spec.size(); ++i) {
    internal::Reader r(spec[i], file,
                       where + ".paper[" + std::to_string(i) + "]");
    PaperEntry entry;
    entry.figure = r.String("figure");
    entry.paper = r.Get("paper");
    const std::string ours = r.String("ours");
    entry.tolerance = r.NonNegative("tolerance", entry.tolerance);
    if (r.Has("note")) entry.note = r.String("note");
    if (r.Has("source")) entry.source = r.String("source");
    PaperExpression& e = entry.ours;
    if (!ParseExpression(ours, &e))
      r.Fail("ours", "not an expression (docs/studies.md, the paper block)");
    if (e.kind == Kind::kStatus) {
      if (!entry.paper.is_string() ||
          !ParseRunStatus(entry.paper.get<std::string>()))
        r.Fail("paper", "must be \"ok\", \"degraded\" or \"failed\" for "
                        "status(RUN)");
      if (r.Has("reasons")) entry.reasons = ReadReasonKinds(&r);
    } else if (!entry.paper.is_number() && !entry.paper.is_boolean()) {
      r.Fail("paper", "must be a number or true/false");
    }
    r.Finish();
    if (IsJointBoundCall(e.kind) &&
        (!ParseJointBound(e.args[2]) ||
         e.args[1].empty() ||
         e.args[1].find_first_not_of("0123456789") != std::string::npos)) {
      r.Fail("ours", "expects (RUN, JOINT number, BOUND)");
    }
    for (const std::string& run : e.Runs()) {
      if (std::find(run_names.begin(), run_names.end(), run) == run_names.end())
        r.Fail("ours", "no run named \"" + run + "\" in this case");
    }
    if (e.kind == Kind::kMetric || e.kind == Kind::kReduction) {
      for (const std::string& a : e.args) {
        const std::string metric = a.substr(a.find('.') + 1);
        if (!ParseScalarMetric(metric))
          r.Fail("ours", "no metric named \"" + metric +
                             "\" (docs/outputs.md lists them)");
      }
    }
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace mfstudy::study
