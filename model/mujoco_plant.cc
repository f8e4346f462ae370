// MuJoCo plant: the arm as MJCF generated from the RobotModel, stepped by
// MuJoCo's Euler integrator at the servo's rate. The servo, the joint
// friction and (in law mode) the contact are this project's, applied as
// generalized forces before each step, so that the engines integrate the
// same forces and differ in their dynamics only.
#include "model/mujoco_plant.h"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/tool_contact.h"

namespace mfstudy::model {
namespace {

// MuJoCo's default error handler ends the process; a study run fails instead.
void ThrowMujocoError(const char* message) {
  throw std::runtime_error(std::string("MuJoCo: ") + message);
}

// MuJoCo collides a sphere with a height field prism by prism, a contact
// for each prism the sphere reaches: each would be a spring of its own. The
// plant keeps the deepest, so the tool has one contact, as on a plane.
mjfCollision hfield_sphere = nullptr;
int DeepestHfieldSphereContact(const mjModel* m, const mjData* d,
                               mjContact* con, int g1, int g2, mjtNum margin) {
  const int n = hfield_sphere(m, d, con, g1, g2, margin);
  int deepest = 0;
  for (int i = 1; i < n; ++i)
    if (con[i].dist < con[deepest].dist) deepest = i;
  if (deepest > 0) con[0] = con[deepest];
  return std::min(n, 1);
}

// The compiler keeps global state between loads (for mj_saveLastXML): one
// load at a time.
std::mutex& LoadMutex() {
  static std::mutex mutex;
  return mutex;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Numbers as MuJoCo reads them back exactly.
std::string Num(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}
std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}
std::string Quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return Num(q.w()) + " " + Num(q.x()) + " " + Num(q.y()) + " " + Num(q.z());
}
std::string Pose(const Eigen::Isometry3d& X) {
  return "pos=\"" + Vec(X.translation()) + "\" quat=\"" +
         Quat(Eigen::Matrix3d(X.linear())) + "\"";
}

ModelPtr LoadModel(const std::string& xml_or_path, bool is_file) {
  static std::once_flag handler;
  std::call_once(handler, [] {
    mju_user_error = ThrowMujocoError;
    hfield_sphere = mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_SPHERE];
    mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_SPHERE] = DeepestHfieldSphereContact;
  });
  std::lock_guard<std::mutex> lock(LoadMutex());
  char error[1000] = "";
  mjModel* m = nullptr;
  if (is_file) {
    m = mj_loadXML(xml_or_path.c_str(), nullptr, error, sizeof(error));
  } else {
    // The text goes in through a virtual file: nothing touches the disk.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "plant.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name,
                            static_cast<int>(xml_or_path.size())) != 0)
      throw std::runtime_error("MuJoCo: cannot hold the model in memory");
    const int i = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[i], xml_or_path.data(), xml_or_path.size());
    m = mj_loadXML(name, vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
  }
  if (!m) throw std::runtime_error(std::string("MuJoCo: ") + error);
  return ModelPtr(m);
}

void SetQpos(const mjModel* m, mjData* d, const Eigen::VectorXd& q) {
  if (q.size() != m->nq)
    throw std::invalid_argument("MuJoCo plant: q has the wrong size");
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = q[i];
}

// The arm's dynamics at the state mj_step1 (or mj_fwdPosition and
// mj_fwdVelocity) computed, for a servo's update.
class MujocoArmDynamics : public ArmDynamics {
 public:
  MujocoArmDynamics(const mjModel* m, mjData* d) : m_(m), d_(d) {}

  Eigen::VectorXd CalcGravityTorques() const override {
    // Minus the generalized gravity force Σ_b J_bᵀ m_b g, J_b at b's centre
    // of mass.
    const int nv = m_->nv;
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(nv);
    std::vector<mjtNum> jacp(3 * nv);
    const Eigen::Vector3d g(m_->opt.gravity[0], m_->opt.gravity[1],
                            m_->opt.gravity[2]);
    for (int b = 1; b < m_->nbody; ++b) {
      mj_jacBodyCom(m_, d_, jacp.data(), nullptr, b);
      const Eigen::Map<
          const Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>>
          J(jacp.data(), 3, nv);
      tau -= J.transpose() * (m_->body_mass[b] * g);
    }
    return tau;
  }

  Eigen::VectorXd CalcInertiaTimes(const Eigen::VectorXd& a) const override {
    Eigen::VectorXd Ma(m_->nv);
    mj_mulM(m_, d_, Ma.data(), a.data());
    return Ma;
  }

