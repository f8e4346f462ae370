#include "study/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "model/kinematics.h"
#include "study/experiments.h"
#include "study/json_reader.h"
#include "study/paper_comparison.h"

namespace mfstudy::study {
namespace {

using internal::Reader;
using nlohmann::json;
namespace fs = std::filesystem;

std::string ResolvePath(const std::string& study_path, const std::string& p) {
  const fs::path path(p);
  if (path.is_absolute()) return path.string();
  return (fs::path(study_path).parent_path() / path)
      .lexically_normal()
      .string();
}

model::RobotModel ReadRobot(Reader r, RobotConfig* cfg) {
  cfg->urdf_path = ResolvePath(r.file(), r.String("urdf"));
  cfg->tool_link = r.String("tool_link");
  const std::string task = r.String("task_space", "xyz", {"xy", "xyz"});
  cfg->task_space =
      task == "xy" ? model::TaskSpace::kXY : model::TaskSpace::kXYZ;
  r.Finish();
  if (!fs::exists(cfg->urdf_path))
    r.Fail("urdf", "file not found: " + cfg->urdf_path);
  try {
    return model::RobotModel::LoadUrdf(cfg->urdf_path, cfg->tool_link,
                                       cfg->task_space);
  } catch (const std::invalid_argument& e) {
    r.Fail("urdf", e.what());
  }
}

void ReadSurface(Reader r, SurfaceConfig* cfg) {
  cfg->type = r.String("type", std::nullopt, {"plane", "cylinder", "mesh"});
  if (cfg->type == "mesh") {
    cfg->mesh_path = ResolvePath(r.file(), r.String("path"));
    cfg->require_closed = r.Bool("require_closed", false);
    if (!fs::exists(cfg->mesh_path))
      r.Fail("path", "file not found: " + cfg->mesh_path);
  } else if (cfg->type == "plane") {
    cfg->plane.point_W = r.Vector("point", 3, Eigen::Vector3d::Zero());
    cfg->plane.normal_W = r.Vector("normal", 3);
    if (cfg->plane.normal_W.norm() < 1e-12)
      r.Fail("normal", "must be a non-zero vector");
  } else {
    cfg->cylinder.center_W = r.Vector("center", 3);
    cfg->cylinder.axis_W = r.Vector("axis", 3, Eigen::Vector3d::UnitZ());
    if (cfg->cylinder.axis_W.norm() < 1e-12)
      r.Fail("axis", "must be a non-zero vector");
    cfg->cylinder.radius_m = r.Positive("radius_m");
  }
  r.Finish();
}

void ReadReference(Reader r, int m, ReferenceConfig* cfg) {
  cfg->type = r.String("type", std::nullopt,
                       {"fixed_point", "trajectory", "arc", "surface_path"});
  if (cfg->type == "surface_path") {
    const json& pts = r.Get("waypoints");
    if (!pts.is_array() || pts.size() < 2)
      r.Fail("waypoints", "must be an array of >= 2 points");
    for (size_t i = 0; i < pts.size(); ++i) {
      if (!pts[i].is_array() || static_cast<int>(pts[i].size()) != m)
        r.Fail("waypoints", "point " + std::to_string(i) + " must have " +
                                std::to_string(m) + " numbers");
      Eigen::VectorXd p(m);
      for (int k = 0; k < m; ++k) {
        if (!pts[i][k].is_number())
          r.Fail("waypoints", "entries must be numbers");
        p[k] = pts[i][k].get<double>();
      }
      cfg->waypoints.push_back(p);
    }
    cfg->speed_m_per_s = r.Positive("speed_m_per_s");
    cfg->start_s = r.NonNegative("start_s", 0.0);
    cfg->force_N = r.NonNegative("force_N");
  } else if (cfg->type == "fixed_point") {
    cfg->x_d = r.Vector("x_d", m);
    cfg->F_d = r.Vector("F_d", m);
    cfg->force_amplitude = r.NonNegative("force_amplitude", 0.0);
    cfg->force_omega_rad_per_s = r.NonNegative("force_omega_rad_per_s", 0.0);
  } else if (cfg->type == "trajectory") {
    cfg->center = r.Vector("center", m);
    cfg->cos_amplitude = r.Vector("cos_amplitude", m, Eigen::VectorXd::Zero(m));
    cfg->sin_amplitude = r.Vector("sin_amplitude", m, Eigen::VectorXd::Zero(m));
    cfg->omega_rad_per_s = r.Number("omega_rad_per_s");
    cfg->F_d = r.Vector("F_d", m);
  } else {
    cfg->center = r.Vector("center", m);
    cfg->radius_m = r.Positive("radius_m");
    cfg->phi_start_rad = r.Number("phi_start_rad");
    cfg->phi_end_rad = r.Number("phi_end_rad");
    cfg->move_s = r.Positive("move_s");
    cfg->force_N = r.NonNegative("force_N");
  }
  r.Finish();
}

void ReadOrientation(Reader r, bool present, const Eigen::Vector3d& z0,
                     OrientationConfig* o) {
  o->enabled = present;
  o->z_d = r.Vector("axis", 3, z0);
  if (o->z_d.norm() < 1e-12) r.Fail("axis", "must be a non-zero vector");
  o->z_d.normalize();
  o->gain_per_s = r.Positive("gain_per_s", 8.0);
  r.Finish();
}

void ReadGains(Reader r, control::Gains* gains, double* eps) {
  gains->k = r.Positive("k", 8.0);
  gains->alpha = r.Positive("alpha", 10.0);
  gains->beta = r.Positive("beta", 10.0);
  *eps = r.Positive("eps", 0.005);
  r.Finish();
}

void ReadLimits(Reader r, const model::RobotModel& robot,
                control::JointBounds* b) {
  const int n = robot.num_dofs();
  Eigen::VectorXd q_min(n), q_max(n), dq(n), tau(n);
  for (int i = 0; i < n; ++i) {
    const model::JointLimits& l = robot.joints()[i].limits;
    q_min[i] = l.q_min_rad;
    q_max[i] = l.q_max_rad;
    dq[i] = l.dq_max_rad_per_s;
    tau[i] = l.tau_max_Nm;
  }
  b->q_min = r.Vector("q_min", n, q_min);
  b->q_max = r.Vector("q_max", n, q_max);
  b->dq_max = r.Vector("dq_max", n, dq);
  b->dq_min = r.Vector("dq_min", n, Eigen::VectorXd(-b->dq_max));
  b->tau_max = r.Vector("tau_max", n, tau);
  b->tau_min = r.Vector("tau_min", n, Eigen::VectorXd(-b->tau_max));
  r.Finish();
  auto check = [&](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                   const std::string& key, const std::string& lo_name) {
    for (int i = 0; i < n; ++i) {
      if (!(lo[i] < hi[i])) {
        r.Fail(key, "entry " + std::to_string(i) + " must be > " + lo_name +
                        "[" + std::to_string(i) + "] (min must be < max)");
      }
    }
  };
  check(b->q_min, b->q_max, "q_max", "q_min");
  check(b->dq_min, b->dq_max, "dq_max", "dq_min");
  check(b->tau_min, b->tau_max, "tau_max", "tau_min");
}

void ReadPlant(Reader r, int n, model::PlantOptions* p) {
  const std::string tracking =
      r.String("tracking", "prescribed", {"prescribed", "servo"});
  p->tracking = tracking == "servo" ? model::Tracking::kServo
                                    : model::Tracking::kPrescribed;
  const std::string law = r.String("contact_law", "kelvin_voigt",
                                   {"linear", "kelvin_voigt", "hunt_crossley"});
  p->contact.law = law == "linear"          ? model::ContactLaw::kLinear
                   : law == "hunt_crossley" ? model::ContactLaw::kHuntCrossley
                                            : model::ContactLaw::kKelvinVoigt;
  p->contact.stiffness_N_per_m = r.Positive("stiffness_N_per_m");
  p->contact.damping_Ns_per_m = r.NonNegative("damping_Ns_per_m", 0.0);
  p->contact.exponent = r.Positive("exponent", 1.5);
  p->contact.friction_coefficient = r.NonNegative("friction_coefficient", 0.0);
  p->contact.friction_regularization_m_per_s =
      r.Positive("friction_regularization_m_per_s", 1e-3);
  p->gravity_W = r.Vector("gravity_m_per_s2", 3, Eigen::Vector3d(0, 0, -9.81));
  p->servo_gain_per_s = r.Positive("servo_gain_per_s", 100.0);
  p->motor_limit_Nm =
      r.Vector("motor_limit_Nm", n, Eigen::VectorXd::Constant(n, 1e6));
  if ((p->motor_limit_Nm.array() <= 0).any())
    r.Fail("motor_limit_Nm", "entries must be > 0");
  p->integrator_accuracy = r.Positive("integrator_accuracy", 1e-6);
  if (p->integrator_accuracy > 1e-2)
    r.Fail("integrator_accuracy", "must be <= 1e-2");
  r.Finish();
}

void ReadJmpi(Reader r, control::JmpiParams* p) {
  p->kappa = r.NonNegative("kappa", 1.0);
  p->lambda_max = r.NonNegative("lambda_max", 0.01);
  p->sigma_threshold = r.Positive("sigma_threshold", 0.02);
  r.Finish();
}

void ReadController(Reader r, double plant_k_f, ControllerConfig* c) {
  c->variant_name = r.String("variant", "rnn", {"rnn", "rnn_noopt", "jmpi"});
  c->variant = c->variant_name == "rnn"         ? Variant::kRnn
               : c->variant_name == "rnn_noopt" ? Variant::kRnnNoOpt
                                                : Variant::kJmpi;
  c->formulation.optimise = c->variant != Variant::kRnnNoOpt;
  const std::string form =
      r.String("formulation", "conditioned", {"conditioned", "literal"});
  c->formulation.rows = form == "literal" ? control::Formulation::kLiteral
                                          : control::Formulation::kConditioned;
  c->formulation.rho = r.NonNegative("rho", form == "literal" ? 0.0 : 0.05);
  c->formulation.row_scale = r.Positive("row_scale", 10.0);
  c->mode_name =
      r.String("mode", "converged", {"converged", "sampled", "continuous"});
  c->mode = c->mode_name == "sampled"      ? RnnMode::kSampled
            : c->mode_name == "continuous" ? RnnMode::kContinuous
                                           : RnnMode::kConverged;
  c->updates_per_tick = r.Integer("updates_per_tick", 1, 1);
  c->max_substep_s = r.NonNegative("max_substep_s", 0.0);
  ReadJmpi(r.Object("jmpi"), &c->jmpi);
  c->certify = r.Bool("certify", true);
  c->rnn.kkt_tolerance = r.Positive("kkt_tolerance", 1e-10);
  c->rnn.max_newton_iterations = r.Integer("max_newton_iterations", 30, 1);
  c->k_f_N_per_m = r.Positive("k_f_N_per_m", plant_k_f);
  r.Finish();
}

RunConfig ReadRun(const json& merged, const std::string& file,
                  const std::string& where, const std::string& case_name,
                  const std::string& run_name) {
  RunConfig cfg;
  cfg.case_name = case_name;
  cfg.run_name = run_name;
  Reader r(merged, file, where);
  r.String("name");
  const model::RobotModel robot = ReadRobot(r.Object("robot"), &cfg.robot);
  const int n = robot.num_dofs(), m = robot.task_dim();
  ReadSurface(r.Object("surface"), &cfg.surface);
  ReadReference(r.Object("reference"), m, &cfg.reference);
  cfg.q0 = r.Vector("q0", n);
  const bool hold = r.Has("orientation");
  ReadOrientation(r.Object("orientation"), hold,
                  model::CalcChainPose(robot, cfg.q0).X_WT.linear().col(2),
                  &cfg.orientation);
  ReadGains(r.Object("gains"), &cfg.gains, &cfg.controller.eps_s);
  ReadLimits(r.Object("limits"), robot, &cfg.bounds);
  ReadPlant(r.Object("plant"), n, &cfg.plant);
  {
    Reader sr = r.Object("sensors");
    SensorConfig& sc = cfg.sensors;
    sc.force_noise_N = sr.NonNegative("force_noise_N", 0.0);
    sc.force_bias_N = sr.Number("force_bias_N", 0.0);
    sc.force_quantization_N = sr.NonNegative("force_quantization_N", 0.0);
    sc.encoder_noise_rad = sr.NonNegative("encoder_noise_rad", 0.0);
    sc.encoder_bias_rad = sr.Number("encoder_bias_rad", 0.0);
    sc.encoder_quantization_rad =
        sr.NonNegative("encoder_quantization_rad", 0.0);
    sr.Finish();
  }
  ReadController(r.Object("controller"), cfg.plant.contact.stiffness_N_per_m,
                 &cfg.controller);
  cfg.control_rate_hz = r.Positive("control_rate_hz", 1000.0);
  cfg.duration_s = r.Positive("duration_s");
  cfg.settle_s = r.NonNegative("settle_s", 0.0);
  if (cfg.settle_s >= cfg.duration_s)
    r.Fail("settle_s", "must be < duration_s");
  cfg.seed = static_cast<std::uint64_t>(r.Integer("seed", 0, 0));
  if (r.Has("paper")) cfg.paper = r.Get("paper");
  if (r.Has("experiment")) {
    cfg.experiment = r.Get("experiment");
    ValidateExperiment(cfg.experiment, r.file(), r.Path(""));
  }
  if (r.Has("frames_s")) {
    const json& f = r.Get("frames_s");
    if (!f.is_array()) r.Fail("frames_s", "must be an array of times [s]");
    for (const json& t : f) {
      if (!t.is_number() || t.get<double>() < 0 ||
          t.get<double>() > cfg.duration_s)
        r.Fail("frames_s", "times must be numbers in [0, duration_s]");
      cfg.frame_times_s.push_back(t.get<double>());
    }
  }
  if (cfg.duration_s * cfg.control_rate_hz > 1e8) {
    r.Fail("duration_s", "duration_s * control_rate_hz must be <= 1e8 ticks");
  }
  r.Finish();
  cfg.resolved = merged;
  return cfg;
}

void RejectNulls(const json& j, const Reader& r, const std::string& path) {
  for (const auto& item : j.items()) {
    const std::string key = path.empty() ? item.key() : path + "." + item.key();
    if (item.value().is_null())
      r.Fail(key, "null is not a value; leave the key out instead");
    if (item.value().is_object()) RejectNulls(item.value(), r, key);
  }
}

}  // namespace

StudyConfig ParseStudy(const std::string& text, const std::string& path) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw ConfigError(path + ": not valid JSON: " + e.what());
  }
  StudyConfig study;
  study.source_path = path;
  Reader top(root, path, "");
  study.name = top.String("study");
  if (study.name.empty() ||
      study.name.find_first_of("/\\") != std::string::npos ||
      study.name[0] == '.') {
    top.Fail("study", "must be a non-empty name without '/' or a leading '.'");
  }
  top.String("description", "");
  const json& cases = top.Get("cases");
  if (!cases.is_array() || cases.empty())
    top.Fail("cases", "must be a non-empty array");
  top.Finish();

  std::set<std::string> case_names;
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const std::string cwhere = "cases[" + std::to_string(ci) + "]";
    Reader c(cases[ci], path, cwhere);
    const std::string case_name = c.String("name");
    if (!case_names.insert(case_name).second)
      c.Fail("name", "duplicate case name");
    const json& runs = c.Get("runs");
    if (!runs.is_array() || runs.empty())
      c.Fail("runs", "must be a non-empty array");
    json base = cases[ci];
    base.erase("runs");
    std::set<std::string> run_names;
    for (size_t ri = 0; ri < runs.size(); ++ri) {
      const std::string rwhere = cwhere + ".runs[" + std::to_string(ri) + "]";
      Reader rr(runs[ri], path, rwhere);
      const std::string run_name = rr.String("name");
      if (run_name.empty() ||
          run_name.find_first_of("/\\") != std::string::npos)
        rr.Fail("name", "must be a non-empty name without '/'");
      if (!run_names.insert(run_name).second)
        rr.Fail("name", "duplicate run name");
      json patch = runs[ri];
      patch.erase("name");
      // Merge-patch semantics would silently drop a null key (a typo included).
      RejectNulls(patch, rr, "");
      json merged = base;
      merged.merge_patch(patch);
      study.runs.push_back(ReadRun(
          merged, path, cwhere + "(" + case_name + ").runs[" + run_name + "]",
          case_name, run_name));
      study.runs.back().resolved["run"] = run_name;
    }
    if (cases[ci].contains("paper")) {
      ValidatePaperSpec(
          cases[ci]["paper"],
          std::vector<std::string>(run_names.begin(), run_names.end()), path,
          cwhere + "(" + case_name + ")");
    }
  }
  return study;
}

StudyConfig LoadStudy(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open study file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseStudy(ss.str(), path);
}

}  // namespace mfstudy::study
