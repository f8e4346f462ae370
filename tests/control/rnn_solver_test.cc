// Tests for control/rnn_solver.h on hand-solvable QPs with known primal and
// dual solutions, and the network's dynamics against its equilibrium.
#include "control/rnn_solver.h"

#include <gtest/gtest.h>

#include <limits>

#include "tests/control/explicit_rnn.h"
#include "tests/control/hand_solved_qps.h"

namespace mfstudy::control {
namespace {

using testing::EqualityOnlyQp;

using testing::kInf;

// The solver stops at ‖Φ‖∞ ≤ 1e-10; Φ is linear near the solution with
// slopes of order 1 here, so the iterate is within ~1e-10 of the optimum.
constexpr double kTol = 1e-9;

TEST(RnnSolverTest, EqualityOnly) {
  const RnnResult r =
      SolveRnnEquilibrium(EqualityOnlyQp(), RnnState::Zero(2, 1), RnnOptions{});
  EXPECT_EQ(r.summary.status, SolveStatus::kConverged);
  EXPECT_NEAR(r.state.omega[0], 0.0, kTol);
  EXPECT_NEAR(r.state.omega[1], 1.0, kTol);
  EXPECT_NEAR(r.state.lambda1[0], 1.0, kTol);
  EXPECT_LE(r.summary.kkt_residual, 1e-10);
}

// ω₂ ≤ 0.5 active: ω* = (0.5, 0.5); stationarity of free ω₁: 0.5 + 1 − λ = 0.
TEST(RnnSolverTest, OneBoxBoundActive) {
  VelocityQp qp = EqualityOnlyQp();
  qp.w_max[1] = 0.5;
  const RnnResult r =
      SolveRnnEquilibrium(qp, RnnState::Zero(2, 1), RnnOptions{});
  EXPECT_EQ(r.summary.status, SolveStatus::kConverged);
  EXPECT_NEAR(r.state.omega[0], 0.5, kTol);
  EXPECT_NEAR(r.state.omega[1], 0.5, kTol);
  EXPECT_NEAR(r.state.lambda1[0], 1.5, kTol);
}

// The same bound written as a torque-rate row g₀ = ω₂ − 0.5 ≤ 0: its dual is
// the bound's multiplier ν = λ − ω₂ = 1.
TEST(RnnSolverTest, TorqueRateBoundActive) {
  VelocityQp qp = EqualityOnlyQp();
  qp.G(0, 1) = 1.0;
  qp.h[0] = 0.5;
  const RnnResult r =
      SolveRnnEquilibrium(qp, RnnState::Zero(2, 1), RnnOptions{});
  EXPECT_EQ(r.summary.status, SolveStatus::kConverged);
  EXPECT_NEAR(r.state.omega[0], 0.5, kTol);
  EXPECT_NEAR(r.state.omega[1], 0.5, kTol);
  EXPECT_NEAR(r.state.lambda1[0], 1.5, kTol);
  EXPECT_NEAR(r.state.lambda2[0], 1.0, kTol);
  EXPECT_NEAR(r.state.lambda2.tail(3).norm(), 0.0, kTol);
}

TEST(RnnSolverTest, RedundantEqualityRows) {
  VelocityQp qp = EqualityOnlyQp();
  qp.E = Eigen::MatrixXd(2, 2);
  qp.E << 1, 1, 2, 2;  // the literal A J has m such redundant rows
  qp.b = Eigen::Vector2d(1.0, 2.0);
  const RnnResult r =
      SolveRnnEquilibrium(qp, RnnState::Zero(2, 2), RnnOptions{});
  EXPECT_EQ(r.summary.status, SolveStatus::kConverged);
  EXPECT_NEAR(r.state.omega[0], 0.0, kTol);
  EXPECT_NEAR(r.state.omega[1], 1.0, kTol);
  // Only Eᵀλ₁ is determined: λ₁ + 2λ₂ = 1.
  EXPECT_NEAR(r.state.lambda1[0] + 2 * r.state.lambda1[1], 1.0, kTol);
}

// ω₁ + ω₂ = 10 inside |ω| ≤ 1 is impossible: reported, and the least-squares ω
// (1, 1) returned.
TEST(RnnSolverTest, InfeasibleEqualityIsReported) {
  VelocityQp qp = EqualityOnlyQp();
  qp.b[0] = 10.0;
  qp.w_min = Eigen::Vector2d(-1, -1);
  qp.w_max = Eigen::Vector2d(1, 1);
  const RnnResult r =
      SolveRnnEquilibrium(qp, RnnState::Zero(2, 1), RnnOptions{});
  EXPECT_EQ(r.summary.status, SolveStatus::kInfeasible);
  EXPECT_NE(r.summary.message.find("unreachable inside the bounds"),
            std::string::npos);
  EXPECT_NEAR(r.state.omega[0], 1.0, 1e-9);
  EXPECT_NEAR(r.state.omega[1], 1.0, 1e-9);
}

TEST(RnnSolverTest, NonFiniteInputIsReported) {
  VelocityQp qp = EqualityOnlyQp();
  qp.b[0] = std::numeric_limits<double>::quiet_NaN();
  const RnnResult r =
      SolveRnnEquilibrium(qp, RnnState::Zero(2, 1), RnnOptions{});
  EXPECT_EQ(r.summary.status, SolveStatus::kNonFinite);
  EXPECT_EQ(r.state.omega, Eigen::Vector2d::Zero());
}

TEST(RnnSolverTest, CrossedBoundsAreRepaired) {
  VelocityQp qp = EqualityOnlyQp();
  qp.w_min = Eigen::Vector2d(-2, -2);
  qp.w_max =
      Eigen::Vector2d(-3, 2);  // joint 1 beyond its upper limit: escape −3 < −2
  EXPECT_TRUE(RepairBounds(&qp));
  EXPECT_EQ(qp.w_max[0], -2);
  EXPECT_EQ(qp.w_min[0], -2);
}

TEST(RnnSolverTest, WarmStartAtTheOptimumTakesNoIteration) {
  const VelocityQp qp = EqualityOnlyQp();
  const RnnResult first =
      SolveRnnEquilibrium(qp, RnnState::Zero(2, 1), RnnOptions{});
  const RnnResult again = SolveRnnEquilibrium(qp, first.state, RnnOptions{});
  EXPECT_EQ(again.summary.iterations, 0);
  EXPECT_EQ(again.summary.status, SolveStatus::kConverged);
}

// The network (23) integrated by explicit Euler rests at the same point the
// solver finds: the derivative vanishes there, and integration reaches it.
TEST(RnnSolverTest, ExplicitNetworkConvergesToTheEquilibrium) {
  VelocityQp qp = EqualityOnlyQp();
  qp.w_max[1] = 0.5;
  const RnnResult eq =
      SolveRnnEquilibrium(qp, RnnState::Zero(2, 1), RnnOptions{});
  const RnnState d = CalcRnnDerivative(qp, eq.state, 1.0);
  EXPECT_LT(d.omega.norm() + d.lambda1.norm() + d.lambda2.norm(), 1e-9);
  RnnState xi = RnnState::Zero(2, 1);
  for (int k = 0; k < 20000; ++k) xi = StepRnnExplicit(qp, xi, 1.0, 0.01);
  // Linear convergence with rate ≈ 0.1/s over 200 s: far below 1e-6.
  EXPECT_NEAR(xi.omega[0], 0.5, 1e-6);
  EXPECT_NEAR(xi.omega[1], 0.5, 1e-6);
  EXPECT_NEAR(xi.lambda1[0], 1.5, 1e-6);
}

// One implicit step satisfies the backward-Euler relation ε(ξ⁺ − ξ)/Δt =
// (23)(ξ⁺).
TEST(RnnSolverTest, ImplicitStepIsBackwardEuler) {
  const VelocityQp qp = EqualityOnlyQp();
  const double eps = 0.005, dt = 0.001;
  const RnnState xi0 = RnnState::Zero(2, 1);
  const RnnResult r = StepRnnImplicit(qp, xi0, eps / dt, RnnOptions{});
  ASSERT_EQ(r.summary.status, SolveStatus::kConverged);
  const RnnState d = CalcRnnDerivative(qp, r.state, eps);
  EXPECT_LT((r.state.omega - xi0.omega - dt * d.omega).norm(), 1e-10);
  EXPECT_LT((r.state.lambda1 - xi0.lambda1 - dt * d.lambda1).norm(), 1e-10);
}

}  // namespace
}  // namespace mfstudy::control
