#include "study/config/experiment_spec.h"

#include <array>

#include "study/config/json_reader.h"

namespace mfstudy::study {
namespace {

using nlohmann::json;

// A non-empty array of numbers, each accepted by `ok` (whose rule is `rule`).
template <typename Ok>
std::vector<double> ReadNumbers(internal::Reader* r, const std::string& key,
                                Ok ok, const std::string& rule) {
  const json& a = r->Get(key);
  if (!a.is_array() || a.empty())
    r->Fail(key, "must be a non-empty array of numbers " + rule);
  std::vector<double> out;
  for (const json& x : a) {
    if (!x.is_number() || !ok(x.get<double>()))
      r->Fail(key, "entries must be numbers " + rule);
    out.push_back(x.get<double>());
  }
  return out;
}

}  // namespace

std::string_view ToString(ExperimentType type) {
  switch (type) {
    case ExperimentType::kIdentifyThenControl:
      return "identify_then_control";
    case ExperimentType::kIdentificationAccuracy:
      return "identification_accuracy";
  }
  return "unknown";
}

std::string_view ToString(Excitation excitation) {
  switch (excitation) {
    case Excitation::kConstant:
      return "constant";
    case Excitation::kSinusoidal:
      return "sinusoidal";
  }
  return "unknown";
}

ExperimentSpec ReadExperimentSpec(const json& spec, const std::string& file,
                                  const std::string& where) {
  constexpr std::array<ExperimentType, 2> kTypes = {
      ExperimentType::kIdentifyThenControl,
      ExperimentType::kIdentificationAccuracy};
  constexpr std::array<Excitation, 2> kExcitations = {Excitation::kConstant,
                                                      Excitation::kSinusoidal};
  internal::Reader r(spec, file, where + ".experiment");
  ExperimentSpec out;
  out.type = r.Enum<ExperimentType>("type", std::nullopt, kTypes);
  out.law = r.Enum("model", out.law, model::kContactLaws);
  switch (out.type) {
    case ExperimentType::kIdentifyThenControl:
      out.factors = ReadNumbers(
          &r, "factors", [](double x) { return x > 0; }, "> 0");
      break;
    case ExperimentType::kIdentificationAccuracy:
      out.noise_levels_N = ReadNumbers(
          &r, "noise_levels_N", [](double x) { return x >= 0; }, ">= 0");
      if (r.Has("excitations")) {
        const json& ex = r.Get("excitations");
        if (!ex.is_array() || ex.empty())
          r.Fail("excitations", "must be a non-empty array");
        out.excitations.clear();
        for (const json& x : ex) {
          auto it = std::find_if(
              kExcitations.begin(), kExcitations.end(),
              [&](Excitation e) { return x == std::string(ToString(e)); });
          if (it == kExcitations.end())
            r.Fail("excitations",
                   "entries must be \"constant\" or \"sinusoidal\"");
          out.excitations.push_back(*it);
        }
      }
      if (!r.Has("trials")) r.Fail("trials", "required key is missing");
      out.trials = r.Integer("trials", 0, 2);
      out.force_amplitude =
          r.NonNegative("force_amplitude", out.force_amplitude);
      out.force_omega_rad_per_s =
          r.NonNegative("force_omega_rad_per_s", out.force_omega_rad_per_s);
      break;
  }
  r.Finish();
  return out;
}

}  // namespace mfstudy::study
