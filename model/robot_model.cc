#include "model/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace mfstudy::model {

std::string_view ToString(TaskSpace task) {
  switch (task) {
    case TaskSpace::kXY:
      return "xy";
    case TaskSpace::kXYZ:
      return "xyz";
  }
  return "unknown";
}
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x,
                                  pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() << pose.position.x, pose.position.y, pose.position.z;
  return X;
}

// The link's collision shapes as capsules containing them, in a frame F with
// X_FL placing the link; meshes are not read.
std::vector<LinkCapsule> CapsulesInFrame(const urdf::Link& link, int body,
                                         const Eigen::Isometry3d& X_FL) {
  std::vector<LinkCapsule> out;
  for (const urdf::CollisionSharedPtr& c : link.collision_array) {
    if (!c || !c->geometry) continue;
    const Eigen::Isometry3d X_FG = X_FL * ToIsometry(c->origin);
    LinkCapsule cap;
    cap.link = link.name;
    cap.body = body;
    cap.from_urdf = true;
    Eigen::Vector3d half_axis = Eigen::Vector3d::Zero();
    switch (c->geometry->type) {
      case urdf::Geometry::SPHERE:
        cap.radius_m = static_cast<const urdf::Sphere&>(*c->geometry).radius;
        break;
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
        cap.radius_m = cyl.radius;
        half_axis = Eigen::Vector3d(0, 0, 0.5 * cyl.length);
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*c->geometry);
        const Eigen::Vector3d d(box.dim.x, box.dim.y, box.dim.z);
        Eigen::Index k;
        d.maxCoeff(&k);
        half_axis[k] = 0.5 * d[k];
        Eigen::Vector3d rest = d;
        rest[k] = 0;
        cap.radius_m = 0.5 * rest.norm();
        break;
      }
      default:
        continue;
    }
    if (!(cap.radius_m >= 0) || !std::isfinite(cap.radius_m) ||
        !half_axis.allFinite())
      continue;
    cap.a_B = X_FG * (-half_axis);
    cap.b_B = X_FG * half_axis;
    out.push_back(cap);
  }
  return out;
}

// Mass properties of `link` expressed in a frame F with X_FL placing the link.
BodyInertia InertiaInFrame(const urdf::Link& link,
                           const Eigen::Isometry3d& X_FL) {
  BodyInertia b;
  if (!link.inertial) return b;
  const urdf::Inertial& in = *link.inertial;
  const Eigen::Isometry3d X_FC = X_FL * ToIsometry(in.origin);
  Eigen::Matrix3d I_C;
  I_C << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  b.mass_kg = in.mass;
  b.p_com = X_FC.translation();
  b.I_com = X_FC.linear() * I_C * X_FC.linear().transpose();
  return b;
}

// Combines two bodies' mass properties (parallel-axis theorem).
BodyInertia Merge(const BodyInertia& a, const BodyInertia& b) {
  const double m = a.mass_kg + b.mass_kg;
  if (m <= 0) return a;
  BodyInertia c;
  c.mass_kg = m;
  c.p_com = (a.mass_kg * a.p_com + b.mass_kg * b.p_com) / m;
  auto shift = [&](const BodyInertia& x) {
    const Eigen::Vector3d d = x.p_com - c.p_com;
    return Eigen::Matrix3d(
        x.I_com + x.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() -
                               d * d.transpose()));
  };
  c.I_com = shift(a) + shift(b);
  return c;
}

std::string JointTypeName(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "of an unknown type";
  }
}

// The capsules the arm is checked with: the last body's dropped (it carries
// the tool), and for each other body without URDF shapes the segment from its
// joint to the next (link names: the URDF's child link of that joint).
std::vector<LinkCapsule> CheckedCapsules(const RobotModel& model) {
  std::vector<LinkCapsule> out;
  const int n = model.num_dofs();
  for (int body = 0; body + 1 < n; ++body) {
    bool any = false;
    for (const LinkCapsule& c : model.link_capsules()) {
      if (c.body != body) continue;
      out.push_back(c);
      any = true;
    }
    if (any) continue;
    LinkCapsule c;
    c.link = model.joints()[body].child_link;
    c.body = body;
    c.b_B = model.joints()[body + 1].X_PJ.translation();
    out.push_back(c);
  }
  return out;
}

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

