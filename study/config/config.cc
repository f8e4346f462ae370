#include "study/config/config.h"

#include <fnmatch.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "model/inverse_kinematics.h"
#include "model/kinematics.h"
#include "study/config/json_reader.h"
#include "study/config/sweep.h"

namespace mfstudy::study {
namespace {

// Bounds on a run's work, checked before it starts.
constexpr int kMaxUpdatesPerTick = 1000;
constexpr double kMaxUpdatesPerRun = 1e9;

using internal::Reader;
using nlohmann::json;
namespace fs = std::filesystem;

constexpr std::array<ReferenceType, 4> kReferenceTypes = {
    ReferenceType::kFixedPoint, ReferenceType::kTrajectory, ReferenceType::kArc,
    ReferenceType::kSurfacePath};
constexpr std::array<Variant, 3> kVariants = {Variant::kRnn, Variant::kRnnNoOpt,
                                              Variant::kJmpi};
constexpr std::array<RnnMode, 3> kRnnModes = {
    RnnMode::kConverged, RnnMode::kSampled, RnnMode::kContinuous};
constexpr std::array<control::Formulation, 2> kFormulations = {
    control::Formulation::kConditioned, control::Formulation::kLiteral};
constexpr std::array<model::Tracking, 2> kTrackings = {
    model::Tracking::kPrescribed, model::Tracking::kServo};
constexpr std::array<model::TaskSpace, 2> kTaskSpaces = {
    model::TaskSpace::kXY, model::TaskSpace::kXYZ};

// What a study reads once and its runs share: robot models by (URDF, tool,
// task space), meshes by file.
struct StudyInputs {
  std::map<std::string, std::shared_ptr<const model::RobotModel>> robots;
  MeshCache meshes;
};

void ReadRobot(Reader r, StudyInputs* inputs, RobotConfig* cfg) {
  cfg->urdf_path = r.FilePath("urdf");
  cfg->tool_link = r.String("tool_link");
  cfg->task_space = r.Enum("task_space", cfg->task_space, kTaskSpaces);
  cfg->link_radius_m = r.NonNegative("link_radius_m", cfg->link_radius_m);
  if (!(cfg->link_radius_m <= 1)) r.Fail("link_radius_m", "must be <= 1 m");
  r.Finish();
  const std::string key = cfg->urdf_path + '\n' + cfg->tool_link + '\n' +
                          std::string(model::ToString(cfg->task_space));
  if (auto it = inputs->robots.find(key); it != inputs->robots.end()) {
    cfg->model = it->second;
    return;
  }
  if (!fs::exists(cfg->urdf_path))
    r.Fail("urdf", "file not found: " + cfg->urdf_path);
  if (fs::is_directory(cfg->urdf_path))
    r.Fail("urdf", "is a folder, not a URDF file: " + cfg->urdf_path);
  try {
    cfg->model =
        std::make_shared<const model::RobotModel>(model::RobotModel::LoadUrdf(
            cfg->urdf_path, cfg->tool_link, cfg->task_space));
  } catch (const std::invalid_argument& e) {
    r.Fail("urdf", e.what());
  }
  inputs->robots[key] = cfg->model;
}

std::vector<Eigen::VectorXd> ReadWaypoints(Reader* r, int m) {
  const json& pts = r->Get("waypoints");
  if (!pts.is_array() || pts.size() < 2)
    r->Fail("waypoints", "must be an array of >= 2 points");
  std::vector<Eigen::VectorXd> out;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].is_array() || static_cast<int>(pts[i].size()) != m)
      r->Fail("waypoints", "point " + std::to_string(i) + " must have " +
                               std::to_string(m) + " numbers");
    Eigen::VectorXd p(m);
    for (int k = 0; k < m; ++k) {
      if (!pts[i][k].is_number())
        r->Fail("waypoints", "entries must be numbers");
      p[k] = pts[i][k].get<double>();
    }
    out.push_back(p);
  }
  return out;
}

// Magnitudes no study of an arm has (positions beyond 1 km, forces beyond
// 1 MN, ...): refused, so that no run computes with them.
void CheckReferenceMagnitudes(const Reader& r, const ReferenceConfig& c) {
  auto at_most = [&](const char* key, double value, double limit,
                     const char* unit) {
    if (!(std::abs(value) <= limit)) {
      char text[64];
      std::snprintf(text, sizeof text, "must be at most %g %s in magnitude",
                    limit, unit);
      r.Fail(key, text);
    }
  };
  auto vector_at_most = [&](const char* key, const Eigen::VectorXd& v,
                            double limit, const char* unit) {
    if (v.size() > 0) at_most(key, v.cwiseAbs().maxCoeff(), limit, unit);
  };
  vector_at_most("x_d", c.x_d, 1e3, "m");
  vector_at_most("center", c.center, 1e3, "m");
  vector_at_most("cos_amplitude", c.cos_amplitude, 1e3, "m");
  vector_at_most("sin_amplitude", c.sin_amplitude, 1e3, "m");
  for (const Eigen::VectorXd& p : c.waypoints)
    vector_at_most("waypoints", p, 1e3, "m");
  at_most("force_N", c.force_N, 1e6, "N");
  at_most("radius_m", c.radius_m, 1e3, "m");
  at_most("phi_start_rad", c.phi_start_rad, 1e3, "rad");
  at_most("phi_end_rad", c.phi_end_rad, 1e3, "rad");
  at_most("speed_m_per_s", c.speed_m_per_s, 1e3, "m/s");
  at_most("omega_rad_per_s", c.omega_rad_per_s, 1e4, "rad/s");
  at_most("force_omega_rad_per_s", c.force_omega_rad_per_s, 1e4, "rad/s");
  at_most("force_amplitude", c.force_amplitude, 1e3, "");
  if (c.type == ReferenceType::kArc && !(c.move_s >= 1e-3))
    r.Fail("move_s", "must be >= 1e-3 s");
}

