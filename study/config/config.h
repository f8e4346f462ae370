#pragma once

// The study file, read and checked as a whole before anything runs: one
// RunConfig per run, every default filled in, every input file parsed once.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "control/jmpi_controller.h"
#include "control/kf_estimator_factory.h"
#include "control/motion_force_qp.h"
#include "control/rnn_solver.h"
#include "model/plant.h"
#include "model/robot_model.h"
#include "study/config/config_error.h"
#include "study/config/experiment_spec.h"
#include "study/config/paper_spec.h"
#include "study/config/surface_config.h"

namespace mfstudy::study {

struct RobotConfig {
  /// Resolved against the study file's folder.
  std::string urdf_path;
  std::string tool_link;
  model::TaskSpace task_space{model::TaskSpace::kXYZ};
  /// Radius of the link capsules the URDF does not give [m].
  double link_radius_m{0};
  /// The URDF's kinematic model, parsed once per study and shared by its runs.
  std::shared_ptr<const model::RobotModel> model;
};

enum class ReferenceType { kFixedPoint, kTrajectory, kArc, kSurfacePath };
std::string_view ToString(ReferenceType type);

// clang-format off
/// x_d(t), F_d(t), in task components (m). F_d is the tool's force on the surface,
/// always given as force_N ≥ 0, pressing along the surface's inward normal −n:
///  `fixed_point`:  x_d constant, F_d = −force_N·n at the surface point closest to x_d;
///  `trajectory`:   x_d = center + cos_amplitude·cos(ωt) + sin_amplitude·sin(ωt),
///                  F_d = −force_N·n at the surface point closest to x_d(t);
///  `arc`:          x_d on the circle (center, radius) of the first two components at the
///                  angle φ(t) = φ₀ + (φ₁ − φ₀)(1 − cos(π t/move_s))/2 (held after move_s),
///                  F_d = −force_N·(cos φ, sin φ): pressing towards the centre;
///  `surface_path`: the polyline through `waypoints`, walked at speed_m_per_s from start_s on,
///                  projected onto the surface (closest point); F_d = −force_N·n along the
///                  surface normal there, and the tool axis held against the normal when the
///                  orientation task is on.
// clang-format on
struct ReferenceConfig {
  ReferenceType type{ReferenceType::kFixedPoint};
  Eigen::VectorXd x_d;
  Eigen::VectorXd center, cos_amplitude, sin_amplitude;
  double omega_rad_per_s{0.0};
  double radius_m{0.0}, phi_start_rad{0.0}, phi_end_rad{0.0}, move_s{1.0};
  double force_N{0.0};
  std::vector<Eigen::VectorXd> waypoints;
  double speed_m_per_s{0.0}, start_s{0.0};
  /// fixed_point and trajectory: F_d(t) = F_d (1 + force_amplitude
  /// sin(ω_F t)).
  double force_amplitude{0.0}, force_omega_rad_per_s{0.0};
};

/// Holding the tool axis (our extension; docs/controller.md). Its gain is
/// Gains::k_orientation (the study key `orientation.gain_per_s`).
struct OrientationConfig {
  bool enabled{false};
  /// Desired tool axis (unit); defaults to the tool axis at q0.
  Eigen::Vector3d z_d{Eigen::Vector3d::UnitZ()};
};

/// The controllers a run can use (study key `controller.variant`).
enum class Variant { kRnn, kRnnNoOpt, kJmpi };
std::string_view ToString(Variant variant);
/// Whether the variant is the projection RNN (with or without the torque
/// term), as against a baseline controller.
bool IsRnn(Variant variant);

/// How the RNN runs each control tick (docs/controller.md).
enum class RnnMode {
  /// To its equilibrium (KKT tolerance), warm-started from the last tick.
  kConverged,
  /// A fixed number of implicit network updates per tick.
  kSampled,
  /// The network's ODE integrated exactly over each tick.
  kContinuous,
};
std::string_view ToString(RnnMode mode);

/// Study key `controller.k_f_estimator` (docs/identify.md, "Online
/// estimators"): which online estimator gives the controller k̂_f(t), with
/// its options (the prior's k_f is the controller's k_f_N_per_m), and what
/// the run gives it.
using control::KfEstimatorType;
struct KfEstimatorConfig : control::KfEstimatorOptions {
  /// A tick whose sensed normal force is at most this [N] is given to the
  /// estimator as out of contact: a touch the sensor cannot tell from its
  /// noise says nothing of k_f (0: every tick with positive depth counts).
  double min_force_N{0};
};

struct ControllerConfig {
  Variant variant{Variant::kRnn};
  /// JMPI always gets the conditioned rows (it pseudo-inverts them).
  control::QpFormulation formulation;
  RnnMode mode{RnnMode::kConverged};
  /// Sampled mode: implicit network updates per tick, ≥ 1.
  int updates_per_tick{1};
  /// Continuous mode: active-set check interval [s] (0: one tick).
  double max_substep_s{0.0};
  control::RnnOptions rnn;
  control::JmpiParams jmpi;
  /// Certify every tick's command: the primal-dual bound each tick, CGAL's
  /// exact solve on every `certify_exact_every_ticks`-th tick and wherever
  /// the bound fails (docs/controller.md, "The certificate").
  bool certify{true};
  /// 1: the exact solve on every tick.
  int certify_exact_every_ticks{100};
  /// A tick's bound passes when its distance bound is at most this [rad/s].
  double certify_tolerance_rad_per_s{1e-7};
  /// ε of (23) [s].
  double eps_s{0.005};
  /// The controller's k̂_f [N/m] (defaults to the plant's); with an
  /// estimator, the estimator's prior.
  double k_f_N_per_m{};
  /// An online estimator of k_f whose estimate the controller uses every
  /// tick (none: k̂_f stays k_f_N_per_m).
  std::optional<KfEstimatorConfig> k_f_estimator;
  /// Task Jacobians at the middle of the tick the command is held for,
  /// θ + ½ Δt ω_prev, instead of at its start (docs/controller.md: why).
  bool midpoint_jacobian{true};
};

/// Imperfect sensors (seeded from the run's `seed`): what the controller sees,
/// per channel value = quantise(true + bias + N(0, noise²)); quantum 0: none.
struct SensorConfig {
  /// Per axis of the force sensor [N].
  double force_noise_N{0}, force_bias_N{0}, force_quantization_N{0};
  /// Per joint [rad].
  double encoder_noise_rad{0}, encoder_bias_rad{0}, encoder_quantization_rad{0};
  /// The force sensor's first-order low-pass cutoff [Hz], applied to the
  /// force before noise and quantization; 0: none.
  double force_cutoff_hz{0};

