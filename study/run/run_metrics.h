#pragma once

// What a run measured, as types: its solver statistics, metrics and limit
// events (docs/outputs.md documents each key). Each type has one ToJson and
// one FromJson, the only places its keys are spelt; results.json, a cache
// entry and every reader of them go through these. A metric that may be
// absent is an optional: null in JSON, nullopt here.
//
// Adding a metric: a member here, its line in ToJson and FromJson
// (run_metrics.cc), its computation in metrics.cc.

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "control/rnn_solver.h"
#include "study/run/metric_names.h"

namespace mfstudy::study {

/// The exact solver's and the primal-dual bound's account of a run whose
/// controller claims to solve the QP, when `controller.certify` is on.
struct CertificateSummary {
  /// Largest |ω − ω*|∞ on the ticks solved exactly [rad/s].
  double rnn_gap_max{0};
  /// Largest primal-dual bound [rad/s]; +inf once a tick had none (null).
  double rnn_gap_bound_max{0};
  long certificate_failed_ticks{0}, exact_ticks{0}, exact_infeasible_ticks{0};
  /// Written only when positive.
  long exact_unsolved_ticks{0};
};

/// results.json's `solver` of a run.
struct SolverSummary {
  long ticks{0};
  /// Ticks per status (written: the statuses that occurred).
  std::array<long, control::kNumSolveStatus> status_counts{};
  /// The controller's name ("rnn_converged", "jmpi", ...); empty when no
  /// controller ran (the run failed at its start), and then only `ticks`
  /// and `status_counts` are written.
  std::string solver;
  double kkt_residual_max{0};
  long bounds_repaired_ticks{0}, command_outside_bounds_ticks{0};
  double newton_iterations_mean{0};
  /// max g(ω), for a controller that claims to solve the QP (null: no tick).
  std::optional<double> g_max;
  std::optional<CertificateSummary> certificate;