// Every reference type names its force one way (docs/studies.md, "Force"):
// the vector F_d of earlier versions is refused with its replacement.
void RefuseForceVector(const Reader& r) {
  if (r.Has("F_d"))
    r.Fail("F_d",
           "replaced by force_N: how hard the tool presses on the surface "
           "[N, >= 0], along the surface's inward normal (F_d = -force_N n; "
           "F_d [0, -10] on a plane of normal [0, 1, 0] is force_N 10)");
}

void ReadReference(Reader r, int m, ReferenceConfig* cfg) {
  cfg->type = r.Enum<ReferenceType>("type", std::nullopt, kReferenceTypes);
  switch (cfg->type) {
    case ReferenceType::kSurfacePath:
      cfg->waypoints = ReadWaypoints(&r, m);
      cfg->speed_m_per_s = r.Positive("speed_m_per_s");
      cfg->start_s = r.NonNegative("start_s", cfg->start_s);
      cfg->force_N = r.NonNegative("force_N");
      break;
    case ReferenceType::kFixedPoint:
      cfg->x_d = r.Vector("x_d", m);
      RefuseForceVector(r);
      cfg->force_N = r.NonNegative("force_N");
      cfg->force_amplitude =
          r.NonNegative("force_amplitude", cfg->force_amplitude);
      cfg->force_omega_rad_per_s =
          r.NonNegative("force_omega_rad_per_s", cfg->force_omega_rad_per_s);
      break;
    case ReferenceType::kTrajectory:
      cfg->center = r.Vector("center", m);
      cfg->cos_amplitude =
          r.Vector("cos_amplitude", m, Eigen::VectorXd::Zero(m));
      cfg->sin_amplitude =
          r.Vector("sin_amplitude", m, Eigen::VectorXd::Zero(m));
      cfg->omega_rad_per_s = r.Number("omega_rad_per_s");
      RefuseForceVector(r);
      cfg->force_N = r.NonNegative("force_N");
      cfg->force_amplitude =
          r.NonNegative("force_amplitude", cfg->force_amplitude);
      cfg->force_omega_rad_per_s =
          r.NonNegative("force_omega_rad_per_s", cfg->force_omega_rad_per_s);
      break;
    case ReferenceType::kArc:
      cfg->center = r.Vector("center", m);
      cfg->radius_m = r.Positive("radius_m");
      cfg->phi_start_rad = r.Number("phi_start_rad");
      cfg->phi_end_rad = r.Number("phi_end_rad");
      cfg->move_s = r.Positive("move_s");
      cfg->force_N = r.NonNegative("force_N");
      break;
  }
  CheckReferenceMagnitudes(r, *cfg);
  r.Finish();
}

void ReadOrientation(Reader r, bool present, const Eigen::Vector3d& z0,
                     OrientationConfig* o, control::Gains* gains) {
  o->enabled = present;
  o->z_d = surfaces::CalcUnitVector(r.Vector("axis", 3, z0));
  if (o->z_d.isZero()) r.Fail("axis", "must be a non-zero vector");
  gains->k_orientation = r.Positive("gain_per_s", gains->k_orientation);
  // Gains::IsValid's bound, said of the key as written here.
  if (gains->k_orientation > 1e6) r.Fail("gain_per_s", "must be <= 1e6");
  r.Finish();
}

void ReadGains(Reader r, control::Gains* gains, double* eps_s) {
  gains->k = r.Number("k", gains->k);
  gains->alpha = r.Number("alpha", gains->alpha);
  gains->beta = r.Number("beta", gains->beta);
  std::string error;
  r.Require(gains->IsValid(&error), error);
  *eps_s = r.Positive("eps", *eps_s);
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
  std::string error;
  r.Require(b->IsValid(&error), error);
}

// `stiffness_schedule` ([{t_s, stiffness_N_per_m, ramp_s}]) and
// `stiffness_regions` ([{min_m, max_m, stiffness_N_per_m}]) of a plant.
void ReadStiffnessChanges(Reader* r, model::ContactParams* c) {
  constexpr size_t kMaxEntries = 1000;
  auto entries = [&](const char* key) {
    const json& a = r->Get(key);
    if (!a.is_array() || a.size() > kMaxEntries)
      r->Fail(key, "must be an array of at most " +
                       std::to_string(kMaxEntries) + " objects");
    return &a;
  };
  if (r->Has("stiffness_schedule")) {
    const json& a = *entries("stiffness_schedule");
    for (size_t i = 0; i < a.size(); ++i) {
      Reader e(a[i], r->file(),
               r->Path("stiffness_schedule") + "[" + std::to_string(i) + "]");
      model::StiffnessChange change;
      change.t_s = e.NonNegative("t_s");
      change.stiffness_N_per_m = e.Positive("stiffness_N_per_m");
      change.ramp_s = e.NonNegative("ramp_s", 0.0);
      e.Finish();
      c->stiffness_schedule.push_back(change);
    }
  }
  if (r->Has("stiffness_regions")) {
    const json& a = *entries("stiffness_regions");
    for (size_t i = 0; i < a.size(); ++i) {
      Reader e(a[i], r->file(),
               r->Path("stiffness_regions") + "[" + std::to_string(i) + "]");
      model::StiffnessRegion region;
      region.min_W = e.Vector("min_m", 3);
      region.max_W = e.Vector("max_m", 3);
      region.stiffness_N_per_m = e.Positive("stiffness_N_per_m");
      e.Finish();
      c->stiffness_regions.push_back(region);
    }
  }
}

