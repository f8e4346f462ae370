#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/jmpi_controller.h"
#include "control/motion_force_qp.h"
#include "control/rnn_solver.h"
#include "model/plant.h"
#include "model/robot_model.h"
#include "surfaces/surface.h"

namespace mfstudy::study {

/// A study file that breaks a rule. what() names the file, the key, the
/// offending value and the rule.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct RobotConfig {
  std::string urdf_path;  ///< resolved against the study file's folder
  std::string tool_link;
  model::TaskSpace task_space{model::TaskSpace::kXYZ};
};

struct SurfaceConfig {
  std::string type{"plane"};  ///< "plane", "cylinder" or "mesh"
  surfaces::PlaneSpec plane;
  surfaces::CylinderSpec cylinder;
  std::string mesh_path;  ///< resolved against the study file's folder
  bool require_closed{false};
};

/// x_d(t), F_d(t), in task components (m):
///  `fixed_point`: x_d and F_d constant;
///  `trajectory`:  x_d = center + cos_amplitude·cos(ωt) +
///  sin_amplitude·sin(ωt), F_d constant; `arc`:         x_d on the circle
///  (center, radius) of the first two components at the
///                 angle φ(t) = φ₀ + (φ₁ − φ₀)(1 − cos(π t/move_s))/2 (held
///                 after move_s), F_d = −force_N·(cos φ, sin φ): pressing
///                 towards the centre;
///  `surface_path`: the polyline through `waypoints`, walked at speed_m_per_s
///  from
///                 start_s on, projected onto the surface (closest point); F_d
///                 = −force_N·n along the surface normal there, and the tool
///                 axis held against the normal when the orientation task is
///                 on.
struct ReferenceConfig {
  std::string type{"fixed_point"};
  Eigen::VectorXd x_d, F_d;
  Eigen::VectorXd center, cos_amplitude, sin_amplitude;
  double omega_rad_per_s{0.0};
  double radius_m{0.0}, phi_start_rad{0.0}, phi_end_rad{0.0}, move_s{1.0},
      force_N{0.0};
  std::vector<Eigen::VectorXd> waypoints;
  double speed_m_per_s{0.0}, start_s{0.0};
  /// fixed_point and trajectory: F_d(t) = F_d (1 + force_amplitude sin(ω_F t)).
  double force_amplitude{0.0}, force_omega_rad_per_s{0.0};
};

/// Holding the tool axis (our extension; docs/controller.md).
struct OrientationConfig {
  bool enabled{false};
  Eigen::Vector3d z_d{
      Eigen::Vector3d::UnitZ()};  ///< defaults to the tool axis at q0
  double gain_per_s{8.0};
};

enum class Variant { kRnn, kRnnNoOpt, kJmpi };

/// How the RNN runs each control tick (docs/controller.md).
enum class RnnMode {
  kConverged,   ///< to its equilibrium (KKT tolerance), warm-started from the
                ///< last tick
  kSampled,     ///< a fixed number of implicit network updates per tick
  kContinuous,  ///< the network's ODE integrated exactly over each tick
};

struct ControllerConfig {
  Variant variant{Variant::kRnn};
  std::string variant_name{"rnn"};
  control::QpFormulation formulation;
  RnnMode mode{RnnMode::kConverged};
  std::string mode_name{"converged"};
  int updates_per_tick{1};  ///< sampled mode
  double max_substep_s{
      0.0};  ///< continuous mode: active-set check interval (0: one tick)
  control::RnnOptions rnn;
  control::JmpiParams jmpi;
  bool certify{
      true};  ///< solve every tick's QP exactly with CGAL as a certificate
  double eps_s{0.005};   ///< ε of (23) [s]
  double k_f_N_per_m{};  ///< the controller's k̂_f (defaults to the plant's)
};

/// Imperfect sensors (seeded from the run's `seed`): what the controller sees,
/// per channel value = quantise(true + bias + N(0, noise²)); quantum 0: none.
struct SensorConfig {
  double force_noise_N{0}, force_bias_N{0},
      force_quantization_N{0};  ///< per axis of the force sensor
  double encoder_noise_rad{0}, encoder_bias_rad{0},
      encoder_quantization_rad{0};  ///< per joint
};

/// One run: a case with one run's overrides applied, fully validated.
struct RunConfig {
  std::string case_name, run_name;
  RobotConfig robot;
  SurfaceConfig surface;
  ReferenceConfig reference;
  OrientationConfig orientation;
  Eigen::VectorXd q0;
  control::Gains gains;
  control::JointBounds bounds;
  ControllerConfig controller;
  model::PlantOptions plant;
  SensorConfig sensors;
  double control_rate_hz{1000.0};
  double duration_s{};
  double settle_s{};
  std::uint64_t seed{0};
  nlohmann::json paper =
      nlohmann::json::array();  ///< the case's `paper` figures
  std::vector<double> frame_times_s;
  nlohmann::json
      experiment;  ///< the case's `experiment` (null: none)  ///< instants of
                   ///< the 3-D frames (empty: six spread over the run)
  nlohmann::json
      resolved;  ///< the merged, defaulted config, as written to the report
};

struct StudyConfig {
  std::string name;
  std::string source_path;
  std::vector<RunConfig> runs;  ///< in file order: case by case, run by run
};

/// Reads and validates a whole study before anything runs.
/// @throws ConfigError (file, key, value, rule) on any bad input.
StudyConfig LoadStudy(const std::string& path);

/// Same, from text; `path` names the source in messages and anchors relative
/// paths.
StudyConfig ParseStudy(const std::string& text, const std::string& path);

}  // namespace mfstudy::study