// urdfdom reports what it cannot parse (a mass of "nan", say) through
// console_bridge and goes on: those reports are errors here. console_bridge's
// handler is global, so parses take turns.
class ParseErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*,
           int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      errors += (errors.empty() ? "" : "; ") + text;
  }
  std::string errors;
};

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& path) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  ParseErrors errors;
  console_bridge::useOutputHandler(&errors);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  console_bridge::restorePreviousOutputHandler();
  if (!errors.errors.empty()) Fail(path, "urdfdom: " + errors.errors);
  return urdf;
}

// Physical mass properties: a finite mass in [0, kMaxLinkMass_kg] and a
// finite inertia whose principal moments are ≥ 0, obey the triangle
// inequality (each at most the sum of the other two), within round-off, and
// are, on the chain, at most the mass times kMaxGyrationRadius_m² (a link
// with inertia has mass: Simbody cannot move a massless body that resists
// turning).
void CheckInertial(const std::string& path, const urdf::Link& link,
                   bool on_chain) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const std::string where = "link \"" + link.name + "\": ";
  if (!std::isfinite(in.mass) || in.mass < 0)
    Fail(path, where + "mass = " + std::to_string(in.mass) +
                   ": must be finite and >= 0");
  // Beyond this the parallel-axis shifts of the other links' inertias are
  // lost in round-off beside it.
  constexpr double kMaxLinkMass_kg = 1e6;
  if (in.mass > kMaxLinkMass_kg) {
    std::ostringstream m;
    m << in.mass;
    Fail(path, where + "mass = " + m.str() + ": must be <= 1e6 kg");
  }
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) Fail(path, where + "inertia: must be finite");
  const Eigen::Vector3d moments =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const double tol = 1e-9 * std::max(1.0, moments.cwiseAbs().maxCoeff());
  if (moments.minCoeff() < -tol)
    Fail(path, where + "inertia: principal moments must be >= 0");
  if (moments[0] + moments[1] < moments[2] - tol)
    Fail(path, where +
                   "inertia: principal moments must obey the triangle "
                   "inequality (each at most the sum of the other two)");
  constexpr double kMaxGyrationRadius_m = 10;
  if (on_chain && moments[2] > 0 &&
      moments[2] > in.mass * kMaxGyrationRadius_m * kMaxGyrationRadius_m) {
    std::ostringstream m;
    m << "inertia: principal moment " << moments[2] << " kg m^2 with mass "
      << in.mass
      << " kg: must be at most the mass times (10 m)^2 (a link with "
         "inertia has mass)";
    Fail(path, where + m.str());
  }
}

// Every link's mass properties are checked; a link with mass off the chain
// from the root to the tool would be left out of the dynamics: refused.
void CheckLinks(const std::string& path, const urdf::ModelInterface& urdf,
                const std::vector<urdf::LinkConstSharedPtr>& chain) {
  std::vector<urdf::LinkSharedPtr> links;
  urdf.getLinks(links);
  for (const urdf::LinkSharedPtr& l : links) {
    const bool on_chain =
        std::any_of(chain.begin(), chain.end(),
                    [&](const urdf::LinkConstSharedPtr& c) { return c == l; });
    CheckInertial(path, *l, on_chain);
    if (!on_chain && l->inertial && l->inertial->mass > 0)
      Fail(path, "link \"" + l->name + "\" (mass " +
                     std::to_string(l->inertial->mass) +
                     " kg) is not on the chain from the root to the tool: "
                     "its mass would be left out of the dynamics");
  }
}

}  // namespace