void ReadPlant(Reader r, int n, model::PlantOptions* p) {
  p->tracking = r.Enum("tracking", p->tracking, kTrackings);
  p->contact.law = r.Enum("contact_law", p->contact.law, model::kContactLaws);
  p->contact.stiffness_N_per_m = r.Number("stiffness_N_per_m");
  p->contact.damping_Ns_per_m =
      r.Number("damping_Ns_per_m", p->contact.damping_Ns_per_m);
  p->contact.exponent = r.Number("exponent", p->contact.exponent);
  p->contact.friction_coefficient =
      r.Number("friction_coefficient", p->contact.friction_coefficient);
  p->contact.friction_regularization_m_per_s =
      r.Number("friction_regularization_m_per_s",
               p->contact.friction_regularization_m_per_s);
  ReadStiffnessChanges(&r, &p->contact);
  p->gravity_W = r.Vector("gravity_m_per_s2", 3, p->gravity_W);
  p->servo_gain_per_s = r.Number("servo_gain_per_s", p->servo_gain_per_s);
  // A study's servo is limited unless it says otherwise, far above any arm.
  p->motor_limit_Nm =
      r.Vector("motor_limit_Nm", n, Eigen::VectorXd::Constant(n, 1e6));
  p->integrator_accuracy =
      r.Number("integrator_accuracy", p->integrator_accuracy);
  std::string error;
  r.Require(p->IsValid(n, &error), error);
  r.Finish();
}

void ReadJmpi(Reader r, control::JmpiParams* p) {
  p->kappa = r.Number("kappa", p->kappa);
  p->lambda_max = r.Number("lambda_max", p->lambda_max);
  p->sigma_threshold = r.Number("sigma_threshold", p->sigma_threshold);
  std::string error;
  r.Require(p->IsValid(&error), error);
  r.Finish();
}

// `controller.k_f_estimator`: the type and its options, each bounded.
KfEstimatorConfig ReadKfEstimator(Reader r, double prior_k_f) {
  KfEstimatorConfig e;
  e.type = r.Enum("type", std::nullopt, control::kKfEstimatorTypes);
  e.prior.k_f_N_per_m = prior_k_f;
  e.prior.k_f_sd_N_per_m = r.Positive("prior_sd_N_per_m", prior_k_f);
  e.prior.offset_sd_N = r.Positive("offset_sd_N", e.prior.offset_sd_N);
  e.min_force_N = r.NonNegative("min_force_N", e.min_force_N);
  if (e.min_force_N > 1e6) r.Fail("min_force_N", "must be <= 1e6");
  using Type = KfEstimatorType;
  auto only_for = [&](const char* key, std::initializer_list<Type> types) {
    if (!r.Has(key) ||
        std::find(types.begin(), types.end(), e.type) != types.end())
      return;
    std::string names;
    for (Type t : types)
      names +=
          (names.empty() ? "\"" : " or \"") + std::string(ToString(t)) + "\"";
    r.Fail(key, "belongs to type " + names);
  };
  for (const char* key : {"forgetting", "reset_innovation_N"})
    only_for(key, {Type::kRls, Type::kHuntCrossley});
  for (const char* key : {"k_f_walk_N_per_m_per_sqrt_s",
                          "offset_walk_N_per_sqrt_s", "force_sd_N"})
    only_for(key, {Type::kKalman});
  for (const char* key : {"gain_k_per_s", "gain_offset_per_s"})
    only_for(key, {Type::kAdaptive});
  only_for("depth_scale_m", {Type::kAdaptive, Type::kHuntCrossley});
  for (const char* key : {"exponent", "exponent_sd", "damping_sd_Ns_per_m"})
    only_for(key, {Type::kHuntCrossley});
  e.rls.forgetting = r.Positive("forgetting", e.rls.forgetting);
  if (e.rls.forgetting > 1) r.Fail("forgetting", "must be in (0, 1]");
  e.hunt_crossley.forgetting = e.rls.forgetting;
  e.rls.reset_innovation_N = e.hunt_crossley.reset_innovation_N =
      r.NonNegative("reset_innovation_N", e.rls.reset_innovation_N);
  e.hunt_crossley.exponent = r.Positive("exponent", e.hunt_crossley.exponent);
  if (e.hunt_crossley.exponent < model::kMinHuntCrossleyExponent ||
      e.hunt_crossley.exponent > model::kMaxHuntCrossleyExponent)
    r.Fail("exponent", "must be in [0.5, 3]");
  e.hunt_crossley.exponent_sd =
      r.Positive("exponent_sd", e.hunt_crossley.exponent_sd);
  e.hunt_crossley.damping_sd_Ns_per_m =
      r.Positive("damping_sd_Ns_per_m", e.hunt_crossley.damping_sd_Ns_per_m);
  e.kalman.k_f_walk_N_per_m_per_sqrt_s =
      r.NonNegative("k_f_walk_N_per_m_per_sqrt_s", 0.1 * prior_k_f);
  e.kalman.offset_walk_N_per_sqrt_s = r.NonNegative(
      "offset_walk_N_per_sqrt_s", e.kalman.offset_walk_N_per_sqrt_s);
  e.kalman.force_sd_N = r.Positive("force_sd_N", e.kalman.force_sd_N);
  e.adaptive.gain_k_per_s = r.Positive("gain_k_per_s", e.adaptive.gain_k_per_s);
  e.adaptive.gain_offset_per_s =
      r.Positive("gain_offset_per_s", e.adaptive.gain_offset_per_s);
  e.adaptive.depth_scale_m =
      r.Positive("depth_scale_m", e.adaptive.depth_scale_m);
  e.hunt_crossley.depth_scale_m = e.adaptive.depth_scale_m;
  for (const auto& [key, v] :
       {std::pair<const char*, double>{"prior_sd_N_per_m",
                                       e.prior.k_f_sd_N_per_m},
        {"k_f_walk_N_per_m_per_sqrt_s", e.kalman.k_f_walk_N_per_m_per_sqrt_s},
        {"gain_k_per_s", e.adaptive.gain_k_per_s},
        {"exponent_sd", e.hunt_crossley.exponent_sd},
        {"damping_sd_Ns_per_m", e.hunt_crossley.damping_sd_Ns_per_m}})
    if (v > 1e12) r.Fail(key, "must be <= 1e12");
  // What the keys above do not name (a rule between options, say).
  std::string error;
  r.Require(e.IsValid(&error), error);
  r.Finish();
  return e;
}

