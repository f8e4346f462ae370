// Tests for control/motion_force_qp.h: the QP's pieces against their
// definitions, and the conditioned rows against the literal ones.
#include "control/motion_force_qp.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>

namespace mfstudy::control {
namespace {

// A planar 3R arm with unit links, closed form, as an independent model.
Eigen::Vector2d Tip(const Eigen::Vector3d& q) {
  const double a = q[0], b = a + q[1], c = b + q[2];
  return {std::cos(a) + std::cos(b) + std::cos(c),
          std::sin(a) + std::sin(b) + std::sin(c)};
}
Eigen::MatrixXd Jac(const Eigen::Vector3d& q) {
  Eigen::MatrixXd J(2, 3);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d p = q, m = q;
    p[i] += h;
    m[i] -= h;
    J.col(i) = (Tip(p) - Tip(m)) / (2 * h);
  }
  return J;
}

TaskState MakeState(const Eigen::Vector3d& q, const Eigen::Vector2d& F) {
  TaskState s;
  s.q = q;
  s.x = Tip(q);
  s.J = Jac(q);
  s.H = Eigen::MatrixXd::Zero(3, 3);
  s.F = F;
  s.S_t.resize(2, 2);
  s.S_t << 1, 0, 0, 1;  // plane y = 0, tangent x, normal y
  return s;
}

TaskReference MakeRef() {
  return {Eigen::Vector2d(1.5, 0.0), Eigen::Vector2d(0.1, 0.0),
          Eigen::Vector2d(0, -10), Eigen::Vector2d(0, -1)};
}

JointBounds MakeBounds() {
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(3);
  return {-2 * one, 2 * one, -2 * one, 2 * one, -10 * one, 10 * one};
}

TEST(MotionForceQpTest, SelectorsSplitForceAndMotion) {
  Eigen::MatrixXd S(2, 2);
  const double a = 0.3;
  S << std::cos(a), std::sin(a), -std::sin(a), std::cos(a);
  const Eigen::MatrixXd P = CalcForceSelector(S), Pbar = CalcMotionSelector(S);
  EXPECT_LT((P + Pbar - Eigen::Matrix2d::Identity()).norm(), 1e-15);
  EXPECT_LT((P * P - P).norm(), 1e-15);
  EXPECT_LT((P * Pbar).norm(), 1e-15);
  const Eigen::MatrixXd A = CalcForceMotionMatrix(S, 1000.0);
  EXPECT_EQ(A.rows(), 4);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  EXPECT_EQ(lu.rank(), 2);  // (7): A is 2m x m of rank m
}

TEST(MotionForceQpTest, TaskErrorUsesMeasuredForce) {
  const TaskState s =
      MakeState(Eigen::Vector3d(0.4, -0.5, -0.6), Eigen::Vector2d(0.0, -7.0));
  const TaskReference r = MakeRef();
  const Eigen::VectorXd e = CalcTaskError(s, r);
  EXPECT_DOUBLE_EQ(e[0], 0.0);
  EXPECT_DOUBLE_EQ(e[1], 3.0);           // F − F_d = −7 − (−10)
  EXPECT_DOUBLE_EQ(e[2], s.x[0] - 1.5);  // tangential position error
  EXPECT_DOUBLE_EQ(e[3], 0.0);  // the normal position is left to the force
  const Eigen::VectorXd rr = CalcTaskReferenceRate(s, r, 1000.0, 8.0);
  EXPECT_DOUBLE_EQ(rr[1], -1.0 - 8.0 * 3.0);  // Ḟ_d − k(F − F_d); ẋ_d has no y
  EXPECT_DOUBLE_EQ(rr[2], 0.1 - 8.0 * (s.x[0] - 1.5));
}

TEST(MotionForceQpTest, ConditionedRowsHaveTheLiteralSolutionSet) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const TaskState s = MakeState(Eigen::Vector3d(u(rng), u(rng), u(rng)),
                                  Eigen::Vector2d(0.0, -5.0 + u(rng)));
    const TaskReference r = MakeRef();
    const QpFormulation lit = QpFormulation::Literal();
    QpFormulation con;  // conditioned, with its default row scale
    con.rho = 0.0;
    const VelocityQp a =
        MakeVelocityQp(s, r, Gains{}, MakeBounds(), 1000.0, lit);
    const VelocityQp b =
        MakeVelocityQp(s, r, Gains{}, MakeBounds(), 1000.0, con);
    // A solution of the conditioned rows solves the literal ones, and the
    // conditioned null space is the literal one.
    Eigen::FullPivLU<Eigen::MatrixXd> la(a.E), lb(b.E);
    const Eigen::VectorXd w = lb.solve(b.b);  // one solution (rows independent)
    EXPECT_LT((b.E * w - b.b).norm(), 1e-12 * (1 + b.b.norm()));
    EXPECT_LT((a.E * w - a.b).norm(), 1e-9 * (1 + a.b.norm()));
    EXPECT_EQ(la.rank(), lb.rank());
    EXPECT_LT((a.E * lb.kernel()).norm(), 1e-9 * a.E.norm());
  }
}

TEST(MotionForceQpTest, EscapeVelocityBoundsFollowEq17) {
  TaskState s =
      MakeState(Eigen::Vector3d(1.95, 0.0, -1.99), Eigen::Vector2d::Zero());
  Eigen::VectorXd lo, hi;
  CalcVelocityBounds(s, MakeBounds(), 10.0, &lo, &hi);
  EXPECT_DOUBLE_EQ(hi[0], 10.0 * (2.0 - 1.95));  // the escape bound binds
  EXPECT_DOUBLE_EQ(lo[0], -2.0);                 // the speed limit binds
  EXPECT_DOUBLE_EQ(lo[2], 10.0 * (-2.0 + 1.99));
  EXPECT_DOUBLE_EQ(hi[1], 2.0);
}

