// Tests for study/config.h: every class of bad study file is an error that
// names the file, the key, the value and the rule.
#include "study/config/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "model/kinematics.h"
#include "study/config/surface_config.h"
#include "tests/test_utilities.h"

namespace mfstudy::study {
namespace {

const std::string kStudyPath =
    std::string(MFSTUDY_SOURCE_DIR) + "/data/studies/paper.json";

nlohmann::json PaperStudy() {
  std::ifstream in(kStudyPath);
  return nlohmann::json::parse(in);
}

// Parses `j` as if it were data/studies/paper.json: the error must name the
// file and contain every part.
void ExpectError(const nlohmann::json& j, std::vector<std::string> parts) {
  parts.push_back("paper.json");
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      [&] { ParseStudy(j.dump(), kStudyPath); }, parts));
}

TEST(ConfigTest, PaperStudyIsValid) {
  const StudyConfig study = LoadStudy(kStudyPath);
  ASSERT_GE(study.runs.size(), 2u);
  const RunConfig& rnn = study.runs[0];
  EXPECT_EQ(rnn.case_name, "planar_fixed_point");
  EXPECT_EQ(rnn.run_name, "rnn");
  EXPECT_EQ(rnn.q0.size(), 4);
  EXPECT_DOUBLE_EQ(rnn.plant.contact.stiffness_N_per_m, 1000.0);
  EXPECT_DOUBLE_EQ(rnn.controller.k_f_N_per_m,
                   1000.0);  // defaults to the plant's
  EXPECT_TRUE(rnn.controller.formulation.optimise);
  EXPECT_FALSE(
      study.runs[1].controller.formulation.optimise);  // the run's override
}

TEST(ConfigTest, UnknownKey) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["gains"]["kp"] = 3;
  ExpectError(j, {"gains.kp", "unknown key"});
  j = PaperStudy();
  j["cases"][0]["runs"][0]["controler"] = nlohmann::json::object();
  ExpectError(j, {"controler", "unknown key"});
  j["cases"][0]["runs"][0]["controler"] =
      nullptr;  // merge-patch would drop it silently
  ExpectError(j, {"controler", "null is not a value"});
}

TEST(ConfigTest, WrongType) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["duration_s"] = "five";
  ExpectError(j, {"duration_s", "\"five\"", "must be a number"});
  j = PaperStudy();
  j["cases"][0]["q0"] = {1, 2};
  ExpectError(j, {"q0", "array of 4 numbers"});
}

TEST(ConfigTest, NegativeStiffness) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["plant"]["stiffness_N_per_m"] = -1000;
  ExpectError(j, {"plant.stiffness_N_per_m", "-1000", "must be >= 1"});
}

TEST(ConfigTest, MinAboveMaxLimits) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["limits"]["q_min"] = {-2, 3, -2, -2};
  ExpectError(j, {"limits.q_max", "entry 1", "min must be < max"});
}

TEST(ConfigTest, NonPositiveEps) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["gains"]["eps"] = 0;
  ExpectError(j, {"gains.eps", "must be > 0"});
}

TEST(ConfigTest, UnknownEnumValue) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["runs"][0]["controller"]["variant"] = "pid";
  ExpectError(j, {"controller.variant", "\"pid\"", "must be one of"});
}

TEST(ConfigTest, MissingFiles) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["robot"]["urdf"] = "../robots/nope.urdf";
  ExpectError(j, {"robot.urdf", "file not found"});
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      [] { LoadStudy("/nonexistent/study.json"); },
      {"/nonexistent/study.json", "cannot open"}));
  // A folder where a file belongs is named as a folder.
  j["cases"][0]["robot"]["urdf"] = "../robots";
  ExpectError(j, {"robot.urdf", "is a folder, not a URDF file"});
  j = PaperStudy();
  j["cases"][0]["surface"] = {{"type", "mesh"}, {"path", "../meshes"}};
  ExpectError(j, {"surface.path", "is a folder, not a mesh file"});
  const std::string folder = std::string(MFSTUDY_SOURCE_DIR) + "/data/studies";
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      [&] { LoadStudy(folder); }, {folder, "is a folder, not a study file"}));
}

// A direction is any non-zero finite vector, however large or small its
// components: its length is computed without overflow or underflow.
TEST(ConfigTest, DirectionsOfAnyMagnitude) {
  nlohmann::json j = PaperStudy();
  for (const double big : {1e308, 1e300, 1e200}) {
    j["cases"][0]["surface"]["normal"] = {0, big, big};
    const StudyConfig s = ParseStudy(j.dump(), kStudyPath);
    const surfaces::SurfaceProjection on =
        MakeSurface(s.runs[0].surface)->Project(Eigen::Vector3d(0, 1, 0));
    EXPECT_NEAR(on.n_W.y(), std::sqrt(0.5), 1e-15) << big;
    EXPECT_NEAR(on.n_W.z(), std::sqrt(0.5), 1e-15) << big;
  }
  j["cases"][0]["surface"]["normal"] = {0, 1e-160, 0};
  const StudyConfig s = ParseStudy(j.dump(), kStudyPath);
  EXPECT_EQ(
      MakeSurface(s.runs[0].surface)->Project(Eigen::Vector3d(0, 1, 0)).n_W,
      Eigen::Vector3d::UnitY());
  j["cases"][0]["surface"]["normal"] = {0, 0, 0};
  ExpectError(j, {"surface.normal", "must be a non-zero vector"});
  j = PaperStudy();
  nlohmann::json& arc = j["cases"][3];
  ASSERT_EQ(arc["surface"]["type"], "cylinder");
  arc["surface"]["axis"] = {0, 0, 0};
  ExpectError(j, {"surface.axis", "must be a non-zero vector"});
}