  Eigen::VectorXd CalcInertiaInverseTimes(
      const Eigen::VectorXd& tau) const override {
    Eigen::VectorXd a(m_->nv);
    mj_solveM(m_, d_, a.data(), tau.data(), 1);
    return a;
  }

  Eigen::VectorXd CalcInverseDynamics(
      const Eigen::VectorXd& ddq) const override {
    // qfrc_bias is c(q, θ̇) + g(q).
    return CalcInertiaTimes(ddq) +
           Eigen::Map<const Eigen::VectorXd>(d_->qfrc_bias, m_->nv);
  }

 private:
  const mjModel* m_;
  mjData* d_;
};

// A height map's samples as MuJoCo's height field holds them: nrow × ncol
// over the map's rectangle (rows along y), a sample per tool radius, their
// elevations between lo.z() and hi.z().
struct HeightGrid {
  int nrow{}, ncol{};
  Eigen::Vector3d lo, hi;
};

HeightGrid MakeHeightGrid(const surfaces::SurfacePrimitive& map) {
  const double r = kMujocoToolRadius_m;
  auto samples = [&](double extent) {
    return std::clamp(static_cast<int>(std::ceil(extent / r)) + 1, 2, 257);
  };
  HeightGrid g;
  g.lo = map.point_W;
  g.hi = map.axis_W;
  g.nrow = samples(g.hi.y() - g.lo.y());
  g.ncol = samples(g.hi.x() - g.lo.x());
  g.lo.z() -= 4 * r;  // room for the surface moved in by r on slopes to 75°
  return g;
}

// The height at (x, y) of the surface moved into the material by r along
// its normal: where the signed distance is −r, found on the vertical line
// by Newton's steps kept inside a bracket (the distance grows with z).
double FindMovedHeight(const surfaces::Surface& surface, double x, double y,
                       double z_lo, double z_hi) {
  const double r = kMujocoToolRadius_m;
  double below = z_lo, above = z_hi + r, z = z_hi;
  for (int i = 0; i < 100; ++i) {
    const surfaces::SurfaceProjection p = surface.Project({x, y, z});
    const double g = p.signed_distance_m + r;
    if (std::abs(g) < 1e-12) break;
    (g < 0 ? below : above) = z;
    // ∂d/∂z of d = ±|p − c| is (p − c)_z / d.
    const double slope = (z - p.p_WC.z()) / p.signed_distance_m;
    const double newton = slope > 0.1 ? z - g / slope : below - 1;
    z = newton > below && newton < above ? newton : 0.5 * (below + above);
  }
  return z;
}

// MuJoCo's height field data for the grid, normalised to [0, 1] of its
// elevation range.
void FillHeightField(const surfaces::Surface& surface, const HeightGrid& g,
                     mjModel* m) {
  const int field = mj_name2id(m, mjOBJ_HFIELD, "surface");
  float* data = m->hfield_data + m->hfield_adr[field];
  const Eigen::Vector3d size = g.hi - g.lo;
  for (int row = 0; row < g.nrow; ++row)
    for (int col = 0; col < g.ncol; ++col) {
      const double x = g.lo.x() + size.x() * col / (g.ncol - 1);
      const double y = g.lo.y() + size.y() * row / (g.nrow - 1);
      const double z = FindMovedHeight(surface, x, y, g.lo.z(), g.hi.z());
      data[row * g.ncol + col] =
          static_cast<float>(std::clamp((z - g.lo.z()) / size.z(), 0.0, 1.0));
    }
}

// The budget per control tick, as the Simbody plant's: a plant that needs
// more steps fails the run with the reason instead of hanging.
constexpr long kMaxStepsPerAdvance = 10000;

