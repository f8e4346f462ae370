#include "study/config/run_blocks.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <utility>

#include "model/contact_law.h"

namespace mfstudy::study::internal {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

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

// Refuses `key` where the block gives it but its `what` (the key choosing
// the block's variant, e.g. "type") is `chosen`, none of `owners`.
template <typename E>
void RequireOwner(Reader* r, const char* key, const char* what, E chosen,
                  std::initializer_list<E> owners) {
  if (!r->Has(key) ||
      std::find(owners.begin(), owners.end(), chosen) != owners.end())
    return;
  std::string names;
  for (E owner : owners)
    names +=
        (names.empty() ? "\"" : " or \"") + std::string(ToString(owner)) + "\"";
  r->Fail(key, std::string("belongs to ") + what + " " + names);
}

}  // namespace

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

namespace {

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

// The normal force of a fixed point or a trajectory: force_N, optionally
// oscillating by force_amplitude at force_omega_rad_per_s.
void ReadForceProfile(Reader* r, ReferenceConfig* cfg) {
  RefuseForceVector(*r);
  cfg->force_N = r->NonNegative("force_N");
  cfg->force_amplitude =
      r->NonNegative("force_amplitude", cfg->force_amplitude);
  cfg->force_omega_rad_per_s =
      r->NonNegative("force_omega_rad_per_s", cfg->force_omega_rad_per_s);
}

}  // namespace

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
      ReadForceProfile(&r, cfg);
      break;
    case ReferenceType::kTrajectory:
      cfg->center = r.Vector("center", m);
      cfg->cos_amplitude =
          r.Vector("cos_amplitude", m, Eigen::VectorXd::Zero(m));
      cfg->sin_amplitude =
          r.Vector("sin_amplitude", m, Eigen::VectorXd::Zero(m));
      cfg->omega_rad_per_s = r.Number("omega_rad_per_s");
      ReadForceProfile(&r, cfg);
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

namespace {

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

}  // namespace

namespace {

// `plant.servo`: the joint controller of a servo plant.
void ReadServo(Reader r, model::ServoOptions* s,
               double* speed_bound_rad_per_s) {
  s->kind = r.Enum("kind", s->kind, model::kServoKinds);
  *speed_bound_rad_per_s =
      r.Positive("speed_error_bound_rad_per_s", *speed_bound_rad_per_s);
  s->rate_hz = r.Number("rate_hz", s->rate_hz);
  s->bandwidth_hz = r.Number("bandwidth_hz", s->bandwidth_hz);
  s->integral_time_s = r.Number("integral_time_s", s->integral_time_s);
  s->damping_ratio = r.Number("damping_ratio", s->damping_ratio);
  s->setpoint_weight = r.Number("setpoint_weight", s->setpoint_weight);
  s->gain_per_s = r.Number("gain_per_s", s->gain_per_s);
  using Kind = model::ServoKind;
  RequireOwner(&r, "bandwidth_hz", "kind", s->kind,
               {Kind::kPiVelocity, Kind::kPosition});
  for (const char* key : {"integral_time_s", "setpoint_weight"})
    RequireOwner(&r, key, "kind", s->kind, {Kind::kPiVelocity});
  RequireOwner(&r, "damping_ratio", "kind", s->kind, {Kind::kPosition});
  RequireOwner(&r, "gain_per_s", "kind", s->kind, {Kind::kComputedTorque});
  std::string error;
  r.Require(s->IsValid(&error), error);
  r.Finish();
}

// `plant.friction`: per-joint values replace the URDF's.
void ReadFriction(Reader r, int n, model::JointFriction* f) {
  f->viscous_Nms_per_rad =
      r.Vector("viscous_Nms_per_rad", n, f->viscous_Nms_per_rad);
  f->coulomb_Nm = r.Vector("coulomb_Nm", n, f->coulomb_Nm);
  f->regularization_rad_per_s =
      r.Number("regularization_rad_per_s", f->regularization_rad_per_s);
  r.Finish();
}

// `plant.delay`; `tick_s` bounds the jitter.
DelayConfig ReadDelay(Reader r, double tick_s) {
  DelayConfig d;
  d.command_ticks = r.Integer("command_ticks", d.command_ticks, 0);
  d.measurement_ticks = r.Integer("measurement_ticks", d.measurement_ticks, 0);
  d.jitter_s = r.NonNegative("jitter_s", d.jitter_s);
  std::string error;
  r.Require(d.IsValid(tick_s, &error), error);
  r.Finish();
  return d;
}

}  // namespace

void ReadPlant(Reader r, int n, double tick_s, model::PlantOptions* p,
               double* speed_bound_rad_per_s, DelayConfig* delay) {
  p->tracking = r.Enum("tracking", p->tracking, kTrackings);
  p->engine = r.Enum("engine", p->engine, model::kEngines);
  if (r.Has("mujoco") && p->engine != model::Engine::kMujoco)
    r.Fail("mujoco", "belongs to the MuJoCo engine (engine \"mujoco\")");
  {
    Reader mujoco = r.Object("mujoco");
    p->mujoco_contact =
        mujoco.Enum("contact", p->mujoco_contact, model::kMujocoContacts);
    mujoco.Finish();
  }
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
  const bool servo = p->tracking == model::Tracking::kServo;
  for (const char* key : {"servo", "integrator", "integrator_accuracy"})
    if (r.Has(key) && !servo)
      r.Fail(key, "belongs to a servo plant (tracking \"servo\")");
  ReadServo(r.Object("servo"), &p->servo, speed_bound_rad_per_s);
  ReadFriction(r.Object("friction"), n, &p->friction);
  *delay = ReadDelay(r.Object("delay"), tick_s);
  // A study's servo is limited unless it says otherwise, far above any arm.
  p->motor_limit_Nm =
      r.Vector("motor_limit_Nm", n, Eigen::VectorXd::Constant(n, 1e6));
  p->armature_kg_m2 = r.Vector("armature_kg_m2", n, p->armature_kg_m2);
  p->integrator = r.Enum("integrator", p->integrator, model::kIntegratorKinds);
  p->integrator_accuracy =
      r.Number("integrator_accuracy", p->integrator_accuracy);
  std::string error;
  r.Require(p->IsValid(n, &error), error);
  r.Finish();
}

namespace {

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
    RequireOwner(&r, key, "type", e.type, types);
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

}  // namespace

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
  s->force_cutoff_hz = r.NonNegative("force_cutoff_hz", s->force_cutoff_hz);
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

}  // namespace mfstudy::study::internal