  long count(control::SolveStatus s) const {
    return status_counts[static_cast<int>(s)];
  }
};

/// Contact over a run, from its log: a tick is in contact when its depth is
/// positive; a loss is a stretch of ticks out of contact after the first
/// in contact, lasting from its first tick to the next tick in contact (or
/// the end of the log).
struct ContactSummary {
  /// Time of the first tick in contact; negative if the tool never touched.
  double first_contact_s{-1};
  /// Depth at the first tick [m] (positive: the run starts inside).
  double initial_depth_m{0};
  int losses{0};
  double lost_s{0}, longest_loss_s{0};
  /// Start of the first loss; negative if contact was never lost.
  double first_loss_s{-1};
};

/// The largest tracking errors over a stretch of a run.
struct ErrorMaxima {
  double position_m{0}, force_N{0}, normal_force_N{0};
  /// Only for runs that track orientation.
  std::optional<double> orientation_rad;
};

/// Ticks on which some joint was beyond each kind of bound.
struct ViolationTicks {
  long joint_position{0}, joint_velocity{0}, joint_torque{0};
  long total() const { return joint_position + joint_velocity + joint_torque; }
};

/// A link other than the tool's that went more than 1 mm into the surface.
struct LinkPenetration {
  std::string link;
  double max_depth_m{0};
  long ticks{0};
  double first_s{0};
};

/// Total variation of ω and reversals of a joint's command.
struct Chattering {
  double total_variation_rad_per_s2{0}, settled_total_variation_rad_per_s2{0},
      settled_reversals_per_s{0};
};

/// The plant's contact law fitted offline to a segment's ticks.
struct OfflineFit {
  std::string law;
  /// The fit's status (identify.h's names), "too_few_samples" or
  /// "unidentifiable".
  std::string status;
  std::optional<std::string> message;
  /// Present when a fit ran; each null where it is not finite.
  struct Values {
    std::optional<double> k_f_N_per_m, k_f_sd_N_per_m, true_k_f_N_per_m,
        relative_error, rms_N;
  };
  std::optional<Values> values;
};

/// One stretch of constant material (stiffness_segments.h says how they are
/// cut and what each field means).
struct StiffnessSegment {
  double start_s{0}, change_end_s{0}, end_s{0};
  std::optional<double> from_k_material;
  double to_k_material{0};
  std::optional<double> force_within_band_after_s;
  bool recovered{false};
  std::optional<double> k_f_within_5pct_after_s;
  double max_normal_force_error_N{0};
  std::optional<double> transient_rms_N, after_rms_N;
  long beyond_bound_ticks{0};
  std::optional<double> within_2sd_fraction, final_k_f_hat_N_per_m,
      final_k_f_hat_sd_N_per_m, final_k_f_true_N_per_m;
  OfflineFit offline_fit;
};

/// k̂_f against the material over the ticks in contact.
struct KfEstimateMetrics {
  std::optional<double> final_N_per_m, final_true_N_per_m, final_relative_error,
      within_5pct_since_s, within_2sd_fraction;
  double recovery_band_N{0}, recovery_s{0};
  std::vector<StiffnessSegment> segments;
};

/// results.json's `metrics` of a run.
/// How a servo plant's joints followed their command: after settle_s, the
/// largest speed error over a tick, |Δq − Δq_c| / Δt over the joints, q_c =
/// q0 + ∫ω dt the command as the servo got it (delays and jitter included);
/// and the ticks on which an update since the last clamped a motor.
struct ServoMetrics {
  double speed_error_max_rad_per_s{0};
  /// The end of the tick it was on.
  double speed_error_max_at_s{0};
  /// The run's bound (plant.servo.speed_error_bound_rad_per_s).
  double speed_error_bound_rad_per_s{0};
  long saturated_ticks{0};
  /// The first, where saturated_ticks > 0.
  double first_saturated_s{0};
};

/// How the force loop behaved after the first contact, from the logged
/// normal force error (study/run/force_stability.h has the rule); present
/// for runs with a constant target (a fixed point, no force variation).
enum class StabilityVerdict { kConverging, kLimitCycle, kDiverging };
std::string_view ToString(StabilityVerdict verdict);
std::optional<StabilityVerdict> ParseStabilityVerdict(std::string_view name);

struct ForceStabilityMetrics {
  StabilityVerdict verdict{StabilityVerdict::kConverging};
  /// The slope of ln(envelope) against time over the fitted windows [1/s].
  double growth_rate_per_s{0};
  /// From the error's turning points in the windows above the floor; nullopt
  /// where there were fewer than two.
  std::optional<double> frequency_hz;
  /// The envelope (half the error's range) of the first and last windows [N].
  double first_envelope_N{0}, last_envelope_N{0};
  /// The windows analysed, their length [ticks], and the floor below which a
  /// window counts as settled [N].
  long windows{0};
  long window_ticks{0};
  double floor_N{0};
  /// The first contact: where the analysis starts.
  double since_s{0};
  /// Where the run was stopped because the loop diverged.
  std::optional<double> stopped_at_s;
  /// The loop model's prediction (control/force_loop_model.h) at the run's
  /// r = k_f / k̂_f; nullopt where the run's loop is not modelled (docs/
  /// stability.md).
  struct Prediction {
    double ratio{0}, root_radius{0}, growth_rate_per_s{0}, critical_ratio{0};
    /// A servo plant's: the contact's spring through the arm's inertia.
    std::optional<double> contact_frequency_rad_per_s;
  };
  std::optional<Prediction> predicted;
};

struct RunMetrics {
  double steady_tau_norm_Nm{0}, mean_tau_norm_Nm{0}, J_tau_Nms{0};
  /// After settle_s.
  ErrorMaxima settled;
  /// Since the first contact; nullopt when the tool never touched.
  std::optional<ErrorMaxima> since_contact;
  ContactSummary contact;
  ViolationTicks violations;
  std::vector<LinkPenetration> link_penetrations;
  Chattering chattering;
  /// The certificate's, when the run was certified (solver's, copied).
  std::optional<double> rnn_gap_max;
  /// +inf where some tick had no bound (null).
  std::optional<double> rnn_gap_bound_max;
  double kkt_residual_max{0};
  KfEstimateMetrics k_f_estimate;
  /// A servo plant's; nullopt when the joints were prescribed.
  std::optional<ServoMetrics> servo;
  /// nullopt where the run's target moves or the tool never touched.
  std::optional<ForceStabilityMetrics> force_stability;
  double simulated_s{0}, wall_s{0};
};

enum class LimitEventKind { kReached, kExceeded };

/// A joint at (within 1e-6) or beyond (by more than 1e-9) one of its bounds.
struct LimitEvent {
  /// 1-based.
  int joint{1};
  JointBound bound{JointBound::kQMin};
  LimitEventKind kind{LimitEventKind::kReached};
  double t_start_s{0}, t_end_s{0};
  /// The value furthest beyond (or nearest to) the bound.
  double extreme{0};
};

/// A scalar metric's value; nullopt where the run has none (never touched,
/// not certified, no orientation tracked).
std::optional<double> GetScalarMetric(const RunMetrics& m, ScalarMetric which);

nlohmann::json ToJson(const SolverSummary& s);
nlohmann::json ToJson(const RunMetrics& m);
nlohmann::json ToJson(const LimitEvent& e);
nlohmann::json ToJson(const std::vector<LimitEvent>& events);
nlohmann::json ToJson(const StiffnessSegment& s);
nlohmann::json ToJson(const ForceStabilityMetrics& f);

// Each throws std::runtime_error (or nlohmann::json's exceptions) on a key
// missing or of the wrong type.
SolverSummary SolverSummaryFromJson(const nlohmann::json& j);
RunMetrics RunMetricsFromJson(const nlohmann::json& j);
ForceStabilityMetrics ForceStabilityFromJson(const nlohmann::json& j);
LimitEvent LimitEventFromJson(const nlohmann::json& j);
std::vector<LimitEvent> LimitEventsFromJson(const nlohmann::json& j);

}  // namespace mfstudy::study