// A massless, inertia-less last link is a frame to the prescribed plant but
// leaves the servo plant's dynamics undetermined: refused for the servo,
// naming the URDF and the joint.
TEST(ConfigTest, AServoPlantNeedsTheLastLinkToResistTurning) {
  std::ifstream in(std::string(MFSTUDY_SOURCE_DIR) +
                   "/data/robots/planar4.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), {});
  const size_t at = urdf.rfind("<mass value=");
  const size_t end = urdf.find("/>", urdf.find("<inertia", at)) + 2;
  urdf.replace(at, end - at,
               "<mass value=\"0\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" "
               "iyy=\"0\" iyz=\"0\" izz=\"0\"/>");
  const std::string path = ::testing::TempDir() + "massless_tip.urdf";
  std::ofstream(path) << urdf;
  nlohmann::json j = PaperStudy();
  j["cases"][0]["robot"]["urdf"] = path;
  EXPECT_NO_THROW(ParseStudy(j.dump(), kStudyPath));
  j["cases"][0]["plant"]["tracking"] = "servo";
  ExpectError(j, {"plant.tracking", "massless_tip.urdf", "joint \"joint4\"",
                  "no inertia about its joint's axis"});
}

// A rule is said of the key the user wrote, with the value.
TEST(ConfigTest, RulesNameTheKeyAsWritten) {
  nlohmann::json j = PaperStudy();
  nlohmann::json& iiwa = j["cases"][4];
  ASSERT_EQ(iiwa["name"], "iiwa_set_point");
  iiwa["orientation"]["gain_per_s"] = 1e308;
  ExpectError(j, {"orientation.gain_per_s = 1e+308", "<= 1e6"});
}

TEST(ConfigTest, MissingRequiredKeyAndBadJson) {
  nlohmann::json j = PaperStudy();
  j["cases"][0].erase("duration_s");
  ExpectError(j, {"duration_s", "required key is missing"});
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      [] { ParseStudy("{ \"study\": ", kStudyPath); }, {"not valid JSON"}));
}

TEST(ConfigTest, SettleMustPrecedeTheEnd) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["settle_s"] = 10;
  ExpectError(j, {"settle_s", "must be < duration_s"});
}

TEST(ConfigTest, BadPaperBlock) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["paper"][0]["ours"] =
      "jmpi.J_tau_Nms";  // the case has no jmpi run
  ExpectError(j, {"paper[0].ours", "no run named \"jmpi\""});
  j = PaperStudy();
  j["cases"][0]["paper"][0]["tolerence"] = 0.1;
  ExpectError(j, {"paper[0].tolerence", "unknown key"});
  j = PaperStudy();
  j["cases"][0]["paper"][0]["ours"] = "exceeds(rnn, three, q_min)";
  ExpectError(j, {"paper[0].ours", "JOINT number"});
  // status(RUN): a status for its value, reason kinds by name.
  j = PaperStudy();
  nlohmann::json& f = j["cases"][0]["paper"][0];
  f["ours"] = "status(rnn)";
  ExpectError(j, {"paper[0].paper", "\"ok\", \"degraded\" or \"failed\""});
  f["paper"] = "degraded";
  f["reasons"] = {"lost_contact", "joint_positon"};
  ExpectError(j, {"paper[0].reasons", "each must be one of", "joint_position"});
  f["reasons"] = {"lost_contact", "lost_contact"};
  ExpectError(j, {"paper[0].reasons", "twice"});
  f["reasons"] = {"lost_contact"};
  const StudyConfig s = ParseStudy(j.dump(), kStudyPath);
  EXPECT_EQ(s.runs[0].paper[0].reasons,
            std::vector<ReasonKind>{ReasonKind::kLostContact});
  f["ours"] = "rnn.J_tau_Nms";
  ExpectError(j, {"paper[0].paper", "must be a number or true/false"});
  f["paper"] = 1;
  ExpectError(j, {"paper[0].reasons", "unknown key"});
}

TEST(ConfigTest, DuplicateRunName) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["runs"][1]["name"] = "rnn";
  ExpectError(j, {"runs[1].name", "duplicate run name"});
}

// Names are the enums' own (one spelling each); blocks that belong to the
// case are refused in a run; rules of a parameter type reach the reader.
TEST(ConfigTest, OneSpellingAndOneSourceOfEachRule) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["plant"]["contact_law"] = "kelvin-voigt";
  ExpectError(j, {"plant.contact_law", "\"kelvin_voigt\""});
  j = PaperStudy();
  j["cases"][0]["surface"]["type"] = "torus";
  ExpectError(
      j, {"surface.type", "\"plane\", \"cylinder\", \"sphere\", \"mesh\""});
  j = PaperStudy();
  j["cases"][0]["runs"][0]["paper"] = nlohmann::json::array();
  ExpectError(j, {"runs[0].paper", "belongs to the case"});
  j = PaperStudy();
  j["cases"][0]["controller"]["jmpi"]["sigma_threshold"] = 0;
  ExpectError(j, {"controller.jmpi.sigma_threshold", "must be > 0"});
  j = PaperStudy();
  j["cases"][0]["controller"]["max_newton_iterations"] = 0;
  ExpectError(j, {"controller.max_newton_iterations", "must be >= 1"});
  j = PaperStudy();
  j["cases"][0]["controller"]["certify_exact_every_ticks"] = 0;
  ExpectError(
      j, {"controller.certify_exact_every_ticks", "must be an integer >= 1"});
  j = PaperStudy();
  j["cases"][0]["controller"]["certify_tolerance_rad_per_s"] = -1e-7;
  ExpectError(j, {"controller.certify_tolerance_rad_per_s", "must be > 0"});
  j = PaperStudy();
  j["cases"][0]["plant"]["tracking"] = "servo";
  j["cases"][0]["plant"]["integrator_accuracy"] = 0.1;
  ExpectError(j, {"plant.integrator_accuracy", "<= 1e-2"});
}