class MujocoPlantRun : public PlantSimulation {
 public:
  MujocoPlantRun(const RobotModel& robot,
                 std::shared_ptr<const surfaces::Surface> surface,
                 const PlantOptions& options, const Eigen::VectorXd& q0)
      : options_(options),
        surface_(std::move(surface)),
        model_(LoadModel(MakeMujocoModelXml(robot, *surface_, options), false)),
        data_(mj_makeData(model_.get())),
        friction_(ResolveJointFriction(options.friction, robot)),
        prescribed_(options.tracking == Tracking::kPrescribed),
        native_(options.mujoco_contact == MujocoContact::kNative) {
    const mjModel* m = model_.get();
    mjData* d = data_.get();
    if (!q0.allFinite())
      throw std::invalid_argument("MuJoCo plant: q0 must be finite");
    SetQpos(m, d, q0);
    tool_site_ = mj_name2id(m, mjOBJ_SITE, "tool");
    tool_body_ = m->site_bodyid[tool_site_];
    if (native_) SetNativeContact();
    if (const auto shape = surface_->GetPrimitive();
        native_ && shape &&
        shape->kind == surfaces::SurfacePrimitive::Kind::kHeightMap)
      FillHeightField(*surface_, MakeHeightGrid(*shape), model_.get());
    omega_ = Eigen::VectorXd::Zero(m->nv);
    if (prescribed_) return;
    q_command_ = q0;
    servo_ = MakeJointServo(options.servo, options.motor_limit_Nm);
    // The drive holds the arm from t = 0; the first AdvanceTo updates again
    // with the first command.
    mj_fwdPosition(m, d);
    mj_fwdVelocity(m, d);
    UpdateServo();
    updates_ = 0;
  }