void ReadController(Reader r, double plant_k_f, ControllerConfig* c) {
  std::string error;
  c->variant = r.Enum("variant", c->variant, kVariants);
  const control::Formulation kind =
      r.Enum("formulation", c->formulation.kind, kFormulations);
  const control::QpFormulation defaults =
      kind == control::Formulation::kLiteral ? control::QpFormulation::Literal()
                                             : control::QpFormulation{};
  c->formulation.kind = kind;
  c->formulation.optimise = c->variant != Variant::kRnnNoOpt;
  c->formulation.rho = r.Number("rho", defaults.rho);
  c->formulation.row_scale = r.Number("row_scale", defaults.row_scale);
  r.Require(c->formulation.IsValid(&error), error);
  // JMPI pseudo-inverts the rows: it gets the m independent ones.
  if (c->variant == Variant::kJmpi)
    c->formulation.kind = control::Formulation::kConditioned;
  c->mode = r.Enum("mode", c->mode, kRnnModes);
  c->updates_per_tick = r.Integer("updates_per_tick", c->updates_per_tick, 1);
  // The work of a tick is bounded, as the continuous mode's pieces are: past
  // a thousand updates the sampled network is the converged one, slower.
  if (c->updates_per_tick > kMaxUpdatesPerTick)
    r.Fail("updates_per_tick",
           "must be <= " + std::to_string(kMaxUpdatesPerTick) +
               " (the converged mode solves each tick exactly)");
  c->max_substep_s = r.NonNegative("max_substep_s", c->max_substep_s);
  ReadJmpi(r.Object("jmpi"), &c->jmpi);
  c->certify = r.Bool("certify", c->certify);
  c->certify_exact_every_ticks =
      r.Integer("certify_exact_every_ticks", c->certify_exact_every_ticks, 1);
  c->certify_tolerance_rad_per_s =
      r.Positive("certify_tolerance_rad_per_s", c->certify_tolerance_rad_per_s);
  c->midpoint_jacobian = r.Bool("midpoint_jacobian", c->midpoint_jacobian);
  c->rnn.kkt_tolerance = r.Number("kkt_tolerance", c->rnn.kkt_tolerance);
  c->rnn.max_newton_iterations =
      r.Integer("max_newton_iterations", c->rnn.max_newton_iterations);
  r.Require(c->rnn.IsValid(&error), error);
  c->k_f_N_per_m = r.Positive("k_f_N_per_m", plant_k_f);
  if (!(c->k_f_N_per_m >= model::kMinKf_N_per_m &&
        c->k_f_N_per_m <= model::kMaxKf_N_per_m))
    r.Fail("k_f_N_per_m", "must be >= 1 and <= 1e12");
  if (r.Has("k_f_estimator"))
    c->k_f_estimator =
        ReadKfEstimator(r.Object("k_f_estimator"), c->k_f_N_per_m);
  r.Finish();
}

void ReadSensors(Reader r, SensorConfig* s) {
  s->force_noise_N = r.NonNegative("force_noise_N", s->force_noise_N);
  s->force_bias_N = r.Number("force_bias_N", s->force_bias_N);
  s->force_quantization_N =
      r.NonNegative("force_quantization_N", s->force_quantization_N);
  s->encoder_noise_rad =
      r.NonNegative("encoder_noise_rad", s->encoder_noise_rad);
  s->encoder_bias_rad = r.Number("encoder_bias_rad", s->encoder_bias_rad);
  s->encoder_quantization_rad =
      r.NonNegative("encoder_quantization_rad", s->encoder_quantization_rad);
  std::string error;
  r.Require(s->IsValid(&error), error);
  r.Finish();
}

std::optional<std::vector<double>> ReadFrameTimes(Reader* r,
                                                  double duration_s) {
  if (!r->Has("frames_s")) return std::nullopt;
  std::vector<double> times;
  const json& f = r->Get("frames_s");
  if (!f.is_array()) r->Fail("frames_s", "must be an array of times [s]");
  for (const json& t : f) {
    if (!t.is_number() || t.get<double>() < 0 || t.get<double>() > duration_s)
      r->Fail("frames_s", "times must be numbers in [0, duration_s]");
    times.push_back(t.get<double>());
  }
  return times;
}

void ReadReportOptions(Reader r, RunReportOptions* o) {
  o->run_figures = r.Bool("run_figures", o->run_figures);
  o->animation = r.Bool("animation", o->animation);
  o->force_band_N = r.Positive("force_band_N", o->force_band_N);
  o->position_band_m = r.Positive("position_band_m", o->position_band_m);
  o->recovery_band_N = r.Positive("recovery_band_N", o->recovery_band_N);
  o->recovery_s = r.Positive("recovery_s", o->recovery_s);
  o->k_f_segments = r.Bool("k_f_segments", o->k_f_segments);
  r.Finish();
}

void ReadLogOptions(Reader r, LogConfig* o) {
  o->csv = r.Bool("csv", o->csv);
  o->every_ticks = r.Integer("every_ticks", o->every_ticks, 1);
  o->gzip = r.Bool("gzip", o->gzip);
  r.Finish();
}

// Where the reference starts, x_d(0), in task components.
Eigen::VectorXd CalcReferenceStart(const ReferenceConfig& ref) {
  switch (ref.type) {
    case ReferenceType::kFixedPoint:
      return ref.x_d;
    case ReferenceType::kTrajectory:
      return ref.center + ref.cos_amplitude;
    case ReferenceType::kArc: {
      Eigen::VectorXd x = ref.center;
      x.head(2) += ref.radius_m * Eigen::Vector2d(std::cos(ref.phi_start_rad),
                                                  std::sin(ref.phi_start_rad));
      return x;
    }
    case ReferenceType::kSurfacePath:
      return ref.waypoints.front();
  }
  return ref.x_d;
}