  /// False, with "key: rule" in `why`, unless the noises and quanta are
  /// non-negative, every value at most 1e3 in magnitude, and each quantum 0
  /// (none) or a resolution a sensor can have (>= 1e-12: value/quantum must
  /// not overflow).
  bool IsValid(std::string* why) const;
};

/// Study key `plant.delay`: the time between the controller and the arm.
struct DelayConfig {
  /// The controller's command reaches the servo this many ticks late.
  int command_ticks{0};
  /// The controller reads the sensors as they were this many ticks ago.
  int measurement_ticks{0};
  /// Each command arrives a further uniform draw from [0, jitter_s) after
  /// its tick (seeded from the run's seed); < one tick.
  double jitter_s{0};

  /// False, with "key: rule" in `why`, unless the delays are at most 1000
  /// ticks and the jitter in [0, tick_s).
  bool IsValid(double tick_s, std::string* why) const;
  bool any() const {
    return command_ticks > 0 || measurement_ticks > 0 || jitter_s > 0;
  }
};

/// Study key `report`: the run's own figures and animation.
struct RunReportOptions {
  /// The joint, joint-speed and (planar) path figures of this run.
  bool run_figures{true};
  /// The GIF of this run.
  bool animation{true};
  /// The bands a sweep's summary counts runs within (docs/report.md,
  /// "Sweeps"): the largest normal force error [N] and position error [m]
  /// after settle_s.
  double force_band_N{0.5};
  double position_band_m{0.005};
  /// After each change of the material (and the first contact), the normal
  /// force error band [N] a run must come back within, and the time [s] it
  /// has to (metrics.k_f_estimate.segments; docs/identify.md).
  double recovery_band_N{0.1};
  double recovery_s{1.0};
  /// Those segments for this run even without an estimator or a changing
  /// material (a fixed k̂_f to compare with).
  bool k_f_segments{false};
};

/// Study key `log`: what a run's CSV keeps (docs/outputs.md, "Run logs").
struct LogConfig {
  /// false: no CSV, the run's metrics only.
  bool csv{true};
  /// Every k-th tick from the first, and the last tick always.
  int every_ticks{1};
  /// runs/<case>/<run>.csv.gz instead of .csv.
  bool gzip{false};
};

/// One run: a case with one run's overrides applied, fully validated.
struct RunConfig {
  std::string case_name, run_name;
  /// The run's name in the study file: run_name without a sweep's suffix.
  std::string study_run_name;
  RobotConfig robot;
  SurfaceConfig surface;
  ReferenceConfig reference;
  OrientationConfig orientation;
  Eigen::VectorXd q0;
  control::Gains gains;
  control::JointBounds bounds;
  ControllerConfig controller;
  model::PlantOptions plant;
  /// A servo plant's bound on a joint's speed error over a tick after
  /// settle_s [rad/s] (plant.servo.speed_error_bound_rad_per_s): a run that
  /// exceeds it is degraded.
  double servo_speed_bound_rad_per_s{0.1};
  DelayConfig delay;
  SensorConfig sensors;
  double control_rate_hz{1000.0};
  double duration_s{};
  double settle_s{};
  std::uint64_t seed{0};
  /// The case's `paper` figures.
  PaperSpec paper;
  /// The case's `experiment` (none: nullopt).
  std::optional<ExperimentSpec> experiment;
  /// Instants of the 3-D stills [s]: nullopt (`frames_s` left out) gives six
  /// spread over the run, an empty list none.
  std::optional<std::vector<double>> frame_times_s;
  /// What the report draws of this run beyond its case's figures (study key
  /// `report`).
  RunReportOptions report;
  LogConfig log;
  /// Whether this is its case's first run in the study file: the case's
  /// `experiment` runs on it, in the output that holds it.
  bool case_first{false};
  /// How many runs its case has in the study file (a sweep's generated runs
  /// counted), whatever --only or --shard keep.
  int case_runs{1};
  /// The study's, the case's and the run's own `description` (may be empty).
  std::string case_description, run_description;
  /// The values a case's `sweep` set for this run, by key path (not swept:
  /// an empty object).
  nlohmann::json sweep_values = nlohmann::json::object();
  /// This run as a one-run study (docs/studies.md, "Rerunning one run"):
  /// the merged case and run, input paths absolute, q0 as solved.
  nlohmann::json resolved;