TEST(MotionForceQpTest, TorqueRateRowsFollowEq18) {
  TaskState s =
      MakeState(Eigen::Vector3d(0.4, -0.5, -0.6), Eigen::Vector2d(0.0, -7.0));
  s.H = Eigen::MatrixXd::Random(3, 3);
  const TaskReference r = MakeRef();
  Eigen::MatrixXd G;
  Eigen::VectorXd h;
  CalcTorqueRateConstraint(s, r, MakeBounds(), 10.0, &G, &h);
  const Eigen::VectorXd w = Eigen::VectorXd::Random(3);
  const Eigen::VectorXd tau = s.J.transpose() * s.F;
  const Eigen::VectorXd JtFdot = s.J.transpose() * r.Fdot_d;
  Eigen::VectorXd g(6);  // g(ω) exactly as printed in (18)
  g << 10.0 * (-10.0 * Eigen::VectorXd::Ones(3) - tau) - JtFdot - s.H * w,
      s.H * w - 10.0 * (10.0 * Eigen::VectorXd::Ones(3) - tau) + JtFdot;
  EXPECT_LT((G * w - h - g).norm(), 1e-12);
}

TEST(MotionForceQpTest, ObjectiveGradientIsTheGradientOfG2) {
  // c = Hᵀ Jᵀ F_d must equal ∂G₂/∂θ with G₂ = ½‖Jᵀ F_d‖², H from its
  // definition.
  const Eigen::Vector3d q(0.4, -0.5, -0.6);
  const Eigen::Vector2d Fd(0.0, -10.0);
  TaskState s = MakeState(q, Eigen::Vector2d::Zero());
  const double h = 1e-4;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d p = q, m = q;
    p[i] += h;
    m[i] -= h;
    s.H.col(i) = (Jac(p).transpose() * Fd - Jac(m).transpose() * Fd) / (2 * h);
  }
  TaskReference r = MakeRef();
  const Eigen::VectorXd c = CalcObjectiveGradient(s, r);
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d p = q, m = q;
    p[i] += h;
    m[i] -= h;
    const double g2p = 0.5 * (Jac(p).transpose() * Fd).squaredNorm();
    const double g2m = 0.5 * (Jac(m).transpose() * Fd).squaredNorm();
    // Nested differences (J itself by differences): error ≈ h² ≈ 1e-8 relative.
    EXPECT_NEAR(c[i], (g2p - g2m) / (2 * h), 1e-6 * (1 + std::abs(c[i])));
  }
}

// Every term of the assembled QP against its formula, with gains, damping and
// row scale all distinct, so that a term taken from the wrong place shows
// (tests/control/qp_assembly_mutation_test.sh checks that each would).
TEST(MotionForceQpTest, AssembledQpUsesEveryTerm) {
  TaskState s =
      MakeState(Eigen::Vector3d(1.9, -0.5, -1.95), Eigen::Vector2d(0.0, -7.0));
  s.H = Eigen::MatrixXd::Random(3, 3);
  s.J_w = Eigen::MatrixXd::Random(3, 3);
  s.z_tool = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  TaskReference r = MakeRef();
  r.z_d = Eigen::Vector3d::UnitZ();
  Gains gains;
  gains.k = 3.0;
  gains.alpha = 5.0;
  gains.beta = 7.0;
  gains.k_orientation = 11.0;
  QpFormulation form;
  form.rho = 0.07;
  form.row_scale = 2.0;
  const JointBounds b = MakeBounds();
  const VelocityQp qp = MakeVelocityQp(s, r, gains, b, 1000.0, form);
  EXPECT_EQ(qp.rho, 0.07);
  EXPECT_LT((qp.c - s.H.transpose() * s.J.transpose() * r.F_d).norm(), 1e-12);
  const Eigen::VectorXd lo = (5.0 * (b.q_min - s.q)).cwiseMax(b.dq_min),
                        hi = (5.0 * (b.q_max - s.q)).cwiseMin(b.dq_max);
  EXPECT_LT((qp.w_min - lo).norm(), 1e-15);
  EXPECT_LT((qp.w_max - hi).norm(), 1e-15);
  const Eigen::VectorXd w = Eigen::VectorXd::Random(3);
  const Eigen::VectorXd tau = s.J.transpose() * s.F;
  const Eigen::VectorXd JtFdot = s.J.transpose() * r.Fdot_d;
  Eigen::VectorXd g(6);  // (18) with β = 7
  g << 7.0 * (b.tau_min - tau) - JtFdot - s.H * w,
      s.H * w - 7.0 * (b.tau_max - tau) + JtFdot;
  EXPECT_LT((qp.G * w - qp.h - g).norm(), 1e-12);
  // The orientation rows come last, scaled like the task rows.
  Eigen::MatrixXd rows;
  Eigen::VectorXd rhs;
  CalcOrientationRows(s, r, 11.0, &rows, &rhs);
  ASSERT_EQ(qp.E.rows(), 4);
  EXPECT_LT((qp.E.bottomRows(2) - 2.0 * rows).norm(), 1e-15);
  EXPECT_LT((qp.b.tail(2) - 2.0 * rhs).norm(), 1e-15);
  form.optimise = false;
  EXPECT_EQ(MakeVelocityQp(s, r, gains, b, 1000.0, form).c.norm(), 0.0);
}

TEST(MotionForceQpTest, RejectsSizeMismatch) {
  TaskState s = MakeState(Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero());
  s.H = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_THROW(MakeVelocityQp(s, MakeRef(), Gains{}, MakeBounds(), 1000.0,
                              QpFormulation{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mfstudy::control