// The engine: a known name, its own block only on its own engine, MuJoCo's
// rules named by their keys; the command line's engine is written into each
// run's keys, so it is resolved (and cached) as if the file said it.
TEST(ConfigTest, EngineKeysAreChecked) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["plant"]["engine"] = "bullet";
  ExpectError(j, {"plant.engine", "simbody", "mujoco"});
  j = PaperStudy();
  j["cases"][0]["plant"]["mujoco"]["contact"] = "law";
  ExpectError(j, {"plant.mujoco", "belongs to the MuJoCo engine"});
  if (!model::IsAvailable(model::Engine::kMujoco)) {
    j = PaperStudy();
    j["cases"][0]["plant"]["engine"] = "mujoco";
    ExpectError(j, {"plant.engine", "no MuJoCo"});
    return;
  }
  j = PaperStudy();
  j["cases"][0]["plant"]["engine"] = "mujoco";
  j["cases"][0]["plant"]["mujoco"]["contact"] = "soft";
  ExpectError(j, {"plant.mujoco.contact", "law", "native"});
  j["cases"][0]["plant"]["mujoco"]["contact"] = "native";  // prescribed
  ExpectError(j, {"plant.mujoco.contact", "needs a servo plant"});
  j["cases"][0]["plant"]["tracking"] = "servo";
  j["cases"][0]["surface"] = {
      {"type", "sphere"}, {"center", {0, 0, 0}}, {"radius_m", 0.008}};
  ExpectError(j, {"plant.mujoco.contact", "radius_m above"});
  j["cases"][0]["plant"]["contact_law"] = "hunt_crossley";
  ExpectError(j, {"plant.mujoco.contact", "no hunt_crossley"});
  // A mesh that is a height map (the bumpy plate) is MuJoCo's height field;
  // one that is not (a closed tetrahedron) is refused.
  j["cases"][0]["plant"]["contact_law"] = "linear";
  j["cases"][0]["surface"] = {{"type", "mesh"},
                              {"path", "../meshes/bumpy_plate.off"}};
  EXPECT_NO_THROW(ParseStudy(j.dump(), kStudyPath));
  const std::string tetrahedron = ::testing::TempDir() + "/tetrahedron.off";
  std::ofstream(tetrahedron) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  j["cases"][0]["surface"]["path"] = tetrahedron;
  ExpectError(j, {"plant.mujoco.contact", "height map"});
  j = PaperStudy();
  j["cases"][0]["plant"]["engine"] = "mujoco";
  j["cases"][0]["plant"]["tracking"] = "servo";
  j["cases"][0]["plant"]["integrator"] = "runge_kutta_merson";
  ExpectError(j, {"plant.integrator", "Simbody's"});

  const StudyConfig file = ParseStudy(PaperStudy().dump(), kStudyPath);
  StudyOverrides overrides;
  overrides.engine = model::Engine::kMujoco;
  const StudyConfig set =
      ParseStudy(PaperStudy().dump(), kStudyPath, overrides);
  ASSERT_EQ(set.runs.size(), file.runs.size());
  for (size_t i = 0; i < set.runs.size(); ++i) {
    EXPECT_EQ(file.runs[i].plant.engine, model::Engine::kSimbody);
    EXPECT_EQ(set.runs[i].plant.engine, model::Engine::kMujoco);
    EXPECT_EQ(set.runs[i].resolved["cases"][0]["plant"]["engine"], "mujoco");
  }
}

// The servo plant's blocks: each key checked where the user wrote it, and a
// servo's keys refused on a plant that has none.
TEST(ConfigTest, ServoPlantKeysAreChecked) {
  auto servo_study = [] {
    nlohmann::json j = PaperStudy();
    j["cases"][0]["plant"]["tracking"] = "servo";
    return j;
  };
  nlohmann::json j = PaperStudy();
  j["cases"][0]["plant"]["servo"]["kind"] = "position";
  ExpectError(j, {"plant.servo", "belongs to a servo plant"});
  j = servo_study();
  j["cases"][0]["plant"]["servo"]["kind"] = "pid";
  ExpectError(j, {"plant.servo.kind", "pi_velocity"});
  j = servo_study();
  j["cases"][0]["plant"]["servo"]["bandwidth_hz"] = 100;  // at 1 kHz
  ExpectError(j, {"plant.servo.bandwidth_hz", "<= rate_hz / (5 π)"});
  j = servo_study();
  j["cases"][0]["plant"]["servo"]["gain_per_s"] = 50;  // the PI loop's
  ExpectError(
      j, {"plant.servo.gain_per_s", "belongs to kind \"computed_torque\""});
  j = servo_study();  // a slow computed-torque servo: no bandwidth binds it
  j["cases"][0]["plant"]["servo"] = {
      {"kind", "computed_torque"}, {"rate_hz", 100}, {"gain_per_s", 50}};
  EXPECT_NO_THROW(ParseStudy(j.dump(), kStudyPath));
  j = servo_study();
  j["cases"][0]["plant"]["armature_kg_m2"] = {0.1, 0.1, 0.1};
  ExpectError(j, {"plant.armature_kg_m2", "4"});
  j["cases"][0]["plant"]["armature_kg_m2"] = {0.1, 0.1, -0.1, 0.1};
  ExpectError(j, {"plant.armature_kg_m2", "[0, 1e3]"});
  j["cases"][0]["plant"]["armature_kg_m2"] = {0.1, 0.1, 0.1, 0.1};
  j["cases"][0]["plant"]["integrator"] = "runge_kutta_merson";
  ExpectError(j, {"plant.armature_kg_m2", "semi_explicit_euler"});
  j = servo_study();
  j["cases"][0]["plant"]["servo"]["rate_hz"] = 5;
  ExpectError(j, {"plant.servo.rate_hz", "[10, 1e5]"});
  j = servo_study();
  j["cases"][0]["plant"]["servo"]["speed_error_bound_rad_per_s"] = 0;
  ExpectError(j, {"plant.servo.speed_error_bound_rad_per_s", "must be > 0"});
  j = servo_study();
  j["cases"][0]["plant"]["friction"]["coulomb_Nm"] = {0.1, 0.1, 0.1};
  ExpectError(j, {"plant.friction.coulomb_Nm", "array of 4 numbers"});
  j = servo_study();
  j["cases"][0]["plant"]["friction"]["viscous_Nms_per_rad"] = {0, 0, -1, 0};
  ExpectError(j, {"plant.friction.viscous_Nms_per_rad", "[0, 1e6]"});
  j = servo_study();
  j["cases"][0]["plant"]["delay"]["command_ticks"] = 1.5;
  ExpectError(j, {"plant.delay.command_ticks", "must be an integer"});
  j = servo_study();
  j["cases"][0]["plant"]["delay"]["jitter_s"] = 1e-3;  // one whole tick
  ExpectError(j, {"plant.delay.jitter_s", "< one tick"});
  j = servo_study();
  j["cases"][0]["plant"]["servo"]["rate_hz"] = 1e5;
  j["cases"][0]["duration_s"] = 2e3;  // 2e6 ticks, 2e8 servo updates
  ExpectError(j, {"duration_s", "<= 1e8 servo updates"});
  j = PaperStudy();
  j["cases"][0]["sensors"]["force_cutoff_hz"] = -1;
  ExpectError(j, {"sensors.force_cutoff_hz", "must be >= 0"});
}

