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
#include "study/config/run_blocks.h"
#include "study/config/sweep.h"

namespace mfstudy::study {
namespace {

// A run's work is bounded, checked before it starts.
constexpr double kMaxUpdatesPerRun = 1e9;

using internal::Reader;
using internal::StudyInputs;
using nlohmann::json;
namespace fs = std::filesystem;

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
      b.I_com +
      b.mass_kg * (b.p_com.squaredNorm() * Eigen::Matrix3d::Identity() -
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
// MuJoCo's own contact holds the surface as one of its shapes, with the
// tool's sphere: a plane, a height map, or a sphere or cylinder wider than
// that sphere.
void CheckNativeSurface(const Reader& mujoco, const SurfaceConfig& surface) {
  if (surface.type == SurfaceType::kMesh && surface.mesh &&
      !surfaces::FindHeightMap(*surface.mesh))
    mujoco.Fail("contact",
                "native needs a plane, sphere, cylinder or a mesh that is a "
                "height map z = h(x, y), every face facing +z (this mesh is "
                "not: MuJoCo would collide it as its convex hull)");
  const double radius = surface.type == SurfaceType::kSphere
                            ? surface.sphere.radius_m
                            : surface.cylinder.radius_m;
  if ((surface.type == SurfaceType::kSphere ||
       surface.type == SurfaceType::kCylinder) &&
      !(radius > 2 * model::kMujocoToolRadius_m))
    mujoco.Fail("contact", "native needs a surface radius_m above " +
                               std::to_string(2 * model::kMujocoToolRadius_m) +
                               " m, the tool sphere's diameter");
}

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
  cfg.control_rate_hz = r.Positive("control_rate_hz", cfg.control_rate_hz);
  ReadPlant(r.Object("plant"), n, cfg.tick_s(), &cfg.plant,
            &cfg.servo_speed_bound_rad_per_s, &cfg.delay);
  if (cfg.plant.tracking == model::Tracking::kServo)
    CheckLastLinkMoves(r.Object("plant"), cfg.robot);
  if (cfg.plant.engine == model::Engine::kMujoco &&
      cfg.plant.mujoco_contact == model::MujocoContact::kNative)
    CheckNativeSurface(r.Object("plant").Object("mujoco"), cfg.surface);
  ReadSensors(r.Object("sensors"), &cfg.sensors);
  ReadController(r.Object("controller"), cfg.plant.contact.stiffness_N_per_m,
                 &cfg.controller);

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
  // Each servo update is an integrator restart and a step (tens of µs).
  if (cfg.plant.tracking == model::Tracking::kServo &&
      cfg.duration_s * cfg.plant.servo.rate_hz > 1e8)
    r.Fail("duration_s",
           "duration_s * plant.servo.rate_hz must be <= 1e8 servo updates");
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

// What a case says of all its runs.
struct CaseHeader {
  std::string name, description;
  std::vector<std::string> run_names;
  // The key path of the case in messages: "cases[i](name)".
  std::string where;
  PaperSpec paper;
  std::optional<ExperimentSpec> experiment;
};

CaseHeader ReadCaseHeader(const json& c, Reader* cr, const std::string& path,
                          const std::string& cwhere,
                          std::set<std::string>* case_names) {
  CaseHeader h;
  h.name = cr->Name("name");
  if (!case_names->insert(h.name).second)
    cr->Fail("name", "duplicate case name");
  const json& runs = cr->Get("runs");
  if (!runs.is_array() || runs.empty())
    cr->Fail("runs", "must be a non-empty array");
  h.run_names = ReadRunNames(runs, path, cwhere);
  h.where = cwhere + "(" + h.name + ")";
  h.description = ReadDescription(c, path, cwhere);
  if (c.contains("sweep") && (c.contains("paper") || c.contains("experiment")))
    cr->Fail("sweep",
             "a swept case has no single run to compare with the paper or to "
             "run an experiment on");
  if (c.contains("paper"))
    h.paper = ReadPaperSpec(c["paper"], h.run_names, path, h.where);
  if (c.contains("experiment"))
    h.experiment = ReadExperimentSpec(c["experiment"], path, h.where);
  return h;
}

// The points a case's sweep generates (one, with no values, unswept), and
// the base every run of the case starts from: defaults, then the case, each
// a JSON merge patch.
std::vector<SweepPoint> ReadCasePoints(const json& c, const Reader& cr,
                                       const std::string& path,
                                       const CaseHeader& h,
                                       const json& defaults, json* base) {
  std::vector<SweepPoint> points(1);
  *base = defaults;
  if (c.contains("sweep")) {
    points = ReadSweep(c["sweep"], path, h.where + ".sweep");
    // Per-run figures and frames only where the case asks for them.
    base->merge_patch(
        {{"frames_s", json::array()},
         {"report", {{"run_figures", false}, {"animation", false}}}});
  }
  json case_patch = c;
  case_patch.erase("runs");
  case_patch.erase("sweep");
  RejectNulls(case_patch, cr, "");
  base->merge_patch(case_patch);
  return points;
}

// Run `ri` of the case at one point of its sweep.
RunConfig ReadCaseRun(const json& run, size_t ri, const json& run_base,
                      const SweepPoint& point, bool case_first,
                      const Reader& rr, const std::string& path,
                      const std::string& rwhere, const CaseHeader& h,
                      const std::string& study_name,
                      const StudyOverrides& overrides, StudyInputs* inputs) {
  const std::string run_name = point.suffix.empty()
                                   ? h.run_names[ri]
                                   : h.run_names[ri] + "-" + point.suffix;
  if (!internal::IsIdentifier(run_name))
    rr.Fail("name",
            "the generated run name " + run_name + " " + internal::kNameRule);
  const std::string run_where = h.where + ".runs[" + run_name + "]";
  json merged = run_base;
  std::optional<RunConfig> read;
  try {
    for (const auto& item : point.values.items())
      SetKeyPath(&merged, item.key(), item.value(), path, run_where);
    if (overrides.engine)
      SetKeyPath(&merged, "plant.engine", ToString(*overrides.engine), path,
                 run_where);
    read = ReadRun(merged, path, run_where, inputs);
  } catch (const ConfigError& e) {
    if (point.values.empty()) throw;
    throw ConfigError(std::string(e.what()) + " (the sweep set " +
                      internal::Reader::Excerpt(point.values.dump()) + ")");
  }
  RunConfig cfg = std::move(*read);
  cfg.case_name = h.name;
  cfg.run_name = run_name;
  cfg.study_run_name = h.run_names[ri];
  cfg.case_description = h.description;
  cfg.run_description = ReadDescription(run, path, rwhere);
  cfg.paper = h.paper;
  cfg.experiment = h.experiment;
  cfg.case_first = case_first;
  cfg.sweep_values = point.values;
  cfg.resolved = MakeOneRunStudy(study_name, std::move(merged), cfg);
  return cfg;
}

// A case: its header, its sweep's points, then each run at each point.
void ReadCase(const json& c, size_t ci, const std::string& path,
              const json& defaults, const StudyOverrides& overrides,
              std::set<std::string>* case_names, StudyInputs* inputs,
              StudyConfig* study) {
  const std::string cwhere = "cases[" + std::to_string(ci) + "]";
  Reader cr(c, path, cwhere);
  const CaseHeader h = ReadCaseHeader(c, &cr, path, cwhere, case_names);
  const json& runs = c["runs"];
  json base;
  const std::vector<SweepPoint> points =
      ReadCasePoints(c, cr, path, h, defaults, &base);
  if (study->runs.size() + runs.size() * points.size() > kMaxStudyRuns)
    cr.Fail("sweep", "the study would have more than " +
                         std::to_string(kMaxStudyRuns) + " runs");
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
    for (const SweepPoint& point : points)
      study->runs.push_back(ReadCaseRun(
          runs[ri], ri, run_base, point, ri == 0 && &point == &points.front(),
          rr, path, rwhere, h, study->name, overrides, inputs));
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

bool DelayConfig::IsValid(double tick_s, std::string* why) const {
  auto fail = [&](const char* key, const char* rule) {
    if (why) *why = std::string(key) + ": " + rule;
    return false;
  };
  for (const auto& [key, v] :
       {std::pair<const char*, int>{"command_ticks", command_ticks},
        {"measurement_ticks", measurement_ticks}})
    if (!(v >= 0 && v <= 1000)) return fail(key, "must be in [0, 1000]");
  if (!(jitter_s >= 0 && jitter_s < tick_s))
    return fail("jitter_s",
                "must be >= 0 and < one tick (1 / control_rate_hz)");
  return true;
}

bool SensorConfig::IsValid(std::string* why) const {
  auto fail = [&](const char* key, const char* rule) {
    if (why) *why = std::string(key) + ": " + rule;
    return false;
  };
  for (const auto& [key, v] :
       {std::pair<const char*, double>{"force_noise_N", force_noise_N},
        {"force_quantization_N", force_quantization_N},
        {"encoder_noise_rad", encoder_noise_rad},
        {"encoder_quantization_rad", encoder_quantization_rad}})
    if (!(v >= 0)) return fail(key, "must be >= 0");
  for (const auto& [key, q] :
       {std::pair<const char*, double>{"force_quantization_N",
                                       force_quantization_N},
        {"encoder_quantization_rad", encoder_quantization_rad}})
    if (q != 0 && q < 1e-12) return fail(key, "must be 0 or >= 1e-12");
  for (const auto& [key, v] :
       {std::pair<const char*, double>{"force_noise_N", force_noise_N},
        {"force_bias_N", force_bias_N},
        {"encoder_noise_rad", encoder_noise_rad},
        {"encoder_bias_rad", encoder_bias_rad}})
    if (!(std::abs(v) <= 1e3))
      return fail(key, "must be at most 1e3 in magnitude");
  if (!(force_cutoff_hz >= 0 && force_cutoff_hz <= 1e6))
    return fail("force_cutoff_hz", "must be in [0, 1e6] (0: no filter)");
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

StudyConfig ParseStudy(const std::string& text, const std::string& path,
                       const StudyOverrides& overrides) {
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
  study.overrides = overrides;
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
    ReadCase(cases[ci], ci, path, defaults, overrides, &case_names, &inputs,
             &study);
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

StudyConfig LoadStudy(const std::string& path,
                      const StudyOverrides& overrides) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw ConfigError(path + ": is a folder, not a study file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open study file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseStudy(ss.str(), path, overrides);
}

}  // namespace mfstudy::study