  PlantSample Sample() const override {
    const mjModel* m = model_.get();
    mjData* d = data_.get();
    // The derived quantities of the state now (after a step, or as the
    // prescribed motion set it); with MuJoCo's contact, its force now, under
    // the forces of the next step.
    if (native_) {
      ApplyForces();  // the motors and friction: speeds only
      mj_forward(m, d);
    } else {
      mj_fwdPosition(m, d);
      mj_fwdVelocity(m, d);
    }
    PlantSample out;
    out.t_s = d->time;
    out.q = Eigen::Map<const Eigen::VectorXd>(d->qpos, m->nq);
    out.dq = Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv);
    out.p_WT = ToolPosition();
    out.v_WT = ToolVelocity();
    out.R_WT = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        d->site_xmat + 9 * tool_site_);
    const ToolContact c = ReadContact();
    out.f_W = native_ ? CalcNativeForce() : c.force_W;
    out.n_W = c.n_W;
    out.depth_m = c.depth_m;
    out.depth_rate_m_per_s = c.depth_rate_m_per_s;
    out.stiffness_N_per_m = c.stiffness_N_per_m;
    if (prescribed_) {
      // The torques that keep θ̈ = 0 against gravity, the velocity terms,
      // friction and the contact.
      out.motor_Nm = Eigen::Map<const Eigen::VectorXd>(d->qfrc_bias, m->nv) -
                     CalcFrictionTorques() - ToolForceTorques(c);
    } else {
      out.motor_Nm = motor_Nm_;
      out.q_command = q_command_;
      out.servo_saturated = saturated_;
    }
    return out;
  }

  void SetCommand(const Eigen::VectorXd& omega) override {
    if (omega.size() != model_->nv)
      throw std::invalid_argument(
          "PlantSimulation::SetCommand: omega has the wrong size");
    omega_ = omega;
    if (prescribed_)
      for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = omega[i];
  }

  // Steps to t_s, updating the servo at each of its instants on the way;
  // the command ω is held, and q_command follows it.
  void AdvanceTo(double t_s) override {
    mjModel* m = model_.get();
    mjData* d = data_.get();
    if (prescribed_) {
      const double dt = t_s - d->time;
      if (!(dt >= 0))
        throw std::runtime_error("PlantSimulation::AdvanceTo: time runs back");
      for (int i = 0; i < m->nq; ++i) d->qpos[i] += omega_[i] * dt;
      d->time = t_s;
      return;
    }
    const double h = 1.0 / options_.servo.rate_hz;
    saturated_ = false;
    long steps = 0;
    while (d->time < t_s - 1e-12) {
      if (++steps > kMaxStepsPerAdvance)
        throw std::runtime_error("MuJoCo: more than " +
                                 std::to_string(kMaxStepsPerAdvance) +
                                 " steps for one control tick");
      mj_step1(m, d);
      if (d->time >= next_update_s() - 1e-9 * h) UpdateServo();
      const double t0 = d->time;
      const double t1 = std::min(t_s, next_update_s());
      m->opt.timestep = t1 - t0;
      ApplyForces();
      mj_step2(m, d);
      CheckWarnings();
      q_command_ += omega_ * (d->time - t0);
    }
  }

 private:
  double next_update_s() const {
    return static_cast<double>(updates_) / options_.servo.rate_hz;
  }

  Eigen::Vector3d ToolPosition() const {
    return Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * tool_site_);
  }
  Eigen::Vector3d ToolVelocity() const {
    mjtNum v[6];  // angular, then linear; world axes, at the site
    mj_objectVelocity(model_.get(), data_.get(), mjOBJ_SITE, tool_site_, v, 0);
    return {v[3], v[4], v[5]};
  }
  ToolContact ReadContact() const {
    return CalcToolContact(options_.contact, *surface_, data_->time,
                           ToolPosition(), [&] { return ToolVelocity(); });
  }

  // The servo reads the state mj_step1 computed; its torques are held from
  // now on.
  void UpdateServo() {
    const mjModel* m = model_.get();
    mjData* d = data_.get();
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(d->qpos, m->nq);
    const Eigen::VectorXd dq =
        Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv);
    const ServoOutput out =
        servo_->Update({q, dq, omega_, q_command_}, MujocoArmDynamics(m, d));
    motor_Nm_ = out.torque_Nm;
    saturated_ |= out.saturated;
    ++updates_;
  }

  // −b θ̇ − F_c θ̇ / √(θ̇² + v_s²) per joint at the current speeds.
  Eigen::VectorXd CalcFrictionTorques() const {
    const double v_s = friction_.regularization_rad_per_s;
    Eigen::VectorXd tau(model_->nv);
    for (int i = 0; i < model_->nv; ++i) {
      const double u = data_->qvel[i];
      tau[i] = -friction_.viscous_Nms_per_rad[i] * u -
               friction_.coulomb_Nm[i] * u / std::sqrt(u * u + v_s * v_s);
    }
    return tau;
  }

  // Jᵀ f: the contact force on the tool point as joint torques.
  Eigen::VectorXd ToolForceTorques(const ToolContact& c) const {
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(model_->nv);
    if (c.depth_m <= 0) return tau;
    const Eigen::Vector3d p = ToolPosition();
    const mjtNum torque[3] = {0, 0, 0};
    mj_applyFT(model_.get(), data_.get(), c.force_W.data(), torque, p.data(),
               tool_body_, tau.data());
    return tau;
  }

  // The generalized forces of this step, at its start: the motors, the
  // joints' friction and the contact law on the tool point.
  void ApplyForces() const {
    Eigen::VectorXd tau = motor_Nm_ + CalcFrictionTorques();
    if (!native_) tau += ToolForceTorques(ReadContact());
    for (int i = 0; i < model_->nv; ++i) data_->qfrc_applied[i] = tau[i];
  }

  // MuJoCo's contact parameters for the study's stiffness and damping, on
  // both geoms (a pair mixes its geoms' values).
  void SetNativeContact() {
    mjModel* m = model_.get();
    tool_geom_ = mj_name2id(m, mjOBJ_GEOM, "tool");
    const MujocoContactMapping map = CalcMujocoContactMapping(
        options_.contact.stiffness_N_per_m, options_.contact.damping_Ns_per_m,
        m->body_invweight0[2 * tool_body_]);
    for (int g : {tool_geom_, mj_name2id(m, mjOBJ_GEOM, "surface")}) {
      m->geom_solref[mjNREF * g] = -map.solref_stiffness;
      m->geom_solref[mjNREF * g + 1] = -map.solref_damping;
      const mjtNum solimp[mjNIMP] = {map.impedance, map.impedance, 0.001, 0.5,
                                     2};
      std::copy(solimp, solimp + mjNIMP, m->geom_solimp + mjNIMP * g);
    }
  }

  // The force MuJoCo's contacts put on the tool now, in W.
  Eigen::Vector3d CalcNativeForce() const {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (int i = 0; i < data_->ncon; ++i) {
      const mjContact& con = data_->contact[i];
      if (con.geom1 != tool_geom_ && con.geom2 != tool_geom_) continue;
      mjtNum local[6];
      mj_contactForce(model_.get(), data_.get(), i, local);
      // The frame's rows are the normal (from geom1 to geom2) and the two
      // tangents; the force acts on geom2 along them, on geom1 against.
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>
          frame(con.frame);
      const Eigen::Vector3d on_geom2 =
          frame.transpose() * Eigen::Vector3d(local[0], local[1], local[2]);
      f += con.geom2 == tool_geom_ ? on_geom2 : -on_geom2;
    }
    return f;
  }

  void CheckWarnings() const {
    for (int w : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC})
      if (data_->warning[w].number > 0)
        throw std::runtime_error(
            "MuJoCo: non-finite or huge joint " +
            std::string(w == mjWARN_BADQPOS   ? "positions"
                        : w == mjWARN_BADQVEL ? "speeds"
                                              : "accelerations") +
            " at t = " + std::to_string(data_->time) +
            " s (MuJoCo resets such a simulation; the run stops instead)");
  }

  const PlantOptions options_;
  const std::shared_ptr<const surfaces::Surface> surface_;
  // The run's own model: its time step shortens for a tick that ends
  // between servo updates.
  ModelPtr model_;
  DataPtr data_;
  const JointFriction friction_;  // the URDF's where the study gives none
  int tool_site_{-1}, tool_body_{-1};
  const bool prescribed_, native_;
  int tool_geom_{-1};
  std::unique_ptr<JointServo> servo_;
  Eigen::VectorXd omega_, q_command_, motor_Nm_;
  long updates_{0};        // the next update is at updates_ / rate_hz
  bool saturated_{false};  // since the last AdvanceTo began
};

}  // namespace