RobotModel RobotModel::LoadUrdf(const std::string& urdf_path,
                                const std::string& tool_link, TaskSpace task) {
  std::error_code ec;
  if (std::filesystem::is_directory(urdf_path, ec))
    Fail(urdf_path, "is a folder, not a URDF file");
  if (!std::ifstream(urdf_path).good())
    Fail(urdf_path, "cannot open URDF file");
  const urdf::ModelInterfaceSharedPtr urdf = ParseUrdf(urdf_path);
  if (!urdf)
    Fail(urdf_path, "not a valid URDF document (urdfdom could not parse it)");
  urdf::LinkConstSharedPtr tip = urdf->getLink(tool_link);
  if (!tip)
    Fail(urdf_path, "robot.tool_link = \"" + tool_link + "\": no such link");

  // Walk from the tool up to the root, then replay root -> tool. A chain
  // longer than the links there are is a cycle (urdfdom lets one through).
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = tip; l; l = l->getParent()) {
    if (path.size() > urdf->links_.size())
      Fail(urdf_path,
           "the links' parents form a cycle above \"" + tool_link + "\"");
    path.push_back(l);
  }
  std::reverse(path.begin(), path.end());
  CheckLinks(urdf_path, *urdf, path);

  RobotModel model;
  model.name_ = urdf->getName();
  model.task_ = task;
  // X_accum: frame of the current link relative to the last moving frame.
  Eigen::Isometry3d X_accum = Eigen::Isometry3d::Identity();
  for (size_t i = 1; i < path.size(); ++i) {
    const urdf::Joint& uj = *path[i]->parent_joint;
    const Eigen::Isometry3d X_PC =
        ToIsometry(uj.parent_to_joint_origin_transform);
    if (uj.type == urdf::Joint::FIXED) {
      X_accum = X_accum * X_PC;
      if (!model.joints_.empty()) {
        model.bodies_.back() =
            Merge(model.bodies_.back(), InertiaInFrame(*path[i], X_accum));
        for (LinkCapsule& c :
             CapsulesInFrame(*path[i], model.num_dofs() - 1, X_accum))
          model.capsules_.push_back(std::move(c));
      }
      continue;
    }
    const bool continuous = uj.type == urdf::Joint::CONTINUOUS;
    if (uj.type != urdf::Joint::REVOLUTE && !continuous) {
      Fail(urdf_path, "joint \"" + uj.name + "\" is " + JointTypeName(uj.type) +
                          ": only revolute, continuous and fixed joints are "
                          "supported");
    }
    if (uj.mimic) {
      Fail(urdf_path, "joint \"" + uj.name + "\" mimics \"" +
                          uj.mimic->joint_name +
                          "\": mimic joints are not supported");
    }
    if (!uj.limits)
      Fail(urdf_path, "joint \"" + uj.name + "\": missing <limit>" +
                          (continuous ? " (velocity and effort)" : ""));
    Joint j;
    j.name = uj.name;
    j.child_link = uj.child_link_name;
    j.X_PJ = X_accum * X_PC;
    j.axis_J << uj.axis.x, uj.axis.y, uj.axis.z;
    if (std::abs(j.axis_J.norm() - 1.0) > 1e-9) {
      Fail(urdf_path, "joint \"" + uj.name + "\": axis must be a unit vector");
    }
    // A continuous joint turns without end: its URDF lower and upper are
    // ignored (as ROS does).
    constexpr double kInf = std::numeric_limits<double>::infinity();
    j.limits = {continuous ? -kInf : uj.limits->lower,
                continuous ? kInf : uj.limits->upper, uj.limits->velocity,
                uj.limits->effort};
    if ((!continuous && (!std::isfinite(j.limits.q_min_rad) ||
                         !std::isfinite(j.limits.q_max_rad))) ||
        !(j.limits.dq_max_rad_per_s > 0) ||
        !std::isfinite(j.limits.dq_max_rad_per_s) ||
        !(j.limits.tau_max_Nm > 0) || !std::isfinite(j.limits.tau_max_Nm)) {
      Fail(urdf_path, "joint \"" + uj.name +
                          "\": limits must be finite, velocity and effort > 0");
    }
    if (!(j.limits.q_min_rad < j.limits.q_max_rad)) {
      Fail(urdf_path, "joint \"" + uj.name + "\": limit lower must be < upper");
    }
    if (uj.dynamics) {
      j.dynamics = {uj.dynamics->damping, uj.dynamics->friction};
      if (!(j.dynamics.damping_Nms_per_rad >= 0 &&
            j.dynamics.damping_Nms_per_rad <= 1e6 &&
            j.dynamics.friction_Nm >= 0 && j.dynamics.friction_Nm <= 1e6))
        Fail(urdf_path, "joint \"" + uj.name +
                            "\": dynamics damping and friction must be in "
                            "[0, 1e6]");
    }
    model.joints_.push_back(j);
    model.bodies_.push_back(
        InertiaInFrame(*path[i], Eigen::Isometry3d::Identity()));
    for (LinkCapsule& c : CapsulesInFrame(*path[i], model.num_dofs() - 1,
                                          Eigen::Isometry3d::Identity()))
      model.capsules_.push_back(std::move(c));
    X_accum.setIdentity();
  }
  if (model.joints_.empty())
    Fail(urdf_path, "no revolute or continuous joint between root and tool");
  model.X_NT_ = X_accum;
  model.capsules_ = CheckedCapsules(model);
  return model;
}

}  // namespace mfstudy::model
