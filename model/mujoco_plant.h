#pragma once

// The arm on MuJoCo: the same robot, servo, friction and sensors as the
// Simbody plant, integrated by MuJoCo's Euler step. MuJoCo types stay in
// mujoco_plant.cc; this header is there only where the build has MuJoCo
// (MFSTUDY_HAVE_MUJOCO).

#include <Eigen/Core>
#include <memory>
#include <string>

#include "model/plant.h"

namespace mfstudy::model {

/// The MJCF MuJoCo compiles for the plant: the chain's bodies, hinges and
/// inertias as `robot` read them from the URDF, a site at the tool point,
/// the servo period as the time step, Euler integration, no joint limits
/// (the Simbody plant has none: the run reports bounds), and, for the native
/// contact, a sphere of `kMujocoToolRadius_m` at the tool and the surface as
/// a geom. @throws std::invalid_argument for a surface MuJoCo cannot hold.
std::string MakeMujocoModelXml(const RobotModel& robot,
                               const surfaces::Surface& surface,
                               const PlantOptions& options);

/// The radius of the native contact's tool sphere [m]; the surface geom is
/// moved into the material by it, so the sphere touches it when the tool
/// point touches the surface.
inline constexpr double kMujocoToolRadius_m = 0.005;

/// MuJoCo's mass matrix of a model at q (n × n): of MakeMujocoModelXml's
/// text, or of a file MuJoCo loads itself (a URDF through its own importer).
/// @throws std::runtime_error with MuJoCo's message if it refuses the model.
Eigen::MatrixXd CalcMujocoMassMatrix(const std::string& xml_or_path,
                                     bool is_file, const Eigen::VectorXd& q);

/// A MuJoCo simulation of the plant (StartPlant's engine kMujoco).
std::unique_ptr<PlantSimulation> StartMujocoPlant(
    const RobotModel& robot, std::shared_ptr<const surfaces::Surface> surface,
    const PlantOptions& options, const Eigen::VectorXd& q0);

}  // namespace mfstudy::model
