#include "model/contact_law.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  double t = -std::numeric_limits<double>::infinity();
  for (const StiffnessChange& c : stiffness_schedule) {
    if (!(c.stiffness_N_per_m >= 1) || !(c.stiffness_N_per_m <= 1e12))
      return fail(
          "stiffness_schedule: stiffness_N_per_m must be >= 1 and <= 1e12");
    if (!(c.t_s >= 0) || !std::isfinite(c.t_s) || !(c.t_s >= t))
      return fail("stiffness_schedule: t_s must be finite, >= 0 and in order");
    if (!(c.ramp_s >= 0) || !std::isfinite(c.ramp_s))
      return fail("stiffness_schedule: ramp_s must be >= 0 and finite");
    t = c.t_s;
  }
  for (const StiffnessRegion& r : stiffness_regions) {
    if (!(r.stiffness_N_per_m >= 1) || !(r.stiffness_N_per_m <= 1e12))
      return fail(
          "stiffness_regions: stiffness_N_per_m must be >= 1 and <= 1e12");
    if (!r.min_W.allFinite() || !r.max_W.allFinite() ||
        !(r.min_W.array() <= r.max_W.array()).all())
      return fail("stiffness_regions: min_m must be <= max_m, finite");
  }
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

double CalcStiffness(const ContactParams& p, double t_s,
                     const Eigen::Vector3d& p_W) {
  for (const StiffnessRegion& r : p.stiffness_regions)
    if ((p_W.array() >= r.min_W.array()).all() &&
        (p_W.array() <= r.max_W.array()).all())
      return r.stiffness_N_per_m;
  double k = p.stiffness_N_per_m;
  for (const StiffnessChange& c : p.stiffness_schedule) {
    if (t_s < c.t_s) break;
    const double done =
        c.ramp_s > 0 ? std::min(1.0, (t_s - c.t_s) / c.ramp_s) : 1.0;
    k += done * (c.stiffness_N_per_m - k);
  }
  return k;
}

double CalcNormalForce(const ContactParams& p, double k, double depth,
                       double rate) {
  return CalcLawForce(p.law, k, p.damping_Ns_per_m, p.exponent, depth, rate);
}

double CalcTangentStiffness(const ContactParams& p, double k, double depth) {
  if (!(depth > 0)) return 0.0;
  if (p.law != ContactLaw::kHuntCrossley) return k;
  return p.exponent * k * std::pow(depth, p.exponent - 1);
}

}  // namespace mfstudy::model