// The sphere, added as docs/architecture.md's worked example, reads its keys.
TEST(ConfigTest, SphereSurface) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["surface"] = {
      {"type", "sphere"}, {"center", {0.3, -0.2, 0}}, {"radius_m", 0.2}};
  const StudyConfig study = ParseStudy(j.dump(), kStudyPath);
  const SurfaceConfig& s = study.runs[0].surface;
  EXPECT_EQ(s.type, SurfaceType::kSphere);
  EXPECT_EQ(s.sphere.radius_m, 0.2);
  EXPECT_NEAR(
      MakeSurface(s)->Project(Eigen::Vector3d(0.3, 0.1, 0)).signed_distance_m,
      0.1, 1e-15);
  j["cases"][0]["surface"]["radius_m"] = -1;
  ExpectError(j, {"surface.radius_m", "must be > 0"});
}

// The defaults a run gets are the parameter types' own member defaults.
TEST(ConfigTest, DefaultsAreTheTypesDefaults) {
  nlohmann::json j = PaperStudy();
  nlohmann::json expanded = j["defaults"];
  expanded.merge_patch(j["cases"][0]);
  j.erase("defaults");
  j["cases"] = {expanded};
  j["cases"][0].erase("gains");
  j["cases"][0]["controller"].erase("jmpi");
  j["cases"][0]["controller"].erase("rho");
  const StudyConfig study = ParseStudy(j.dump(), kStudyPath);
  const RunConfig& run = study.runs[0];
  const control::Gains gains;
  EXPECT_EQ(run.gains.k, gains.k);
  EXPECT_EQ(run.gains.alpha, gains.alpha);
  EXPECT_EQ(run.gains.beta, gains.beta);
  EXPECT_EQ(run.controller.jmpi.kappa, control::JmpiParams{}.kappa);
  EXPECT_EQ(run.controller.formulation.rho, control::QpFormulation{}.rho);
  EXPECT_EQ(run.controller.eps_s, ControllerConfig{}.eps_s);
  j["cases"][0]["controller"]["formulation"] = "literal";
  EXPECT_EQ(ParseStudy(j.dump(), kStudyPath).runs[0].controller.formulation.rho,
            control::QpFormulation::Literal().rho);
}

// Each input is read once per study and shared by its runs.
TEST(ConfigTest, RobotParsedOncePerStudy) {
  const StudyConfig study = LoadStudy(kStudyPath);
  const RunConfig& a = testing::FindRun(study, "planar_fixed_point", "rnn");
  const RunConfig& b = testing::FindRun(study, "planar_line", "rnn_noopt");
  EXPECT_EQ(a.robot.model.get(), b.robot.model.get());
}

// Names become file names and nothing else: identifiers only, and no two
// runs may share the stem of their figures and frames.
TEST(ConfigTest, NamesAreIdentifiers) {
  const std::string bad[] = {"<cd ..;touch X;echo ",
                             "../../x",
                             "..",
                             ".",
                             "",
                             "a/b",
                             std::string(65, 'a'),
                             std::string("a\0b", 3),
                             "-lead",
                             "sp ace"};
  for (const std::string& name : bad) {
    nlohmann::json j = PaperStudy();
    j["cases"][0]["name"] = name;
    ExpectError(j, {"cases[0].name", "must be a name of 1 to 64 characters"});
    j = PaperStudy();
    j["cases"][0]["runs"][1]["name"] = name;
    ExpectError(j, {"runs[1].name", "must be a name"});
    j = PaperStudy();
    j["study"] = name;
    ExpectError(j, {"study", "must be a name"});
  }
  nlohmann::json j = PaperStudy();
  j["cases"][0].erase("paper");  // its figures name the runs renamed here
  j["cases"][1].erase("paper");
  j["cases"][0]["name"] = "a_b";
  j["cases"][0]["runs"][0]["name"] = "c";
  j["cases"][1]["name"] = "a";
  j["cases"][1]["runs"][0]["name"] = "b_c";
  ExpectError(j, {"a_b/runs c", "a/runs b_c", "same file names"});
}

// Deep nesting is refused while parsing (no recursion runs away on it).
// A message quotes an excerpt of a long value or key, not all of it.
TEST(ConfigTest, MessagesQuoteAnExcerpt) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["gains"]["k"] = std::string(100000, 'x');
  try {
    ParseStudy(j.dump(), kStudyPath);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_LT(m.size(), 400u) << m.size();
    EXPECT_NE(m.find("(100002 bytes)"), std::string::npos) << m;
    EXPECT_NE(m.find("gains.k"), std::string::npos) << m;
  }
  j = PaperStudy();
  j["cases"][0]["gains"][std::string(5000, 'z')] = 1;
  try {
    ParseStudy(j.dump(), kStudyPath);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_LT(std::string(e.what()).size(), 400u);
  }
}

TEST(ConfigTest, NestingIsBounded) {
  std::string deep = "{\"study\": \"x\", \"cases\": ";
  for (int i = 0; i < 100000; ++i) deep += "[";
  for (int i = 0; i < 100000; ++i) deep += "]";
  deep += "}";
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      [&] { ParseStudy(deep, kStudyPath); }, {"nested deeper than 64"}));
}

// Smaller traps: a key given twice, a number beyond double, a run of no
// tick, a paper figure of a metric that does not exist.
TEST(ConfigTest, DuplicateKeysHugeNumbersEmptyRunsUnknownMetrics) {
  std::string text = PaperStudy().dump();
  text.insert(text.find("\"settle_s\""), "\"settle_s\": 1, ");
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      [&] { ParseStudy(text, kStudyPath); },
      {"paper.json", "\"settle_s\" is given twice"}));
  text = PaperStudy().dump();
  text.replace(text.find("\"duration_s\":5"), 14, "\"duration_s\":1e400");
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      [&] { ParseStudy(text, kStudyPath); }, {"paper.json", "not valid JSON"}));
  nlohmann::json j = PaperStudy();
  j["cases"][0]["control_rate_hz"] = 1e-3;
  ExpectError(j, {"duration_s", ">= 1 tick"});
  j = PaperStudy();
  j["cases"][0]["paper"][0]["ours"] = "rnn.steady_tau";
  ExpectError(j, {"paper[0].ours", "no metric named \"steady_tau\""});
}

