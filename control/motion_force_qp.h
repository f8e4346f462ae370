#pragma once

// The velocity-level motion-force QP of Xu et al., "Dynamic Neural Networks
// for Motion-Force Control of Redundant Manipulators: An Optimization
// Perspective", eqs. (14)–(20), with the corrections listed in docs/controller.md.
//
// clang-format off
// Notation (n joints, m task components: m = 2 planar, 3 spatial):
//   θ ∈ ℝⁿ         joint angles [rad]             ω ∈ ℝⁿ   joint velocity command [rad/s]
//   f(θ) ∈ ℝᵐ      tool position [m]              J ∈ ℝᵐˣⁿ tool Jacobian [m/rad]
//   F ∈ ℝᵐ         measured force of the tool on the environment [N] (0 before contact)
//   F_d, Ḟ_d       desired force and its rate     x_d, ẋ_d desired position and velocity
//   S_t ∈ ℝᵐˣᵐ     tool frame, rows = tangents then the outward normal n (last row)
//   Σ_f = diag(0,…,0,1), Σ̄_f = I − Σ_f            k_f  contact stiffness [N/m]
//   H ∈ ℝⁿˣⁿ       H(k,i) = ∂(Jᵀ F_d)_k/∂θ_i       τ = Jᵀ F  joint torque of the contact [N m]
//
// The QP, as solved every control tick (decision variable ω):
//
//   minimise    cᵀω + ½‖E ω − b‖² + ½ ρ ‖ω‖²                          (20a) + damping ρ
//   subject to  E ω = b                                               (20b)
//               G ω ≤ h              i.e. g(ω) ≤ 0                    (20c), (18)
//               ω_min ≤ ω ≤ ω_max    i.e. ω ∈ Ω                       (20d), (17)
//
//   c     = Hᵀ Jᵀ F_d                           (19a); c = 0 without optimisation
//   A     = [k_f S_tᵀ Σ_f S_t ; S_tᵀ Σ̄_f S_t]   (7), 2m × m
//   e     = [F − F_d ; S_tᵀ Σ̄_f S_t (f(θ) − x_d)]   (14), with the measured F
//   r_r   = ṙ_d + A ẋ_d − k e                   (16), ṙ_d = [Ḟ_d ; 0]
//   ω_min = max(α(θ_min − θ), θ̇_min),  ω_max = min(α(θ_max − θ), θ̇_max)       (17)
//   G     = [−H ; H],  h = [Jᵀ Ḟ_d − β(τ_min − τ) ; β(τ_max − τ) − Jᵀ Ḟ_d]       (18)
//
// Two formulations of (E, b), selected by QpFormulation:
//   literal:     E = A J, b = r_r (2m rows, rank m, force rows scaled by k_f), ρ as given
//                (0 reproduces the paper exactly).
//   conditioned: the same feasible set written with m independent rows,
//                  nᵀ J ω = nᵀ ẋ_d + (nᵀ Ḟ_d − k nᵀ(F − F_d)) / k_f       (force row / k_f)
//                  tᵢᵀ J ω = tᵢᵀ ẋ_d − k tᵢᵀ (f(θ) − x_d)               (tangent rows)
//                i.e. the literal rows premultiplied by a constant full-column-rank matrix
//                with the m redundant rows dropped, then all multiplied by row_scale s.
//                Why: the literal rows scale the force row by k_f (10³–10⁶), which makes
//                the RNN stiff (rate ≈ k_f²|J|²/ε) and the equality block rank-deficient,
//                while the position rows (|J| ≈ 0.3 m/rad) leave it slow and ringing
//                (rate ≈ s²σ²/2ε). s changes neither the feasible set nor the optimum,
//                only the network's speed. docs/controller.md has the measured effect.
// The damping ½ρ‖ω‖² makes the objective strictly convex: on the feasible set (20a) is
// linear in ω, so without it the optimum is a vertex and the null-space motion bang-bang.
// With it the null-space motion is the projected gradient flow −(1/ρ) N c of G₂ = ½‖Jᵀ F_d‖².
// clang-format on

#include <Eigen/Core>
#include <string>

namespace mfstudy::control {

/// Sensor and model quantities at one control tick (see the notation table).
struct TaskState {
  Eigen::VectorXd q;    ///< θ, n [rad]
  Eigen::VectorXd x;    ///< f(θ), m [m]
  Eigen::MatrixXd J;    ///< m × n [m/rad]
  Eigen::MatrixXd H;    ///< n × n, evaluated with F_d [N m/rad]
  Eigen::VectorXd F;    ///< measured force of tool on environment, m [N]
  Eigen::MatrixXd S_t;  ///< m × m tool frame, last row the outward normal
  /// Optional orientation task (our extension, not in the paper): the tool
  /// axis z_tool (unit, world) and its angular Jacobian J_w (3 × n).
  /// An empty J_w: no orientation task.
  Eigen::MatrixXd J_w;
  Eigen::Vector3d z_tool{Eigen::Vector3d::UnitZ()};
};

/// Desired motion and force at one tick.
struct TaskReference {
  Eigen::VectorXd x_d, xdot_d;  ///< m [m], [m/s]
  Eigen::VectorXd F_d, Fdot_d;  ///< m [N], [N/s]
  /// Desired tool axis (orientation task).
  Eigen::Vector3d z_d{Eigen::Vector3d::UnitZ()};
};

struct Gains {
  double k{8.0};       ///< task error gain, eq. (16) [1/s]
  double alpha{10.0};  ///< escape-velocity gain, eq. (17) [1/s]
  double beta{10.0};   ///< torque-rate gain, eq. (18) [1/s]
  /// Tool-axis error gain of the orientation rows [1/s].
  double k_orientation{8.0};

