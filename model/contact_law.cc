#include "model/contact_law.h"

namespace mfstudy::model {

std::string_view ToString(ContactLaw law) {
  switch (law) {
    case ContactLaw::kLinear:
      return "linear";
    case ContactLaw::kKelvinVoigt:
      return "kelvin_voigt";
    case ContactLaw::kHuntCrossley:
      return "hunt_crossley";
  }
  return "unknown";
}

std::optional<ContactLaw> ParseContactLaw(std::string_view name) {
  for (ContactLaw law : kContactLaws)
    if (ToString(law) == name) return law;
  return std::nullopt;
}

std::string ContactLawNameList() {
  std::string list;
  for (ContactLaw law : kContactLaws)
    list += (list.empty() ? "" : ", ") + std::string(ToString(law));
  return list;
}

bool IsDamped(ContactLaw law) {
  switch (law) {
    case ContactLaw::kLinear:
      return false;
    case ContactLaw::kKelvinVoigt:
    case ContactLaw::kHuntCrossley:
      return true;
  }
  return false;
}

bool ContactParams::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  // Bounds far beyond any material (foam is about 1e2 N/m), narrow enough
  // that forces and the controller's division by k_f stay finite.
  if (!(stiffness_N_per_m >= 1) || !(stiffness_N_per_m <= 1e12))
    return fail("stiffness_N_per_m: must be >= 1 and <= 1e12");
  if (!(damping_Ns_per_m >= 0) || !(damping_Ns_per_m <= 1e9))
    return fail("damping_Ns_per_m: must be >= 0 and <= 1e9");
  if (!(exponent > 0) || !std::isfinite(exponent))
    return fail("exponent: must be > 0 and finite");
  if (!(friction_coefficient >= 0) || !std::isfinite(friction_coefficient))
    return fail("friction_coefficient: must be >= 0 and finite");
  if (!(friction_regularization_m_per_s > 0) ||
      !std::isfinite(friction_regularization_m_per_s))
    return fail("friction_regularization_m_per_s: must be > 0 and finite");
  return true;
}

double CalcNormalForce(const ContactParams& p, double depth, double rate) {
  return CalcLawForce(p.law, p.stiffness_N_per_m, p.damping_Ns_per_m,
                      p.exponent, depth, rate);
}

}  // namespace mfstudy::model