// Settings that would make a run hang are refused before it starts.
TEST(ConfigTest, SettingsThatWouldHangAreRefused) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["plant"]["tracking"] = "servo";
  j["cases"][0]["plant"]["servo"]["kind"] = "computed_torque";
  j["cases"][0]["plant"]["servo"]["gain_per_s"] = 1e12;
  ExpectError(j, {"plant.servo.gain_per_s", "<= rate_hz"});
  j = PaperStudy();
  j["cases"][0]["controller"]["mode"] = "continuous";
  j["cases"][0]["controller"]["max_substep_s"] = 1e-300;
  ExpectError(j, {"controller.max_substep_s", ">= 1e-3 / control_rate_hz"});
  // About 1.4e6 s of work, accepted before.
  j = PaperStudy();
  j["cases"][0]["controller"]["mode"] = "sampled";
  j["cases"][0]["controller"]["updates_per_tick"] = 2000000000;
  ExpectError(j, {"controller.updates_per_tick = 2000000000", "<= 1000"});
  j["cases"][0]["controller"]["updates_per_tick"] = 1000;
  j["cases"][0]["duration_s"] = 1e4;
  ExpectError(j, {"duration_s", "<= 1e9 network updates"});
}

// Magnitudes that overflow a run (infinite columns, NaN torques, a trap in
// the exact solver, figures that cannot be drawn) are refused when read.
TEST(ConfigTest, MeaninglessMagnitudesAreRefused) {
  const std::vector<std::pair<std::vector<std::string>, double>> cases = {
      {{"plant", "gravity_m_per_s2"}, 0},  // set below as a vector
      {{"plant", "damping_Ns_per_m"}, 1e300},
      {{"plant", "stiffness_N_per_m"}, 1e300},
      {{"gains", "k"}, 1e308},
      {{"controller", "row_scale"}, 1e308},
      {{"controller", "jmpi", "lambda_max"}, 1e300},
      {{"sensors", "force_quantization_N"}, 1e-320},
  };
  for (const auto& [path, value] : cases) {
    nlohmann::json j = PaperStudy();
    nlohmann::json* at = &j["cases"][0];
    for (size_t i = 0; i + 1 < path.size(); ++i) at = &(*at)[path[i]];
    if (path.back() == "gravity_m_per_s2")
      (*at)[path.back()] = {0, -1e308, 0};
    else
      (*at)[path.back()] = value;
    ExpectError(j, {path.back()});
  }
  nlohmann::json j = PaperStudy();
  j["cases"][0]["reference"]["force_N"] = 1e300;
  ExpectError(j, {"reference.force_N", "at most 1e+06 N"});
  j = PaperStudy();
  nlohmann::json& arc = j["cases"][3];
  ASSERT_EQ(arc["reference"]["type"], "arc");
  arc["reference"]["radius_m"] = 1e300;
  ExpectError(j, {"reference.radius_m", "at most"});
  arc["reference"]["radius_m"] = 0.1;
  arc["reference"]["move_s"] = 1e-300;
  ExpectError(j, {"reference.move_s", ">= 1e-3"});
  // Surface geometry (found by a sweep of 1e300 over every number).
  j = PaperStudy();
  j["cases"][0]["surface"]["point"] = {1e300, 0, 0};
  ExpectError(j, {"surface.point", "at most 1e3 m"});
  j = PaperStudy();
  j["cases"][3]["surface"]["center"] = {0, -1e300, 0};
  ExpectError(j, {"surface.center", "at most 1e3 m"});
  j = PaperStudy();
  j["cases"][3]["reference"]["phi_end_rad"] = 1e300;
  ExpectError(j, {"reference.phi_end_rad", "at most 1000 rad"});
  j = PaperStudy();
  j["cases"][0]["plant"]["stiffness_N_per_m"] = 1e-300;  // k_f divides
  ExpectError(j, {"stiffness_N_per_m", ">= 1"});
}

// A start outside the joint limits (a sweep found q0 = 1e300 rad run as
// "degraded", every tick infeasible) is refused before anything runs.
TEST(ConfigTest, StartOutsideTheJointLimitsIsRefused) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["q0"][2] = 1e300;
  ExpectError(j, {"q0", "joint 3 starts at", "outside its limits"});
  j["cases"][0]["q0"][2] = 2.5;  // q_max is 2 rad
  ExpectError(j, {"q0", "joint 3"});
}

// `defaults` lies under every case, the case under its runs: each a JSON
// merge patch. Expanding paper.json's defaults into its cases by hand gives
// the same runs.
TEST(ConfigTest, DefaultsMergeUnderCasesAndRuns) {
  const nlohmann::json j = PaperStudy();
  ASSERT_TRUE(j.contains("defaults"));
  nlohmann::json expanded = j;
  expanded.erase("defaults");
  for (nlohmann::json& c : expanded["cases"]) {
    nlohmann::json merged = j["defaults"];
    merged.merge_patch(c);
    c = merged;
  }
  const StudyConfig a = ParseStudy(j.dump(), kStudyPath);
  const StudyConfig b = ParseStudy(expanded.dump(), kStudyPath);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (size_t i = 0; i < a.runs.size(); ++i)
    EXPECT_EQ(a.runs[i].resolved, b.runs[i].resolved) << a.runs[i].run_name;
  // The iiwa cases override the planar defaults.
  const RunConfig& iiwa = testing::FindCase(a, "iiwa_circle");
  EXPECT_EQ(iiwa.q0.size(), 7);
  EXPECT_DOUBLE_EQ(iiwa.control_rate_hz, 100);
  EXPECT_DOUBLE_EQ(testing::FindCase(a, "planar_line").control_rate_hz, 1000);
  // A run's override beats the case's, which beats the defaults'.
  nlohmann::json k = j;
  k["defaults"]["gains"]["k"] = 3;
  k["cases"][0]["gains"]["k"] = 5;
  k["cases"][0]["runs"][1]["gains"] = {{"k", 7}};
  const StudyConfig c = ParseStudy(k.dump(), kStudyPath);
  EXPECT_DOUBLE_EQ(c.runs[0].gains.k, 5);
  EXPECT_DOUBLE_EQ(c.runs[1].gains.k, 7);
  EXPECT_DOUBLE_EQ(testing::FindCase(c, "planar_line").gains.k, 3);
}