  /// Ceres-style check, used by the study reader and by MakeVelocityQp: false
  /// with "key: rule" in *error when a gain is not finite and > 0.
  bool IsValid(std::string* error) const;
};

struct JointBounds {
  Eigen::VectorXd q_min, q_max;      ///< [rad]
  Eigen::VectorXd dq_min, dq_max;    ///< [rad/s]
  Eigen::VectorXd tau_min, tau_max;  ///< [N m]

  /// Ceres-style check, used by the study reader and by MakeVelocityQp: every
  /// pair of the same size and min < max entry by entry.
  bool IsValid(std::string* error) const;
};

enum class Formulation { kLiteral, kConditioned };

std::string_view ToString(Formulation kind);

struct QpFormulation {
  /// How (E, b) are written (see the header): the paper's rows or ours.
  Formulation kind{Formulation::kConditioned};
  /// Damping ρ [(N m)² s/rad²], ≥ 0.
  double rho{0.05};
  /// Conditioned rows multiplied by this [1]: sets the network's speed.
  double row_scale{10.0};
  /// false: c = 0 (the paper's "without optimisation").
  bool optimise{true};

  /// The paper's formulation: literal rows, no damping.
  static QpFormulation Literal() {
    QpFormulation f;
    f.kind = Formulation::kLiteral;
    f.rho = 0.0;
    return f;
  }
  /// Ceres-style check, used by the study reader and by MakeVelocityQp.
  bool IsValid(std::string* error) const;
};

/// The assembled QP (20) of one tick; g(ω) = G ω − h.
struct VelocityQp {
  Eigen::VectorXd c;  ///< n
  Eigen::MatrixXd E;  ///< p × n (p = 2m literal, m conditioned)
  Eigen::VectorXd b;  ///< p
  double rho{0.0};
  Eigen::VectorXd w_min, w_max;  ///< n
  Eigen::MatrixXd G;             ///< 2n × n
  Eigen::VectorXd h;             ///< 2n
  int num_dofs() const { return static_cast<int>(c.size()); }
  int num_equalities() const { return static_cast<int>(b.size()); }
};

/// Eq. (5): S_tᵀ Σ_f S_t, the projector onto the normal (m × m).
Eigen::MatrixXd CalcForceSelector(const Eigen::MatrixXd& S_t);

/// Eq. (5): S_tᵀ Σ̄_f S_t, the projector onto the tangent plane (m × m).
Eigen::MatrixXd CalcMotionSelector(const Eigen::MatrixXd& S_t);

/// Eq. (7): A = [k_f S_tᵀ Σ_f S_t ; S_tᵀ Σ̄_f S_t], 2m × m.
Eigen::MatrixXd CalcForceMotionMatrix(const Eigen::MatrixXd& S_t, double k_f);

/// Eq. (14): e = [F − F_d ; S_tᵀ Σ̄_f S_t (f(θ) − x_d)], 2m, with the measured F.
Eigen::VectorXd CalcTaskError(const TaskState& s, const TaskReference& r);

/// Eq. (16): r_r = ṙ_d + A ẋ_d − k e, 2m.
Eigen::VectorXd CalcTaskReferenceRate(const TaskState& s,
                                      const TaskReference& r, double k_f,
                                      double k);

/// Eq. (19a): c = Hᵀ Jᵀ F_d, the gradient of Ġ₂ in ω.
Eigen::VectorXd CalcObjectiveGradient(const TaskState& s,
                                      const TaskReference& r);

/// Eq. (17): escape-velocity bounds ω_min, ω_max (may cross if θ is beyond a
/// limit).
void CalcVelocityBounds(const TaskState& s, const JointBounds& bounds,
                        double alpha, Eigen::VectorXd* w_min,
                        Eigen::VectorXd* w_max);

/// Eq. (18): G and h of g(ω) = G ω − h ≤ 0, with τ = Jᵀ F.
void CalcTorqueRateConstraint(const TaskState& s, const TaskReference& r,
                              const JointBounds& bounds, double beta,
                              Eigen::MatrixXd* G, Eigen::VectorXd* h);

/// Extension (Sec. VI keeps the tool vertical; the paper's equations are
/// position-only): two rows holding the tool axis, appended to (20b),
///   tᵢᵀ J_w ω = k_o tᵢᵀ (z_tool × z_d),  i = 1, 2,  t₁, t₂ ⊥ z_d,
/// i.e. the tool turns about z_tool × z_d at k_o times the axis error; the
/// spin about z_d stays free for the optimisation.
void CalcOrientationRows(const TaskState& s, const TaskReference& r, double k_o,
                         Eigen::MatrixXd* rows, Eigen::VectorXd* rhs);

/// Angle between the tool axis and z_d [rad].
double CalcOrientationError(const TaskState& s, const TaskReference& r);

/// Assembles (20) for one tick. @throws std::invalid_argument on size mismatch.
VelocityQp MakeVelocityQp(const TaskState& s, const TaskReference& r,
                          const Gains& gains, const JointBounds& bounds,
                          double k_f, const QpFormulation& form);

}  // namespace mfstudy::control
