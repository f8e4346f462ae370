#pragma once

// The arm on MuJoCo: the same robot, servo, friction and sensors as the
// Simbody plant, integrated by MuJoCo's Euler step. MuJoCo types stay in
// mujoco_plant.cc, which is compiled only where the build has MuJoCo
// (MFSTUDY_HAVE_MUJOCO): include this header only there. Elsewhere the
// plant is reached through StartPlant (model/plant.h).

#include <Eigen/Core>
#include <memory>
#include <string>

#include "model/plant.h"

namespace mfstudy::model {

/// The MJCF MuJoCo compiles for the plant: the chain's bodies, hinges and
/// inertias as `robot` read them from the URDF, a site at the tool point,
/// the servo period as the time step, Euler integration, no joint limits
/// (the Simbody plant has none: the run reports bounds), the rotors'
/// armature, and, for the native contact, a sphere of
/// `kMujocoToolRadius_m` at the tool and the surface as a geom (a height
/// map's field is filled after loading). Bodies and joints are named by
/// index, not by the URDF. @throws std::invalid_argument for a surface
/// MuJoCo cannot hold.
std::string MakeMujocoModelXml(const RobotModel& robot,
                               const surfaces::Surface& surface,
                               const PlantOptions& options);

/// MuJoCo's soft-contact parameters for a penalty contact of stiffness k and
/// damping c (docs/engines.md). MuJoCo's contact force solves
/// f = (a_ref − a₀)/(A + R), a_ref = −(b/d) v − (k'/d) r in solref's direct
/// form, R = (1 − d)/d · Â with Â the tool body's inverse weight at the
/// model's reference pose (body_invweight0). With the impedance d at its
/// smallest, R ≫ A and the penetration obeys r̈ = a₀ − A (k' r + b' ṙ)/Â: a
/// spring-damper k'/Â, b'/Â on the arm's true inverse mass A(q) along the
/// normal. So k' = k (1 − d) Â and b' = c (1 − d) Â give a static force of
/// exactly k δ, whatever the pose.
struct MujocoContactMapping {
  /// d, both solimp ends (flat): MuJoCo's smallest, mjMINIMP.
  double impedance{1e-4};
  double solref_stiffness{};  ///< k' (solref[0] = −k')
  double solref_damping{};    ///< b' (solref[1] = −b')
};
MujocoContactMapping CalcMujocoContactMapping(double stiffness_N_per_m,
                                              double damping_Ns_per_m,
                                              double inverse_weight);

/// Â of CalcMujocoContactMapping: MuJoCo's inverse weight of the tool's
/// body at the model's reference pose (body_invweight0), of
/// MakeMujocoModelXml's text. @throws std::runtime_error as below.
double CalcMujocoToolInverseWeight(const std::string& xml);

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
