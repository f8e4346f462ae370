// Tests for control/primal_dual_certificate.h on QPs whose optimum and duals
// are known by hand. tests/study/certify/qp_certificate_test.cc checks the
// bound against CGAL's exact optimum on random instances of (20).
#include "control/primal_dual_certificate.h"

#include <gtest/gtest.h>

#include <limits>

#include "tests/control/hand_solved_qps.h"

namespace mfstudy::control {
namespace {

using testing::kInf;

// OneBoundActiveQp: ω* = (0.5, 0.5), λ₁* = 1.5, the upper bound's dual 1.
using testing::OneBoundActiveQp;
const Eigen::Vector2d kOptimum(0.5, 0.5);
const Eigen::VectorXd kLambda1 = Eigen::VectorXd::Constant(1, 1.5);
const Eigen::VectorXd kNoLambda2 = Eigen::VectorXd::Zero(4);
constexpr double kMaxMove = 1e-7;

TEST(PrimalDualCertificateTest, ExactKktPointIsCertifiedToRounding) {
  const PrimalDualCertificate c = CalcPrimalDualCertificate(
      OneBoundActiveQp(), kOptimum, kLambda1, kNoLambda2, kMaxMove);
  EXPECT_LE(c.constraint_move, 1e-13);
  EXPECT_LE(c.distance_bound, 1e-13);
  EXPECT_GT(c.distance_bound, 0.0);  // the rounding allowance, never zero
}

// A dual off by δ leaves the residual r = −δ in the free joint's row (the
// bound's dual takes the other): the bound is |δ|/ρ.
TEST(PrimalDualCertificateTest, WrongDualGivesItsResidualOverRho) {
  for (const double delta : {1e-9, 1e-6, 1e-3}) {
    const Eigen::VectorXd lambda1 = kLambda1.array() + delta;
    const PrimalDualCertificate c = CalcPrimalDualCertificate(
        OneBoundActiveQp(), kOptimum, lambda1, kNoLambda2, kMaxMove);
    EXPECT_GE(c.distance_bound, delta);
    EXPECT_NEAR(c.distance_bound, delta, 1e-13) << delta;
    EXPECT_LE(c.constraint_move, 1e-13);
  }
}

// No constraints: ω* = −c/ρ, and at ω̂ = ω* + d the residual is ρ d, so the
// bound equals the distance (to rounding): the bound is tight here.
TEST(PrimalDualCertificateTest, UnconstrainedBoundIsTheDistance) {
  VelocityQp qp;
  qp.c = Eigen::Vector3d(1.0, -2.0, 0.5);
  qp.E = Eigen::MatrixXd::Zero(0, 3);
  qp.b = Eigen::VectorXd::Zero(0);
  qp.rho = 0.25;
  qp.w_min = Eigen::Vector3d::Constant(-kInf);
  qp.w_max = Eigen::Vector3d::Constant(kInf);
  qp.G = Eigen::MatrixXd::Zero(6, 3);
  qp.h = Eigen::VectorXd::Constant(6, kInf);
  const Eigen::Vector3d optimum = -qp.c / qp.rho;
  const Eigen::Vector3d d(3e-7, -1e-7, 2e-7);
  const PrimalDualCertificate c =
      CalcPrimalDualCertificate(qp, optimum + d, Eigen::VectorXd::Zero(0),
                                Eigen::VectorXd::Zero(6), kMaxMove);
  EXPECT_GE(c.distance_bound, d.norm());
  EXPECT_NEAR(c.distance_bound, d.norm(), 1e-12);
  EXPECT_EQ(c.constraint_move, 0.0);
}

// A command off the equality row is feasible only for a moved b: the move,
// as a distance in ω, is |E ω̂ − b| / ‖E‖ = 1e-6/√2.
TEST(PrimalDualCertificateTest, InfeasibleCommandShowsAsConstraintMove) {
  const Eigen::Vector2d w(0.5 - 1e-6, 0.5);  // E w − b = −1e-6
  const PrimalDualCertificate c = CalcPrimalDualCertificate(
      OneBoundActiveQp(), w, kLambda1, kNoLambda2, kMaxMove);
  EXPECT_GE(c.constraint_move, 1e-6 / std::sqrt(2.0));
  EXPECT_NEAR(c.constraint_move, 1e-6 / std::sqrt(2.0), 1e-12);
}

// A bound the gradient pushes against but the command stands off by more
// than max_move keeps no dual: the gradient shows in the bound instead.
TEST(PrimalDualCertificateTest, BoundFartherThanMaxMoveTakesNoDual) {
  const Eigen::Vector2d w(0.5 + 1e-6, 0.5 - 1e-6);  // on E w = b, inside
  const PrimalDualCertificate near = CalcPrimalDualCertificate(
      OneBoundActiveQp(), w, kLambda1, kNoLambda2, 1e-5);
  const PrimalDualCertificate far = CalcPrimalDualCertificate(
      OneBoundActiveQp(), w, kLambda1, kNoLambda2, 1e-7);
  EXPECT_NEAR(near.constraint_move, 1e-6, 1e-12);  // the bound moved onto ω̂
  EXPECT_LE(far.constraint_move, 1e-13);           // nothing moved
  EXPECT_GT(far.distance_bound, 0.9);  // the dual μ = 1 left in r, over ρ = 1
}

// A torque-rate dual on a row far from active is dropped (any λ₂ ≥ 0 is a
// dual), so its share of the gradient shows in the residual instead of a
// large move of the row.
TEST(PrimalDualCertificateTest, DualOnInactiveRowIsDropped) {
  VelocityQp qp = OneBoundActiveQp();
  qp.G(0, 0) = 1.0;  // ω₁ ≤ 1: slack 0.5 at the optimum
  Eigen::VectorXd lambda2 = kNoLambda2;
  lambda2[0] = 1e-8;
  const PrimalDualCertificate c =
      CalcPrimalDualCertificate(qp, kOptimum, kLambda1, lambda2, kMaxMove);
  EXPECT_LE(c.constraint_move, 1e-13);
  EXPECT_LE(c.distance_bound, 1e-13);
}

TEST(PrimalDualCertificateTest, WithoutDampingThereIsNoDistanceBound) {
  VelocityQp qp = OneBoundActiveQp();
  qp.rho = 0.0;
  EXPECT_EQ(
      CalcPrimalDualCertificate(qp, kOptimum, kLambda1, kNoLambda2, kMaxMove)
          .distance_bound,
      kInf);
}

TEST(PrimalDualCertificateTest, MismatchedOrNonFiniteInputsAreNotCertified) {
  const VelocityQp qp = OneBoundActiveQp();
  Eigen::VectorXd nan_dual = kLambda1;
  nan_dual[0] = std::nan("");
  for (const PrimalDualCertificate& c :
       {CalcPrimalDualCertificate(qp, Eigen::Vector3d::Zero(), kLambda1,
                                  kNoLambda2, kMaxMove),
        CalcPrimalDualCertificate(qp, kOptimum, nan_dual, kNoLambda2,
                                  kMaxMove)}) {
    EXPECT_EQ(c.distance_bound, kInf);
    EXPECT_EQ(c.constraint_move, kInf);
  }
}

// The perturbed QP it names: b' = E ω̂, the used box bound onto ω̂.
TEST(PrimalDualCertificateTest, NamesThePerturbedQp) {
  const Eigen::Vector2d w(0.5 - 1e-10, 0.5 - 1e-10);
  VelocityQp moved;
  CalcPrimalDualCertificate(OneBoundActiveQp(), w, kLambda1, kNoLambda2,
                            kMaxMove, &moved);
  EXPECT_DOUBLE_EQ(moved.b[0], 1.0 - 2e-10);
  EXPECT_EQ(moved.w_max[1], w[1]);
  EXPECT_EQ(moved.w_max[0], kInf);
}

}  // namespace
}  // namespace mfstudy::control