// A plant that integrates the arm's dynamics needs the last moving link to
// resist its joint's turning: with neither mass nor inertia about that axis
// the joint's motion is undetermined (Simbody's integrator stops at t = 0).
void CheckLastLinkMoves(Reader plant, const RobotConfig& robot) {
  const model::RobotModel& model = *robot.model;
  const model::BodyInertia& b = model.bodies().back();
  const Eigen::Vector3d& a = model.joints().back().axis_J;
  const Eigen::Matrix3d I_origin =
      b.I_com + b.mass_kg * (b.p_com.squaredNorm() * Eigen::Matrix3d::Identity() -
                             b.p_com * b.p_com.transpose());
  if (a.dot(I_origin * a) > 0) return;
  plant.Fail("tracking",
             "the servo plant integrates the arm's dynamics, and the last "
             "moving link of " +
                 robot.urdf_path + " (joint \"" + model.joints().back().name +
                 "\") has no inertia about its joint's axis: give the link "
                 "mass or inertia, or use \"prescribed\"");
}

// `"q0": {"ik": {"seed": [...]}}`: the pose inside the joint limits that puts
// the tool on the surface point closest to the reference's start, with the
// tool axis along the orientation task's axis (if given) or into the surface
// (−n) when the orientation task is on. Refused when there is none.
Eigen::VectorXd SolveStartPose(Reader q0, Reader orientation,
                               bool orientation_on, const RunConfig& cfg) {
  const model::RobotModel& robot = cfg.robot_model();
  const int n = robot.num_dofs();
  const control::JointBounds& b = cfg.bounds;
  Reader ik = q0.Object("ik");
  q0.Finish();
  if (!q0.Has("ik")) q0.Fail("ik", "required key is missing");
  // The middle of each joint's range (0 for a joint without limits).
  Eigen::VectorXd middle(n);
  for (int i = 0; i < n; ++i)
    middle[i] = std::isfinite(b.q_min[i]) && std::isfinite(b.q_max[i])
                    ? 0.5 * (b.q_min[i] + b.q_max[i])
                    : std::clamp(0.0, b.q_min[i], b.q_max[i]);
  model::InverseKinematicsOptions options;
  options.seed = ik.Vector("seed", n, middle);
  options.q_min = b.q_min;
  options.q_max = b.q_max;
  ik.Finish();
  for (int i = 0; i < n; ++i)
    if (!(options.seed[i] >= b.q_min[i] && options.seed[i] <= b.q_max[i]))
      ik.Fail("seed",
              "joint " + std::to_string(i + 1) + " is outside its limits");
  surfaces::SurfaceProjection on;
  try {
    on = MakeSurface(cfg.surface)
             ->Project(
                 model::TaskToWorld(robot, CalcReferenceStart(cfg.reference)));
  } catch (const std::invalid_argument& e) {
    q0.Fail("ik", std::string("the surface cannot be built: ") + e.what());
  }
  model::ToolPoseRequest request;
  request.p_W = on.p_WC;
  if (orientation_on) {
    request.axis_W = -on.n_W;
    if (orientation.Has("axis")) {
      const Eigen::Vector3d axis =
          surfaces::CalcUnitVector(orientation.Vector("axis", 3));
      if (!axis.isZero()) request.axis_W = axis;
    }
  }
  const model::InverseKinematicsSummary solved =
      model::SolveToolPose(robot, request, options);
  if (solved.status != model::InverseKinematicsSummary::Status::kSolved) {
    std::ostringstream where;
    where << "no pose inside the joint limits puts the tool on the surface at ["
          << request.p_W.transpose() << "] m"
          << (request.axis_W ? " with its axis along the request" : "")
          << " from this seed (" << solved.message << ")";
    q0.Fail("ik", where.str());
  }
  return solved.q;
}

