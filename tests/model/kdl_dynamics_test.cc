// Tests for model/plant.h's rigid-body dynamics against Orocos KDL, an
// independent implementation reading the same URDF with its own parser
// (kdl_parser): the mass matrix, the gravity torques, the Coriolis and
// centrifugal torques and inverse dynamics of every shipped robot agree to
// 1e-9 (relative) at 1000 seeded random states each, and a URDF with one
// link's inertia changed by 1 % is told apart.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <random>
#include <regex>
#include <sstream>

#include "model/plant.h"
#include "surfaces/surface.h"

namespace mfstudy::model {
namespace {

constexpr double kTolerance = 1e-9;
const Eigen::Vector3d kGravity(0, 0, -9.81);

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// KDL's chain from the URDF's root to `tip`, from the URDF's text.
KDL::Chain KdlChain(const std::string& urdf_text, const std::string& tip) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromString(urdf_text, tree))
    throw std::runtime_error("kdl_parser cannot read the URDF");
  KDL::Chain chain;
  if (!tree.getChain(tree.getRootSegment()->first, tip, chain))
    throw std::runtime_error("KDL has no chain to " + tip);
  return chain;
}

KDL::JntArray ToKdl(const Eigen::VectorXd& v) {
  KDL::JntArray a(static_cast<unsigned>(v.size()));
  a.data = v;
  return a;
}

// |a − b|∞ / max(|b|∞, 1e-9): relative, but an exact zero of one side (a
// planar arm's gravity along its axes) against round-off of the other is not
// an error.
double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() /
         std::max(b.cwiseAbs().maxCoeff(), 1e-9);
}

// The largest relative error over `samples` random states, of each of M,
// g, c and τ, between the plant of `urdf` and KDL's chain of `kdl_text`.
struct Errors {
  double mass{0}, gravity{0}, coriolis{0}, inverse_dynamics{0};
  double max() const {
    return std::max({mass, gravity, coriolis, inverse_dynamics});
  }
};

Errors Compare(const std::string& urdf, const std::string& kdl_text,
               int samples) {
  const RobotModel robot = RobotModel::LoadUrdf(urdf, "tool", TaskSpace::kXYZ);
  PlantOptions options;
  options.gravity_W = kGravity;
  const Plant plant(robot,
                    surfaces::MakePlaneSurface(
                        {Eigen::Vector3d(0, 0, -10), Eigen::Vector3d::UnitZ()}),
                    options);
  const KDL::Chain chain = KdlChain(kdl_text, "tool");
  const int n = robot.num_dofs();
  EXPECT_EQ(static_cast<int>(chain.getNrOfJoints()), n);
  const KDL::Vector g(kGravity.x(), kGravity.y(), kGravity.z());
  KDL::ChainDynParam params(chain, g);
  KDL::ChainIdSolver_RNE rne(chain, g);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  Errors worst;
  for (int k = 0; k < samples; ++k) {
    Eigen::VectorXd q(n), dq(n), ddq(n);
    for (int i = 0; i < n; ++i) {
      // Within the joint's limits; a continuous joint's over a turn.
      const JointLimits& l = robot.joints()[i].limits;
      const double lo = std::max(l.q_min_rad, -M_PI),
                   hi = std::min(l.q_max_rad, M_PI);
      q[i] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * unit(rng);
      dq[i] = 2 * unit(rng);
      ddq[i] = 5 * unit(rng);
    }
    KDL::JntSpaceInertiaMatrix M(n);
    KDL::JntArray gravity(n), coriolis(n), tau(n);
    params.JntToMass(ToKdl(q), M);
    params.JntToGravity(ToKdl(q), gravity);
    params.JntToCoriolis(ToKdl(q), ToKdl(dq), coriolis);
    KDL::Wrenches no_wrench(chain.getNrOfSegments(), KDL::Wrench::Zero());
    EXPECT_GE(rne.CartToJnt(ToKdl(q), ToKdl(dq), ToKdl(ddq), no_wrench, tau),
              0);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const Eigen::VectorXd g_ours = plant.CalcInverseDynamics(q, zero, zero);
    const Eigen::VectorXd c_ours =
        plant.CalcInverseDynamics(q, dq, zero) - g_ours;
    worst.mass =
        std::max(worst.mass, RelativeError(plant.CalcMassMatrix(q), M.data));
    worst.gravity =
        std::max(worst.gravity, RelativeError(g_ours, gravity.data));
    worst.coriolis =
        std::max(worst.coriolis, RelativeError(c_ours, coriolis.data));
    worst.inverse_dynamics = std::max(
        worst.inverse_dynamics,
        RelativeError(plant.CalcInverseDynamics(q, dq, ddq), tau.data));
  }
  return worst;
}