namespace {

// The height field's asset, for a height map.
std::string SurfaceAsset(const surfaces::Surface& surface) {
  const std::optional<surfaces::SurfacePrimitive> shape =
      surface.GetPrimitive();
  if (!shape || shape->kind != surfaces::SurfacePrimitive::Kind::kHeightMap)
    return "";
  const HeightGrid g = MakeHeightGrid(*shape);
  const Eigen::Vector3d size = g.hi - g.lo;
  return "  <asset>\n    <hfield name=\"surface\" nrow=\"" +
         std::to_string(g.nrow) + "\" ncol=\"" + std::to_string(g.ncol) +
         "\" size=\"" + Num(size.x() / 2) + " " + Num(size.y() / 2) + " " +
         Num(size.z()) + " 0.05\"/>\n  </asset>\n";
}

// The surface as a MuJoCo geom moved into the material by the tool sphere's
// radius r: a plane shifted along its normal, a sphere or cylinder shrunk, a
// height map's samples moved in along its normals (FillHeightField).
std::string SurfaceGeom(const surfaces::Surface& surface) {
  const std::optional<surfaces::SurfacePrimitive> shape =
      surface.GetPrimitive();
  if (!shape)
    throw std::invalid_argument(
        "MuJoCo's native contact needs a plane, sphere, cylinder or height "
        "map surface");
  const double r = kMujocoToolRadius_m;
  const std::string common = " contype=\"0\" conaffinity=\"1\" group=\"1\"/>\n";
  using Kind = surfaces::SurfacePrimitive::Kind;
  if (shape->kind == Kind::kHeightMap) {
    const HeightGrid g = MakeHeightGrid(*shape);
    const Eigen::Vector3d centre(0.5 * (g.lo.x() + g.hi.x()),
                                 0.5 * (g.lo.y() + g.hi.y()), g.lo.z());
    return "    <geom name=\"surface\" type=\"hfield\" hfield=\"surface\" "
           "pos=\"" +
           Vec(centre) + "\"" + common;
  }
  if (shape->kind == Kind::kPlane)
    return "    <geom name=\"surface\" type=\"plane\" size=\"0 0 1\" pos=\"" +
           Vec(shape->point_W - r * shape->axis_W) + "\" zaxis=\"" +
           Vec(shape->axis_W) + "\"" + common;
  if (!(shape->radius_m > 2 * r))
    throw std::invalid_argument(
        "MuJoCo's native contact needs a surface radius above " + Num(2 * r) +
        " m (the tool sphere's diameter)");
  if (shape->kind == Kind::kSphere)
    return "    <geom name=\"surface\" type=\"sphere\" size=\"" +
           Num(shape->radius_m - r) + "\" pos=\"" + Vec(shape->point_W) + "\"" +
           common;
  // A capsule, whose collision with a sphere MuJoCo computes exactly (its
  // cylinders go through a general convex solver), long enough for its caps
  // to lie beyond any arm's reach.
  return "    <geom name=\"surface\" type=\"capsule\" size=\"" +
         Num(shape->radius_m - r) + " 100\" pos=\"" + Vec(shape->point_W) +
         "\" zaxis=\"" + Vec(shape->axis_W) + "\"" + common;
}

// The tool's sphere, centred on the tool point; frictionless (one contact
// dimension) unless the study's contact has friction.
std::string ToolGeom(const RobotModel& robot, const ContactParams& contact) {
  const bool friction = contact.friction_coefficient > 0;
  return "<geom name=\"tool\" type=\"sphere\" size=\"" +
         Num(kMujocoToolRadius_m) + "\" pos=\"" +
         Vec(robot.X_NT().translation()) +
         "\" contype=\"1\" conaffinity=\"0\" condim=\"" +
         (friction ? "3" : "1") + "\" friction=\"" +
         Num(contact.friction_coefficient) + " 0 0\"/>\n";
}

}  // namespace

