// Tests for control/jmpi_controller.h: the damped inverse against the exact
// pseudo-inverse, the null-space term, and boundedness at a singular E.
#include "control/jmpi_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace mfstudy::control {
namespace {

VelocityQp MakeQp(const Eigen::MatrixXd& E) {
  VelocityQp qp;
  qp.E = E;
  qp.b = Eigen::VectorXd::LinSpaced(E.rows(), 0.5, 1.5);
  qp.c = Eigen::VectorXd::LinSpaced(E.cols(), -1.0, 2.0);
  return qp;
}

TEST(JmpiTest, UndampedMatchesThePseudoInverseOnFullRank) {
  Eigen::MatrixXd E(2, 4);
  E << 0.3, 0.2, 0.1, 0.05, -0.1, 0.2, 0.25, 0.1;
  const VelocityQp qp = MakeQp(E);
  JmpiParams params;
  params.sigma_threshold = 1e-6;  // far below σ_min: no damping
  const JmpiResult r = CalcJmpiCommand(qp, params);
  EXPECT_EQ(r.damping, 0.0);
  const Eigen::MatrixXd pinv =
      E.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(4, 4) - pinv * E;
  const Eigen::VectorXd expected = pinv * qp.b - params.kappa * N * qp.c;
  // Two factorisations of a well-conditioned 2×4 (σ ≈ 0.2–0.4): round-off.
  EXPECT_LT((r.omega - expected).norm(), 1e-12);
  EXPECT_LT((E * r.omega - qp.b).norm(),
            1e-12);  // the null-space term leaves the task alone
}

TEST(JmpiTest, DampingKeepsTheCommandBoundedAtASingularity) {
  Eigen::MatrixXd E(2, 3);
  E << 0.2, 0.1, 0.05, 0.2, 0.1,
      0.05 + 1e-9;  // rows nearly parallel: σ_min ≈ 5e-10
  const VelocityQp qp = MakeQp(E);
  const JmpiResult r = CalcJmpiCommand(qp, JmpiParams{});
  EXPECT_GT(r.damping, 0.0);
  EXPECT_LT(r.sigma_min, 1e-8);
  // With λ² ≈ λ_max² = 1e-4 the gain of E⁺ is at most 1/(2λ) = 50.
  EXPECT_LT(r.omega.norm(), 50.0 * qp.b.norm() + qp.c.norm());
  EXPECT_TRUE(r.omega.allFinite());
}

}  // namespace
}  // namespace mfstudy::control