TEST(ConfigTest, DefaultsAreCheckedLikeCases) {
  nlohmann::json j = PaperStudy();
  j["defaults"]["gains"]["kp"] = 1;
  ExpectError(j, {"gains.kp", "unknown key"});
  j = PaperStudy();
  j["defaults"]["runs"] = nlohmann::json::array();
  ExpectError(j, {"defaults.runs", "belongs to a case"});
  j = PaperStudy();
  j["defaults"]["seed"] = nullptr;
  ExpectError(j, {"defaults.seed", "null is not a value"});
  j = PaperStudy();
  j["defaults"] = 3;
  ExpectError(j, {"defaults", "must be a JSON object"});
}

TEST(ConfigTest, DescriptionsOfStudyCaseAndRunAreKept) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["description"] = "the case";
  j["cases"][0]["runs"][1]["description"] = "the run";
  const StudyConfig s = ParseStudy(j.dump(), kStudyPath);
  EXPECT_EQ(s.description, j["description"].get<std::string>());
  EXPECT_EQ(s.runs[0].case_description, "the case");
  EXPECT_EQ(s.runs[0].run_description, "");
  EXPECT_EQ(s.runs[1].run_description, "the run");
  j["cases"][0]["runs"][1]["description"] = 4;
  ExpectError(j, {"description", "must be a string"});
}

// frames_s left out: six stills; []: none. `report` chooses a run's own
// figures and animation.
TEST(ConfigTest, FramesAndReportOptions) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["frames_s"] = nlohmann::json::array();
  j["cases"][0]["runs"][1]["report"] = {{"run_figures", false},
                                        {"animation", false}};
  const StudyConfig s = ParseStudy(j.dump(), kStudyPath);
  ASSERT_TRUE(s.runs[0].frame_times_s.has_value());
  EXPECT_TRUE(s.runs[0].frame_times_s->empty());
  EXPECT_FALSE(testing::FindCase(s, "planar_line").frame_times_s.has_value());
  EXPECT_TRUE(s.runs[0].report.run_figures && s.runs[0].report.animation);
  EXPECT_FALSE(s.runs[1].report.run_figures || s.runs[1].report.animation);
  j["cases"][0]["report"] = {{"frames", false}};
  ExpectError(j, {"report.frames", "unknown key"});
}

TEST(ConfigTest, LogOptions) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["runs"][1]["log"] = {
      {"csv", true}, {"every_ticks", 10}, {"gzip", true}};
  const StudyConfig s = ParseStudy(j.dump(), kStudyPath);
  EXPECT_TRUE(s.runs[0].log.csv);
  EXPECT_EQ(s.runs[0].log.every_ticks, 1);
  EXPECT_FALSE(s.runs[0].log.gzip);
  EXPECT_EQ(s.runs[1].log.every_ticks, 10);
  EXPECT_TRUE(s.runs[1].log.gzip);
  j["cases"][0]["runs"][1]["log"] = {{"every_ticks", 0}};
  ExpectError(j, {"log.every_ticks", ">= 1"});
  j["cases"][0]["runs"][1]["log"] = {{"format", "parquet"}};
  ExpectError(j, {"log.format", "unknown key"});
}