std::string MakeMujocoModelXml(const RobotModel& robot,
                               const surfaces::Surface& surface,
                               const PlantOptions& options) {
  const bool native = options.mujoco_contact == MujocoContact::kNative;
  std::ostringstream x;
  // The URDF's names stay out of the text (they are the study's input, not
  // XML); bodies and joints are named by their index.
  x << "<mujoco model=\"arm\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << Num(1.0 / options.servo.rate_hz)
    << "\" integrator=\"Euler\" gravity=\"" << Vec(options.gravity_W) << "\">\n"
    << (native ? "" : "    <flag contact=\"disable\"/>\n") << "  </option>\n"
    << (native ? SurfaceAsset(surface) : "") << "  <worldbody>\n"
    << (native ? SurfaceGeom(surface) : "");
  const int n = robot.num_dofs();
  std::string indent = "    ";
  for (int i = 0; i < n; ++i) {
    const Joint& j = robot.joints()[i];
    const BodyInertia& b = robot.bodies()[i];
    const Eigen::Matrix3d& I = b.I_com;
    x << indent << "<body name=\"link" << i + 1 << "\" " << Pose(j.X_PJ)
      << ">\n"
      << indent << "  <joint name=\"joint" << i + 1
      << "\" type=\"hinge\" limited=\"false\" axis=\"" << Vec(j.axis_J)
      << "\" armature=\""
      << Num(options.armature_kg_m2.size() ? options.armature_kg_m2[i] : 0.0)
      << "\"/>\n"
      << indent << "  <inertial pos=\"" << Vec(b.p_com) << "\" mass=\""
      << Num(b.mass_kg) << "\" fullinertia=\"" << Num(I(0, 0)) << " "
      << Num(I(1, 1)) << " " << Num(I(2, 2)) << " " << Num(I(0, 1)) << " "
      << Num(I(0, 2)) << " " << Num(I(1, 2)) << "\"/>\n";
    indent += "  ";
  }
  x << indent << "<site name=\"tool\" " << Pose(robot.X_NT()) << "/>\n";
  if (native) x << indent << ToolGeom(robot, options.contact);
  for (int i = n; i > 0; --i) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

MujocoContactMapping CalcMujocoContactMapping(double stiffness_N_per_m,
                                              double damping_Ns_per_m,
                                              double inverse_weight) {
  MujocoContactMapping out;
  const double scale = (1 - out.impedance) * inverse_weight;
  out.solref_stiffness = stiffness_N_per_m * scale;
  out.solref_damping = damping_Ns_per_m * scale;
  return out;
}

Eigen::MatrixXd CalcMujocoMassMatrix(const std::string& xml_or_path,
                                     bool is_file, const Eigen::VectorXd& q) {
  const ModelPtr m = LoadModel(xml_or_path, is_file);
  const DataPtr d(mj_makeData(m.get()));
  SetQpos(m.get(), d.get(), q);
  mj_fwdPosition(m.get(), d.get());
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(
      m->nv, m->nv);
  mj_fullM(m.get(), M.data(), d->qM);
  return M;
}

double CalcMujocoToolInverseWeight(const std::string& xml) {
  const ModelPtr m = LoadModel(xml, false);
  return m->body_invweight0[2 * m->site_bodyid[mj_name2id(m.get(), mjOBJ_SITE,
                                                          "tool")]];
}

std::unique_ptr<PlantSimulation> StartMujocoPlant(
    const RobotModel& robot, std::shared_ptr<const surfaces::Surface> surface,
    const PlantOptions& options, const Eigen::VectorXd& q0) {
  if (!surface) throw std::invalid_argument("MuJoCo plant: no surface");
  if (std::string error; !options.IsValid(robot.num_dofs(), &error))
    throw std::invalid_argument("MuJoCo plant: " + error);
  return std::make_unique<MujocoPlantRun>(robot, std::move(surface), options,
                                          q0);
}

}  // namespace mfstudy::model
