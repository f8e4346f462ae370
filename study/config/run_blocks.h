#pragma once

// The readers of a run's blocks (robot, reference, orientation, gains, limits,
// plant, controller, sensors, report, log), each checking its keys and its parameter type's
// IsValid; config.cc reads a run with them.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "study/config/config.h"
#include "study/config/json_reader.h"
#include "study/config/surface_config.h"

namespace mfstudy::study::internal {

/// What a study reads once and its runs share: robot models by (URDF, tool,
/// task space), meshes by file.
struct StudyInputs {
  std::map<std::string, std::shared_ptr<const model::RobotModel>> robots;
  MeshCache meshes;
};

/// Sampled mode: network updates a tick may take, at most.
inline constexpr int kMaxUpdatesPerTick = 1000;

void ReadRobot(Reader r, StudyInputs* inputs, RobotConfig* cfg);
/// `m`: the task space's dimension.
void ReadReference(Reader r, int m, ReferenceConfig* cfg);
/// `present`: the run has an `orientation` block; `z0`: the tool axis at q0,
/// the task's axis where the block names none.
void ReadOrientation(Reader r, bool present, const Eigen::Vector3d& z0,
                     OrientationConfig* o, control::Gains* gains);
void ReadGains(Reader r, control::Gains* gains, double* eps_s);
/// The robot's URDF limits where the block names none.
void ReadLimits(Reader r, const model::RobotModel& robot,
                control::JointBounds* b);
/// `n`: the robot's joints; `tick_s` bounds `plant.delay.jitter_s`.
void ReadPlant(Reader r, int n, double tick_s, model::PlantOptions* p,
               double* speed_bound_rad_per_s, DelayConfig* delay);
/// `plant_k_f`: the controller's k_f where the study gives none.
void ReadController(Reader r, double plant_k_f, ControllerConfig* c);
void ReadSensors(Reader r, SensorConfig* s);
/// `frames_s`: the times of the run's 3-D frames, each within the run
/// (none: the report's defaults).
std::optional<std::vector<double>> ReadFrameTimes(Reader* r, double duration_s);
void ReadReportOptions(Reader r, RunReportOptions* o);
void ReadLogOptions(Reader r, LogConfig* o);

}  // namespace mfstudy::study::internal