// One run's merged block. The case's `paper` and `experiment` were read with
// the case; here they are only marked as known keys.
RunConfig ReadRun(const json& merged, const std::string& file,
                  const std::string& where, StudyInputs* inputs) {
  RunConfig cfg;
  Reader r(merged, file, where);
  r.String("name");
  r.String("description", "");
  ReadRobot(r.Object("robot"), inputs, &cfg.robot);
  const model::RobotModel& robot = cfg.robot_model();
  const int n = robot.num_dofs(), m = robot.task_dim();
  ReadSurfaceConfig(r.Object("surface"), &inputs->meshes, &cfg.surface);
  ReadReference(r.Object("reference"), m, &cfg.reference);
  ReadLimits(r.Object("limits"), robot, &cfg.bounds);
  if (r.Has("q0") && r.Get("q0").is_object()) {
    cfg.q0 = SolveStartPose(r.Object("q0"), r.Object("orientation"),
                            r.Has("orientation"), cfg);
  } else {
    cfg.q0 = r.Vector("q0", n);
  }
  ReadOrientation(r.Object("orientation"), r.Has("orientation"),
                  model::CalcChainPose(robot, cfg.q0).X_WT.linear().col(2),
                  &cfg.orientation, &cfg.gains);
  ReadGains(r.Object("gains"), &cfg.gains, &cfg.controller.eps_s);
  for (int i = 0; i < n; ++i) {
    if (!(cfg.q0[i] >= cfg.bounds.q_min[i] && cfg.q0[i] <= cfg.bounds.q_max[i]))
      r.Fail("q0", "joint " + std::to_string(i + 1) + " starts at " +
                       std::to_string(cfg.q0[i]) +
                       " rad, outside its limits [" +
                       std::to_string(cfg.bounds.q_min[i]) + ", " +
                       std::to_string(cfg.bounds.q_max[i]) + "]");
  }
  ReadPlant(r.Object("plant"), n, &cfg.plant);
  if (cfg.plant.tracking == model::Tracking::kServo)
    CheckLastLinkMoves(r.Object("plant"), cfg.robot);
  ReadSensors(r.Object("sensors"), &cfg.sensors);
  ReadController(r.Object("controller"), cfg.plant.contact.stiffness_N_per_m,
                 &cfg.controller);
  cfg.control_rate_hz = r.Positive("control_rate_hz", cfg.control_rate_hz);
  // The continuous mode checks its active set every max_substep_s: below a
  // thousandth of a tick it would take a thousand pieces per tick.
  const double substep = cfg.controller.max_substep_s;
  if (substep > 0 && substep < 1e-3 / cfg.control_rate_hz)
    r.Object("controller")
        .Fail("max_substep_s",
              "must be 0 (one tick) or >= 1e-3 / control_rate_hz");
  cfg.duration_s = r.Positive("duration_s");
  cfg.settle_s = r.NonNegative("settle_s", cfg.settle_s);
  if (cfg.settle_s >= cfg.duration_s)
    r.Fail("settle_s", "must be < duration_s");
  cfg.seed = static_cast<std::uint64_t>(r.Integer("seed", 0, 0));
  if (r.Has("paper")) r.Get("paper");
  if (r.Has("experiment")) r.Get("experiment");
  cfg.frame_times_s = ReadFrameTimes(&r, cfg.duration_s);
  ReadReportOptions(r.Object("report"), &cfg.report);
  ReadLogOptions(r.Object("log"), &cfg.log);
  if (cfg.duration_s * cfg.control_rate_hz < 1) {
    r.Fail("duration_s", "duration_s * control_rate_hz must be >= 1 tick");
  }
  if (cfg.duration_s * cfg.control_rate_hz > 1e8) {
    r.Fail("duration_s", "duration_s * control_rate_hz must be <= 1e8 ticks");
  }
  if (cfg.controller.mode == RnnMode::kSampled &&
      cfg.duration_s * cfg.control_rate_hz * cfg.controller.updates_per_tick >
          kMaxUpdatesPerRun)
    r.Fail("duration_s",
           "duration_s * control_rate_hz * controller.updates_per_tick must be "
           "<= 1e9 network updates (a run that could not finish)");
  r.Finish();
  return cfg;
}

// The run as a study of its own: rerunnable from wherever it is written, so
// its input files are named by absolute paths. The case's `paper` and
// `experiment` compare or reuse several runs and stay with the case.
json MakeOneRunStudy(const std::string& study_name, json merged,
                     const RunConfig& cfg) {
  merged.erase("paper");
  merged.erase("experiment");
  merged.erase("description");
  if (!cfg.case_description.empty())
    merged["description"] = cfg.case_description;
  merged["name"] = cfg.case_name;
  merged["robot"]["urdf"] =
      fs::absolute(cfg.robot.urdf_path).lexically_normal().string();
  if (cfg.surface.type == SurfaceType::kMesh)
    merged["surface"]["path"] =
        fs::absolute(cfg.surface.mesh_path).lexically_normal().string();
  // A start pose solved from a request is kept as the angles it gave.
  if (merged["q0"].is_object())
    merged["q0"] =
        std::vector<double>(cfg.q0.data(), cfg.q0.data() + cfg.q0.size());
  json run = {{"name", cfg.run_name}};
  if (!cfg.run_description.empty()) run["description"] = cfg.run_description;
  merged["runs"] = json::array({run});
  return {{"study", study_name},
          {"description", "Run " + cfg.case_name + "/" + cfg.run_name +
                              " of study " + study_name + ", resolved"},
          {"cases", json::array({merged})}};
}

void RejectNulls(const json& j, const Reader& r, const std::string& path) {
  for (const auto& item : j.items()) {
    const std::string key = path.empty() ? item.key() : path + "." + item.key();
    if (item.value().is_null())
      r.Fail(key, "null is not a value; leave the key out instead");
    if (item.value().is_object()) RejectNulls(item.value(), r, key);
  }
}

// The run names of a case, checked: non-empty, no '/', unique.
std::vector<std::string> ReadRunNames(const json& runs, const std::string& file,
                                      const std::string& cwhere) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (size_t ri = 0; ri < runs.size(); ++ri) {
    Reader rr(runs[ri], file, cwhere + ".runs[" + std::to_string(ri) + "]");
    const std::string run_name = rr.Name("name");
    if (!seen.insert(run_name).second) rr.Fail("name", "duplicate run name");
    for (const char* key : {"paper", "experiment"})
      if (rr.Has(key)) rr.Fail(key, "belongs to the case, not to a run");
    names.push_back(run_name);
  }
  return names;
}

// A string-valued `description`, or "".
std::string ReadDescription(const json& j, const std::string& file,
                            const std::string& where) {
  Reader r(j, file, where);
  return r.String("description", "");
}

// Runs in one study: each is validated and held in memory before any runs,
// so a file's size cannot make the check itself take minutes.
constexpr size_t kMaxStudyRuns = 20000;