class KdlDynamicsTest : public ::testing::TestWithParam<const char*> {};

TEST_P(KdlDynamicsTest, SimbodyAgreesWithKdl) {
  const std::string urdf =
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/" + GetParam();
  const Errors e = Compare(urdf, Slurp(urdf), 1000);
  std::ostringstream worst;
  worst << e.max();
  RecordProperty("max_relative_error", worst.str());
  EXPECT_LE(e.mass, kTolerance);
  EXPECT_LE(e.gravity, kTolerance);
  EXPECT_LE(e.coriolis, kTolerance);
  EXPECT_LE(e.inverse_dynamics, kTolerance);
}

// The check can fail: KDL given a URDF whose heaviest moving link's mass, or
// its principal moments of inertia, are 1 % larger disagrees far beyond the
// tolerance.
TEST_P(KdlDynamicsTest, APerturbedInertiaIsToldApart) {
  const std::string urdf =
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/" + GetParam();
  std::string text = Slurp(urdf);
  // A moving link's: the root link (before the first joint) is fixed, and KDL
  // ignores its inertia.
  const std::regex mass("<mass value=\"([0-9.eE+-]+)\"");
  std::smatch heaviest;
  double most = 0;
  const auto first_joint = text.begin() + text.find("<joint");
  for (auto it = std::sregex_iterator(first_joint, text.end(), mass);
       it != std::sregex_iterator(); ++it)
    if (const double m = std::stod((*it)[1]); m > most) {
      most = m;
      heaviest = *it;
    }
  ASSERT_GT(most, 0) << "no link with mass in " << urdf;
  const size_t at = (first_joint - text.begin()) + heaviest.position(0);
  std::ostringstream scaled;
  scaled.precision(17);
  scaled << "<mass value=\"" << 1.01 * most << "\"";
  std::string heavier = text;
  heavier.replace(at, heaviest.length(0), scaled.str());
  EXPECT_GT(Compare(urdf, heavier, 50).max(), 1e3 * kTolerance) << "mass";
  // The same link's rotational inertia: its principal moments 1 % larger
  // (still a valid inertia).
  const size_t begin = text.find("<inertia ", at);
  const size_t end = text.find("/>", begin);
  ASSERT_NE(begin, std::string::npos);
  std::string tag = text.substr(begin, end - begin);
  for (const char* key : {"ixx", "iyy", "izz"}) {
    const std::regex moment(std::string(key) + "=\"([0-9.eE+-]+)\"");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(tag, m, moment)) << key << " in " << tag;
    std::ostringstream value;
    value.precision(17);
    value << key << "=\"" << 1.01 * std::stod(m[1]) << "\"";
    tag.replace(m.position(0), m.length(0), value.str());
  }
  std::string wider = text;
  wider.replace(begin, end - begin, tag);
  EXPECT_GT(Compare(urdf, wider, 50).max(), 1e3 * kTolerance) << "inertia";
}

INSTANTIATE_TEST_SUITE_P(Robots, KdlDynamicsTest,
                         ::testing::Values("planar4.urdf", "iiwa7.urdf",
                                           "ur5_like.urdf"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           const std::string file = p.param;
                           return file.substr(0, file.find('.'));
                         });

}  // namespace
}  // namespace mfstudy::model