// Shards partition the study: run i (study order) is in shard i mod n + 1
// only, each shard in study order; a case split between shards loses its
// paper comparison.
TEST(ConfigTest, ShardsPartitionTheRuns) {
  const StudyConfig s = LoadStudy(kStudyPath);
  const int n = 3;
  std::vector<int> seen(s.runs.size(), 0);
  for (int k = 1; k <= n; ++k) {
    const StudyConfig shard = SelectShard(s, k, n);
    size_t last = 0;
    bool first = true;
    for (const RunConfig& r : shard.runs) {
      size_t i = 0;
      while (s.runs[i].case_name != r.case_name ||
             s.runs[i].run_name != r.run_name)
        ++i;
      EXPECT_EQ(static_cast<int>(i % n) + 1, k) << r.run_name;
      EXPECT_TRUE(first || i > last);
      first = false;
      last = i;
      ++seen[i];
      EXPECT_TRUE(r.paper.empty()) << r.case_name;  // every case is split
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
  EXPECT_EQ(SelectShard(s, 1, 1).runs.size(), s.runs.size());
  EXPECT_FALSE(SelectShard(s, 1, 1).runs[0].paper.empty());
  for (auto [k, m] : {std::pair{0, 3}, {4, 3}, {1, 0}, {20, 20}})
    EXPECT_THROW(SelectShard(s, k, m), ConfigError) << k << "/" << m;
}

TEST(ConfigTest, SelectRunsByCaseAndRunGlobs) {
  const StudyConfig s = LoadStudy(kStudyPath);
  auto names = [](const StudyConfig& t) {
    std::vector<std::string> out;
    for (const RunConfig& r : t.runs)
      out.push_back(r.case_name + "/" + r.run_name);
    return out;
  };
  EXPECT_EQ(names(SelectRuns(s, {"planar_fixed_point"})),
            (std::vector<std::string>{"planar_fixed_point/rnn",
                                      "planar_fixed_point/rnn_noopt"}));
  // Study order, whatever the order of the patterns.
  EXPECT_EQ(names(SelectRuns(s, {"iiwa_*/jmpi", "planar_l*/rnn_noopt"})),
            (std::vector<std::string>{"planar_line/rnn_noopt",
                                      "planar_line_fd10/rnn_noopt",
                                      "iiwa_circle/jmpi"}));
  // A case cut short cannot be compared with the paper; a whole one can.
  const StudyConfig part = SelectRuns(s, {"planar_arc/rnn", "planar_line"});
  EXPECT_TRUE(testing::FindCase(part, "planar_arc").paper.empty());
  EXPECT_FALSE(testing::FindCase(part, "planar_line").paper.empty());
  EXPECT_TRUE(testing::ThrowsContaining<ConfigError>(
      [&] {
        SelectRuns(s, {"planar_line", "planar_arc/rmm"});
      },
      {"--only planar_arc/rmm", "matches no run"}));
}

// A run's resolved config is a study of one run, read from anywhere: the
// same run, and resolved again to itself.
TEST(ConfigTest, ResolvedConfigIsAOneRunStudy) {
  const StudyConfig s = LoadStudy(kStudyPath);
  const std::string elsewhere =
      (std::filesystem::temp_directory_path() / "x" / "r.json").string();
  for (const RunConfig& r : s.runs) {
    const StudyConfig one = ParseStudy(r.resolved.dump(), elsewhere);
    ASSERT_EQ(one.runs.size(), 1u);
    const RunConfig& o = one.runs[0];
    EXPECT_EQ(o.case_name, r.case_name);
    EXPECT_EQ(o.run_name, r.run_name);
    EXPECT_EQ(o.q0, r.q0);
    EXPECT_EQ(o.robot.urdf_path, r.robot.urdf_path);
    EXPECT_EQ(o.resolved, r.resolved);
    EXPECT_TRUE(o.paper.empty());
  }
}

// One force convention for every reference type: force_N >= 0, the tool
// pressing along the surface's inward normal. The old vector is refused with
// its replacement named.
TEST(ConfigTest, ForceIsForceNForEveryReference) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["reference"]["F_d"] = {0, -10};
  ExpectError(j, {"reference.F_d", "replaced by force_N", "force_N 10"});
  j = PaperStudy();
  j["cases"][0]["reference"]["force_N"] = -10;
  ExpectError(j, {"reference.force_N", "must be >= 0"});
  j = PaperStudy();
  j["cases"][0]["reference"].erase("force_N");
  ExpectError(j, {"reference.force_N", "required key is missing"});
}

// q0 as a request: the tool on the surface point closest to the reference's
// start, inside the limits; the solved angles go into the resolved config.
TEST(ConfigTest, StartPoseFromInverseKinematics) {
  nlohmann::json j = PaperStudy();
  j["cases"][0]["q0"] = {{"ik", {{"seed", {1.57, -1.26, -0.52, -0.52}}}}};
  j["cases"][0]["reference"]["x_d"] = {0.25, 0.03};  // 3 cm above the plane
  StudyConfig s = ParseStudy(j.dump(), kStudyPath);
  const RunConfig& r = s.runs[0];
  const Eigen::VectorXd tool = model::CalcToolPosition(r.robot_model(), r.q0);
  EXPECT_NEAR(tool[0], 0.25, 1e-9);
  EXPECT_NEAR(tool[1], 0.0, 1e-9);  // on the plane y = 0
  EXPECT_TRUE((r.q0.array() >= r.bounds.q_min.array()).all() &&
              (r.q0.array() <= r.bounds.q_max.array()).all());
  const nlohmann::json& q0 = r.resolved["cases"][0]["q0"];
  ASSERT_TRUE(q0.is_array());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(q0[i].get<double>(), r.q0[i]);
  // The iiwa with its orientation task: the tool axis into the plane.
  j = PaperStudy();
  nlohmann::json& iiwa = j["cases"][4];
  ASSERT_EQ(iiwa["name"], "iiwa_set_point");
  iiwa["q0"] = {{"ik", {{"seed", iiwa["q0"]}}}};
  s = ParseStudy(j.dump(), kStudyPath);
  const RunConfig& i = testing::FindCase(s, "iiwa_set_point");
  const model::ChainPose pose = model::CalcChainPose(i.robot_model(), i.q0);
  EXPECT_NEAR(pose.X_WT.translation().z(), i.surface.plane.point_W.z(), 1e-9);
  EXPECT_LT((pose.X_WT.linear().col(2) + Eigen::Vector3d::UnitZ()).norm(),
            1e-8);
  // Without a seed: the middle of the ranges is the planar arm's straight,
  // singular pose, and the restarts find the pose from elsewhere.
  j = PaperStudy();
  j["cases"][0]["q0"] = {{"ik", nlohmann::json::object()}};
  j["cases"][0]["reference"]["x_d"] = {0.25, 0.03};
  s = ParseStudy(j.dump(), kStudyPath);
  EXPECT_NEAR(model::CalcToolPosition(s.runs[0].robot_model(), s.runs[0].q0)[0],
              0.25, 1e-9);
  // No pose reaches a point 1 m away; a seed must keep the limits.
  j = PaperStudy();
  j["cases"][0]["q0"] = {{"ik", nlohmann::json::object()}};
  j["cases"][0]["reference"]["x_d"] = {1.0, 0.0};
  ExpectError(j, {"q0.ik", "no pose inside the joint limits", "unreachable"});
  j["cases"][0]["q0"] = {{"ik", {{"seed", {3, 0, 0, 0}}}}};
  ExpectError(j, {"q0.ik.seed", "joint 1 is outside its limits"});
  j["cases"][0]["q0"] = {{"ikk", nlohmann::json::object()}};
  ExpectError(j, {"q0.ikk", "unknown key"});
}

// The shipped robustness study: at least 1000 random scenarios over both
// robots, each run with and without the torque term (the pairs its torque
// reduction needs), every start pose solved on its surface, no CSV kept.
TEST(ConfigTest, TheRobustnessStudyLoads) {
  const StudyConfig s = LoadStudy(std::string(MFSTUDY_SOURCE_DIR) +
                                  "/data/studies/robustness.json");
  std::set<std::string> robots, samples;
  int with = 0, without = 0;
  for (const RunConfig& r : s.runs) {
    robots.insert(std::filesystem::path(r.robot.urdf_path).filename().string());
    ASSERT_FALSE(r.sweep_values.empty()) << r.run_name;
    samples.insert(r.case_name + r.run_name.substr(r.run_name.rfind('-')));
    (r.controller.formulation.optimise ? with : without) += 1;
    EXPECT_FALSE(r.log.csv);
    const Eigen::VectorXd tool = model::CalcToolPosition(r.robot_model(), r.q0);
    const Eigen::Vector3d p = tool.size() == 3
                                  ? Eigen::Vector3d(tool)
                                  : Eigen::Vector3d(tool[0], tool[1], 0.0);
    EXPECT_LT(std::abs(MakeSurface(r.surface)->Project(p).signed_distance_m),
              1e-8)
        << r.case_name << "/" << r.run_name;
  }
  EXPECT_GE(samples.size(), 1000u);
  EXPECT_EQ(with, without);
  EXPECT_EQ(robots, (std::set<std::string>{"iiwa7.urdf", "planar4.urdf"}));
}

// controller.k_f_estimator and the plant's stiffness schedule and regions:
// read with their defaults, refused (naming key and rule) when wrong.
TEST(ConfigTest, OnlineEstimatorsAndChangingStiffness) {
  nlohmann::json j = PaperStudy();
  nlohmann::json& c = j["cases"][0];
  c["controller"]["k_f_estimator"] = {{"type", "kalman"}, {"force_sd_N", 0.1}};
  c["plant"]["stiffness_schedule"] = {
      {{"t_s", 1}, {"stiffness_N_per_m", 3000}, {"ramp_s", 0.5}}};
  c["plant"]["stiffness_regions"] = {{{"min_m", {0, -1, -1}},
                                      {"max_m", {0.1, 1, 1}},
                                      {"stiffness_N_per_m", 500}}};
  const StudyConfig s = ParseStudy(j.dump(), kStudyPath);
  const RunConfig& r = s.runs[0];
  ASSERT_TRUE(r.controller.k_f_estimator);
  EXPECT_EQ(r.controller.k_f_estimator->type, KfEstimatorType::kKalman);
  EXPECT_EQ(r.controller.k_f_estimator->kalman.force_sd_N, 0.1);
  EXPECT_EQ(r.controller.k_f_estimator->prior.k_f_N_per_m,
            r.controller.k_f_N_per_m);
  ASSERT_EQ(r.plant.contact.stiffness_schedule.size(), 1u);
  EXPECT_EQ(r.plant.contact.stiffness_schedule[0].ramp_s, 0.5);
  ASSERT_EQ(r.plant.contact.stiffness_regions.size(), 1u);
  EXPECT_EQ(r.plant.contact.stiffness_regions[0].max_W.x(), 0.1);
  nlohmann::json bad = j;
  bad["cases"][0]["controller"]["k_f_estimator"] = {{"type", "kalman"},
                                                    {"forgetting", 0.9}};
  ExpectError(bad, {"k_f_estimator.forgetting", "belongs to type \"rls\""});
  bad["cases"][0]["controller"]["k_f_estimator"] = {{"type", "magic"}};
  ExpectError(bad, {"k_f_estimator.type", "must be one of"});
  bad["cases"][0]["controller"]["k_f_estimator"] = {{"type", "rls"},
                                                    {"forgetting", 1.5}};
  ExpectError(bad, {"forgetting", "must be in (0, 1]"});
  bad = j;
  bad["cases"][0]["plant"]["stiffness_schedule"].push_back(
      {{"t_s", 0.5}, {"stiffness_N_per_m", 2000}});
  ExpectError(bad, {"in order"});
  bad = j;
  bad["cases"][0]["plant"]["stiffness_regions"][0]["max_m"] = {-1, 1, 1};
  ExpectError(bad, {"min_m must be <= max_m"});
  bad = j;
  bad["cases"][0]["plant"]["stiffness_schedule"][0]["when"] = 1;
  ExpectError(bad, {"stiffness_schedule[0].when", "unknown key"});
}

TEST(ConfigTest, HuntCrossleyEstimatorResettingAndRecoveryKeys) {
  nlohmann::json j = PaperStudy();
  nlohmann::json& c = j["cases"][0];
  c["controller"]["k_f_estimator"] = {
      {"type", "hunt_crossley"},   {"exponent", 1.2},
      {"exponent_sd", 0.3},        {"damping_sd_Ns_per_m", 5},
      {"depth_scale_m", 2e-3},     {"forgetting", 0.99},
      {"reset_innovation_N", 0.5}, {"min_force_N", 0.1}};
  c["report"] = {
      {"recovery_band_N", 0.2}, {"recovery_s", 2}, {"k_f_segments", true}};
  j["cases"][1]["reference"]["force_amplitude"] = 0.25;
  j["cases"][1]["reference"]["force_omega_rad_per_s"] = 3;
  const StudyConfig s = ParseStudy(j.dump(), kStudyPath);
  const RunConfig& r = s.runs[0];
  ASSERT_TRUE(r.controller.k_f_estimator);
  const KfEstimatorConfig& e = *r.controller.k_f_estimator;
  EXPECT_EQ(e.type, KfEstimatorType::kHuntCrossley);
  EXPECT_EQ(e.hunt_crossley.exponent, 1.2);
  EXPECT_EQ(e.hunt_crossley.exponent_sd, 0.3);
  EXPECT_EQ(e.hunt_crossley.damping_sd_Ns_per_m, 5);
  EXPECT_EQ(e.hunt_crossley.depth_scale_m, 2e-3);
  EXPECT_EQ(e.hunt_crossley.forgetting, 0.99);
  EXPECT_EQ(e.hunt_crossley.reset_innovation_N, 0.5);
  EXPECT_EQ(e.min_force_N, 0.1);
  EXPECT_EQ(r.report.recovery_band_N, 0.2);
  EXPECT_EQ(r.report.recovery_s, 2);
  EXPECT_TRUE(r.report.k_f_segments);
  const RunConfig& line = testing::FindRun(s, "planar_line", "rnn");
  EXPECT_EQ(line.reference.force_amplitude, 0.25);
  EXPECT_EQ(line.reference.force_omega_rad_per_s, 3);

  auto estimator = [&](nlohmann::json block) {
    nlohmann::json bad = PaperStudy();
    bad["cases"][0]["controller"]["k_f_estimator"] = std::move(block);
    return bad;
  };
  ExpectError(estimator({{"type", "hunt_crossley"}, {"exponent", 4}}),
              {"k_f_estimator.exponent", "must be in [0.5, 3]"});
  ExpectError(estimator({{"type", "kalman"}, {"exponent", 1.5}}),
              {"k_f_estimator.exponent", "belongs to type \"hunt_crossley\""});
  ExpectError(estimator({{"type", "adaptive"}, {"reset_innovation_N", 1}}),
              {"belongs to type \"rls\" or \"hunt_crossley\""});
  ExpectError(estimator({{"type", "rls"}, {"depth_scale_m", 1e-3}}),
              {"k_f_estimator.depth_scale_m",
               "belongs to type \"adaptive\" or \"hunt_crossley\""});
  ExpectError(estimator({{"type", "rls"}, {"min_force_N", -1}}),
              {"k_f_estimator.min_force_N"});
  nlohmann::json bad = PaperStudy();
  bad["cases"][0]["report"] = {{"recovery_s", 0}};
  ExpectError(bad, {"report.recovery_s"});
}

}  // namespace
}  // namespace mfstudy::study