void ReadCase(const json& c, size_t ci, const std::string& path,
              const json& defaults, std::set<std::string>* case_names,
              StudyInputs* inputs, StudyConfig* study) {
  const std::string cwhere = "cases[" + std::to_string(ci) + "]";
  Reader cr(c, path, cwhere);
  const std::string case_name = cr.Name("name");
  if (!case_names->insert(case_name).second)
    cr.Fail("name", "duplicate case name");
  const json& runs = cr.Get("runs");
  if (!runs.is_array() || runs.empty())
    cr.Fail("runs", "must be a non-empty array");
  const std::vector<std::string> run_names = ReadRunNames(runs, path, cwhere);
  const std::string where = cwhere + "(" + case_name + ")";
  const std::string case_description = ReadDescription(c, path, cwhere);
  if (c.contains("sweep") && (c.contains("paper") || c.contains("experiment")))
    cr.Fail("sweep",
            "a swept case has no single run to compare with the paper or to "
            "run an experiment on");
  const PaperSpec paper =
      c.contains("paper") ? ReadPaperSpec(c["paper"], run_names, path, where)
                          : PaperSpec{};
  std::optional<ExperimentSpec> experiment;
  if (c.contains("experiment"))
    experiment = ReadExperimentSpec(c["experiment"], path, where);
  // A sweep generates runs: each of the case's runs once per point.
  std::vector<SweepPoint> points(1);
  json base = defaults;
  if (c.contains("sweep")) {
    points = ReadSweep(c["sweep"], path, where + ".sweep");
    // Per-run figures and frames only where the case asks for them.
    base.merge_patch(
        {{"frames_s", json::array()},
         {"report", {{"run_figures", false}, {"animation", false}}}});
  }
  if (study->runs.size() + runs.size() * points.size() > kMaxStudyRuns)
    cr.Fail("sweep", "the study would have more than " +
                         std::to_string(kMaxStudyRuns) + " runs");
  // defaults, then the case, then the run: each a JSON merge patch.
  json case_patch = c;
  case_patch.erase("runs");
  case_patch.erase("sweep");
  RejectNulls(case_patch, cr, "");
  base.merge_patch(case_patch);
  for (size_t ri = 0; ri < runs.size(); ++ri) {
    const std::string rwhere = cwhere + ".runs[" + std::to_string(ri) + "]";
    Reader rr(runs[ri], path, rwhere);
    json patch = runs[ri];
    patch.erase("name");
    if (patch.contains("sweep")) rr.Fail("sweep", "belongs to the case");
    // Merge-patch semantics would silently drop a null key (a typo included).
    RejectNulls(patch, rr, "");
    json run_base = base;
    run_base.merge_patch(patch);
    for (const SweepPoint& point : points) {
      const std::string run_name = point.suffix.empty()
                                       ? run_names[ri]
                                       : run_names[ri] + "-" + point.suffix;
      if (!internal::IsIdentifier(run_name))
        rr.Fail("name", "the generated run name " + run_name + " " +
                            internal::kNameRule);
      const std::string run_where = where + ".runs[" + run_name + "]";
      json merged = run_base;
      std::optional<RunConfig> read;
      try {
        for (const auto& item : point.values.items())
          SetKeyPath(&merged, item.key(), item.value(), path, run_where);
        read = ReadRun(merged, path, run_where, inputs);
      } catch (const ConfigError& e) {
        if (point.values.empty()) throw;
        throw ConfigError(std::string(e.what()) + " (the sweep set " +
                          internal::Reader::Excerpt(point.values.dump()) + ")");
      }
      RunConfig cfg = std::move(*read);
      cfg.case_name = case_name;
      cfg.run_name = run_name;
      cfg.study_run_name = run_names[ri];
      cfg.case_description = case_description;
      cfg.run_description = ReadDescription(runs[ri], path, rwhere);
      cfg.paper = paper;
      cfg.experiment = experiment;
      cfg.case_first = ri == 0 && &point == &points.front();
      cfg.sweep_values = point.values;
      cfg.resolved = MakeOneRunStudy(study->name, std::move(merged), cfg);
      study->runs.push_back(std::move(cfg));
    }
  }
}

// `defaults`: any key a case may hold, except those that name or compare runs.
json ReadDefaults(Reader* top, const std::string& path) {
  if (!top->Has("defaults")) return json::object();
  const json& d = top->Get("defaults");
  Reader dr(d, path, "defaults");
  for (const char* key :
       {"name", "runs", "paper", "experiment", "description", "sweep"})
    if (dr.Has(key)) dr.Fail(key, "belongs to a case, not to the defaults");
  RejectNulls(d, dr, "");
  return d;
}

// Figures and frames are named <case>_<run>_…: two runs may not share that.
void CheckFileStems(const StudyConfig& study) {
  std::map<std::string, const RunConfig*> stems;
  for (const RunConfig& r : study.runs) {
    const auto [it, fresh] = stems.emplace(r.case_name + "_" + r.run_name, &r);
    if (!fresh)
      throw ConfigError(
          study.source_path + ": cases " + it->second->case_name + "/runs " +
          it->second->run_name + " and " + r.case_name + "/runs " + r.run_name +
          " give the same file names (" + it->first + "_…): rename one");
  }
}

}  // namespace

std::string_view ToString(ReferenceType type) {
  switch (type) {
    case ReferenceType::kFixedPoint:
      return "fixed_point";
    case ReferenceType::kTrajectory:
      return "trajectory";
    case ReferenceType::kArc:
      return "arc";
    case ReferenceType::kSurfacePath:
      return "surface_path";
  }
  return "unknown";
}

std::string_view ToString(Variant variant) {
  switch (variant) {
    case Variant::kRnn:
      return "rnn";
    case Variant::kRnnNoOpt:
      return "rnn_noopt";
    case Variant::kJmpi:
      return "jmpi";
  }
  return "unknown";
}

bool IsRnn(Variant variant) {
  switch (variant) {
    case Variant::kRnn:
    case Variant::kRnnNoOpt:
      return true;
    case Variant::kJmpi:
      return false;
  }
  return false;
}