  const model::RobotModel& robot_model() const { return *robot.model; }
  /// One control tick [s].
  double tick_s() const { return 1.0 / control_rate_hz; }
};

/// What the command line sets in every run of a study, over the file: each
/// is written into the run's merged keys before they are read, so it is
/// checked, resolved and cached as if the file said it.
struct StudyOverrides {
  /// `plant.engine` (`mfstudy run --engine`).
  std::optional<model::Engine> engine;
};

struct StudyConfig {
  std::string name, description;
  std::string source_path;
  /// What was set over the file when it was read (results.json `overrides`,
  /// which merge applies again).
  StudyOverrides overrides;
  /// In file order: case by case, run by run.
  std::vector<RunConfig> runs;
};

/// Reads and validates a whole study before anything runs.
/// @throws ConfigError (file, key, value, rule) on any bad input.
StudyConfig LoadStudy(const std::string& path,
                      const StudyOverrides& overrides = {});

/// Same, from text; `path` names the source in messages, and relative paths
/// resolve against its folder.
StudyConfig ParseStudy(const std::string& text, const std::string& path,
                       const StudyOverrides& overrides = {});

/// The runs named by `patterns` (`CASE` or `CASE/RUN`, fnmatch globs), in
/// study order. A case not selected whole loses its `paper` comparison.
/// @throws ConfigError when a pattern selects no run.
StudyConfig SelectRuns(const StudyConfig& study,
                       const std::vector<std::string>& patterns);

/// Shard `k` of `n` (k from 1): the runs whose place i in study order has
/// i mod n = k − 1, in study order, so the shards partition the study and
/// each gets a share of every case. A case not in one shard whole loses its
/// `paper` comparison. @throws ConfigError unless 1 <= k <= n and the shard
/// has a run.
StudyConfig SelectShard(const StudyConfig& study, int k, int n);

}  // namespace mfstudy::study
