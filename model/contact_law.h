#pragma once

#include <Eigen/Core>
#include <vector>

// The contact laws of the penalty contact, in one place: the plant computes
// its force with them and `mfstudy identify` fits them (the same expression,
// templated on the scalar so that Ceres can differentiate it).
//
// clang-format off
//   law            normal force, δ > 0 in contact (0 for δ ≤ 0)     parameters
//   linear         F_n = k δ                        (the paper)      k
//   kelvin_voigt   F_n = max(0, k δ + c δ̇)                           k, c
//   hunt_crossley  F_n = max(0, k δⁿ + c δⁿ δ̇)      (k in N/mⁿ)      k, c, n
// clang-format on
//
// Adding a law: a value of ContactLaw, its name in kContactLawNames, its case
// in CalcLawForce; -Wswitch then names the other places (identify's
// parametrisation), docs/architecture.md walks through it.

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace mfstudy::model {

/// The Hunt–Crossley exponents an online estimate or an offline fit of a log
/// may take: softer than a spring's square root or stiffer than a cube is no
/// contact these laws describe.
inline constexpr double kMinHuntCrossleyExponent = 0.5;
inline constexpr double kMaxHuntCrossleyExponent = 3.0;
/// The contact stiffnesses k_f a controller may be given or estimate [N/m].
inline constexpr double kMinKf_N_per_m = 1.0;
inline constexpr double kMaxKf_N_per_m = 1e12;

enum class ContactLaw { kLinear, kKelvinVoigt, kHuntCrossley };

/// Every law, in the order of the enum; the names are the study files' and
/// the CLI's spelling.
inline constexpr std::array<ContactLaw, 3> kContactLaws = {
    ContactLaw::kLinear, ContactLaw::kKelvinVoigt, ContactLaw::kHuntCrossley};

std::string_view ToString(ContactLaw law);

/// The law named `name` (as ToString spells it); nullopt for any other name.
std::optional<ContactLaw> ParseContactLaw(std::string_view name);

/// "linear", "kelvin_voigt", "hunt_crossley": for messages.
std::string ContactLawNameList();

/// Whether the law has a damping term (needs the depth rate).
bool IsDamped(ContactLaw law);

/// The law's normal force at depth δ [m] and rate δ̇ [m/s] for stiffness k,
/// damping c and exponent n (used by Hunt–Crossley only); 0 for δ ≤ 0.
template <typename T>
T CalcLawForce(ContactLaw law, const T& k, const T& c, const T& n,
               const T& depth, const T& rate) {
  using std::max;
  using std::pow;
  if (!(depth > T(0))) return T(0);
  switch (law) {
    case ContactLaw::kLinear:
      return k * depth;
    case ContactLaw::kKelvinVoigt:
      // A penalty contact pushes only: the damper may not pull the tool in.
      return max(T(0), k * depth + c * rate);
    case ContactLaw::kHuntCrossley: {
      const T dn = pow(depth, n);
      return max(T(0), k * dn + c * dn * rate);
    }
  }
  return T(0);
}

/// The penalty contact's parameters, with optional regularised Coulomb
/// friction F_t = −μ F_n v_t / √(|v_t|² + v_ε²), v_t the tool's sliding
/// velocity (smooth below v_ε, so the integrator sees a smooth force).
/// From `t_s` on, the stiffness moves to `stiffness_N_per_m`, linearly over
/// `ramp_s` (0: a step).
struct StiffnessChange {
  double t_s{};
  double stiffness_N_per_m{};
  double ramp_s{0};
};

/// Inside the world box [min_W, max_W] the material has its own stiffness
/// (a soft pad on a hard table, two materials along a path).
struct StiffnessRegion {
  Eigen::Vector3d min_W{Eigen::Vector3d::Zero()},
      max_W{Eigen::Vector3d::Zero()};
  double stiffness_N_per_m{};
};

struct ContactParams {
  ContactLaw law{ContactLaw::kKelvinVoigt};
  /// The stiffness at t = 0 outside every region.
  double stiffness_N_per_m{1000.0};
  /// Changes in time, in order of t_s, each from the stiffness before it.
  std::vector<StiffnessChange> stiffness_schedule;
  /// The first region containing the contact point sets the stiffness there,
  /// whatever the schedule.
  std::vector<StiffnessRegion> stiffness_regions;
  double damping_Ns_per_m{0.0};
  /// n of Hunt–Crossley.
  double exponent{1.5};
  /// μ.
  double friction_coefficient{0.0};
  /// v_ε [m/s].
  double friction_regularization_m_per_s{1e-3};

  /// Ceres-style check, used by the study reader and by the plant: false with
  /// "key: rule" in *error (the study file's key) when a value is out of range.
  bool IsValid(std::string* error) const;
};

/// The stiffness at time t of the material at the contact point p_W.
double CalcStiffness(const ContactParams& params, double t_s,
                     const Eigen::Vector3d& p_W);

/// The normal force of the parameters' law at depth δ [m] and rate δ̇ [m/s],
/// with stiffness k.
double CalcNormalForce(const ContactParams& params, double stiffness_N_per_m,
                       double depth_m, double depth_rate_m_per_s);

/// The law's tangent stiffness ∂F_n/∂δ at depth δ > 0 and rest (δ̇ = 0)
/// [N/m]: k for the linear and Kelvin–Voigt laws, n k δⁿ⁻¹ for Hunt–Crossley;
/// 0 for δ ≤ 0. What a linear force model of the controller should use there.
double CalcTangentStiffness(const ContactParams& params,
                            double stiffness_N_per_m, double depth_m);

}  // namespace mfstudy::model