bool SensorConfig::IsValid(std::string* why) const {
  auto fail = [&](const char* key, const char* rule) {
    if (why) *why = std::string(key) + ": " + rule;
    return false;
  };
  for (const auto& [key, v] : {std::pair<const char*, double>{
                                   "force_noise_N", force_noise_N},
                               {"force_quantization_N", force_quantization_N},
                               {"encoder_noise_rad", encoder_noise_rad},
                               {"encoder_quantization_rad",
                                encoder_quantization_rad}})
    if (!(v >= 0)) return fail(key, "must be >= 0");
  for (const auto& [key, q] : {std::pair<const char*, double>{
                                   "force_quantization_N", force_quantization_N},
                               {"encoder_quantization_rad",
                                encoder_quantization_rad}})
    if (q != 0 && q < 1e-12) return fail(key, "must be 0 or >= 1e-12");
  for (const auto& [key, v] :
       {std::pair<const char*, double>{"force_noise_N", force_noise_N},
        {"force_bias_N", force_bias_N},
        {"encoder_noise_rad", encoder_noise_rad},
        {"encoder_bias_rad", encoder_bias_rad}})
    if (!(std::abs(v) <= 1e3)) return fail(key, "must be at most 1e3 in magnitude");
  return true;
}

std::string_view ToString(RnnMode mode) {
  switch (mode) {
    case RnnMode::kConverged:
      return "converged";
    case RnnMode::kSampled:
      return "sampled";
    case RnnMode::kContinuous:
      return "continuous";
  }
  return "unknown";
}

StudyConfig ParseStudy(const std::string& text, const std::string& path) {
  json root;
  // Nesting is bounded while parsing: deeper documents are no study, and
  // every later step (merging, checking, freeing) recurses into it.
  // A key given twice in one object is an error, not "the last one wins".
  constexpr int kMaxDepth = 64;
  std::vector<std::set<std::string>> keys;
  const json::parser_callback_t checked =
      [&](int depth, json::parse_event_t event, json& parsed) {
        if (depth > kMaxDepth)
          throw ConfigError(path + ": JSON nested deeper than " +
                            std::to_string(kMaxDepth) + " levels");
        switch (event) {
          case json::parse_event_t::object_start:
            keys.emplace_back();
            break;
          case json::parse_event_t::object_end:
            keys.pop_back();
            break;
          case json::parse_event_t::key:
            if (!keys.back().insert(parsed.get<std::string>()).second)
              throw ConfigError(path + ": key \"" + parsed.get<std::string>() +
                                "\" is given twice in one object");
            break;
          default:
            break;
        }
        return true;
      };
  try {
    root = json::parse(text, checked);
  } catch (const json::exception& e) {  // syntax, and numbers like 1e400
    throw ConfigError(path + ": not valid JSON: " + e.what());
  }
  StudyConfig study;
  study.source_path = path;
  Reader top(root, path, "");
  study.name = top.Name("study");
  study.description = top.String("description", "");
  const json defaults = ReadDefaults(&top, path);
  const json& cases = top.Get("cases");
  if (!cases.is_array() || cases.empty())
    top.Fail("cases", "must be a non-empty array");
  top.Finish();
  std::set<std::string> case_names;
  StudyInputs inputs;
  for (size_t ci = 0; ci < cases.size(); ++ci)
    ReadCase(cases[ci], ci, path, defaults, &case_names, &inputs, &study);
  CheckFileStems(study);
  std::map<std::string, int> case_runs;
  for (const RunConfig& r : study.runs) ++case_runs[r.case_name];
  for (RunConfig& r : study.runs) r.case_runs = case_runs[r.case_name];
  return study;
}

namespace {

// The runs `keep` (index in study order, run) accepts, in study order; a case
// not kept whole loses its paper comparison (its figures compare runs that
// did not all run).
StudyConfig KeepRuns(
    const StudyConfig& study,
    const std::function<bool(size_t, const RunConfig&)>& keep) {
  StudyConfig selected = study;
  selected.runs.clear();
  std::map<std::string, int> total, kept;
  for (size_t i = 0; i < study.runs.size(); ++i) {
    const RunConfig& r = study.runs[i];
    ++total[r.case_name];
    if (keep(i, r)) {
      ++kept[r.case_name];
      selected.runs.push_back(r);
    }
  }
  for (RunConfig& r : selected.runs)
    if (kept[r.case_name] < total[r.case_name]) r.paper.clear();
  return selected;
}

}  // namespace

StudyConfig SelectRuns(const StudyConfig& study,
                       const std::vector<std::string>& patterns) {
  auto matches = [](const std::string& pattern, const RunConfig& r) {
    const std::string subject = pattern.find('/') == std::string::npos
                                    ? r.case_name
                                    : r.case_name + "/" + r.run_name;
    return fnmatch(pattern.c_str(), subject.c_str(), 0) == 0;
  };
  for (const std::string& pattern : patterns) {
    if (std::none_of(study.runs.begin(), study.runs.end(),
                     [&](const RunConfig& r) { return matches(pattern, r); }))
      throw ConfigError("--only " + pattern + ": matches no run of study " +
                        study.name + " (" + study.source_path + ")");
  }
  return KeepRuns(study, [&](size_t, const RunConfig& r) {
    return std::any_of(patterns.begin(), patterns.end(),
                       [&](const std::string& p) { return matches(p, r); });
  });
}

StudyConfig SelectShard(const StudyConfig& study, int k, int n) {
  if (n < 1 || k < 1 || k > n)
    throw ConfigError("shard " + std::to_string(k) + "/" + std::to_string(n) +
                      ": must be K/N with 1 <= K <= N");
  if (static_cast<size_t>(k) > study.runs.size())
    throw ConfigError("shard " + std::to_string(k) + "/" + std::to_string(n) +
                      ": study " + study.name + " has only " +
                      std::to_string(study.runs.size()) +
                      " runs, so this shard has none");
  return KeepRuns(study, [&](size_t i, const RunConfig&) {
    return i % static_cast<size_t>(n) == static_cast<size_t>(k - 1);
  });
}

StudyConfig LoadStudy(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw ConfigError(path + ": is a folder, not a study file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open study file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseStudy(ss.str(), path);
}

}  // namespace mfstudy::study
