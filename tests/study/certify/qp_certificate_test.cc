// Tests for study/certify/qp_certificate.h, and the converged RNN against CGAL's exact
// QP solver on hand-solvable and on seeded random instances of (20).
#include "study/certify/qp_certificate.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "control/primal_dual_certificate.h"
#include "control/rnn_solver.h"
#include "model/kinematics.h"
#include "study/run/task_state.h"
#include "tests/control/hand_solved_qps.h"

namespace mfstudy::study {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The study's default certify_tolerance_rad_per_s.
constexpr double kMaxMove = 1e-7;

// ω* = (0.5, 0.5) with ω₂ ≤ 0.5 active (tests/control/hand_solved_qps.h).
using testing::OneBoundActiveQp;

TEST(QpCertificateTest, HandSolvableInstance) {
  control::VelocityQp qp = OneBoundActiveQp();
  const ExactQpSolution s = SolveQpExactly(qp);
  ASSERT_EQ(s.status, ExactQpSolution::Status::kOptimal);
  EXPECT_DOUBLE_EQ(s.omega[0], 0.5);  // exact arithmetic, rounded once
  EXPECT_DOUBLE_EQ(s.omega[1], 0.5);
  qp.b[0] = 10.0;
  qp.w_min = Eigen::Vector2d(-1, -1);
  qp.w_max = Eigen::Vector2d(1, 1);
  EXPECT_EQ(SolveQpExactly(qp).status, ExactQpSolution::Status::kInfeasible);
}

// Non-finite data, or finite data whose products overflow, are not solved:
// exact arithmetic traps on them.
TEST(QpCertificateTest, NonFiniteDataIsNotSolved) {
  const control::VelocityQp qp = OneBoundActiveQp();
  for (int variant = 0; variant < 3; ++variant) {
    control::VelocityQp bad = qp;
    if (variant == 0) bad.c[0] = std::nan("");
    if (variant == 1) bad.b[0] = kInf;
    if (variant == 2) bad.E *= 1e200;  // EᵀE overflows
    const ExactQpSolution s = SolveQpExactly(bad);
    EXPECT_EQ(s.status, ExactQpSolution::Status::kNotSolved) << variant;
    EXPECT_NE(s.message.find("non-finite"), std::string::npos) << s.message;
  }
}

struct RobotCase {
  const char* urdf;
  model::TaskSpace task;
  control::Formulation kind;
  double gap_bound;
  int max_unflagged;
  double certificate_bound;
};

class RandomQpTest : public ::testing::TestWithParam<RobotCase> {};

// ≥ 1000 seeded instances per robot: θ inside the limits, random F_d along a
// random normal, x_d within 2 cm of the tool, measured F within ±50 % of F_d.
TEST_P(RandomQpTest, ConvergedRnnMatchesExactSolver) {
  const RobotCase rc = GetParam();
  const model::RobotModel robot = model::RobotModel::LoadUrdf(
      std::string(MFSTUDY_SOURCE_DIR) + "/data/robots/" + rc.urdf, "tool",
      rc.task);
  const int n = robot.num_dofs(), m = robot.task_dim();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  control::JointBounds bounds;
  bounds.q_min = Eigen::VectorXd::Constant(n, -2.0);
  bounds.q_max = Eigen::VectorXd::Constant(n, 2.0);
  bounds.dq_min = Eigen::VectorXd::Constant(n, -2.0);
  bounds.dq_max = Eigen::VectorXd::Constant(n, 2.0);
  bounds.tau_min = Eigen::VectorXd::Constant(n, -10.0);
  bounds.tau_max = Eigen::VectorXd::Constant(n, 10.0);
  control::QpFormulation form;  // the study's default rows, damping, scale
  form.kind = rc.kind;
  form.rho = 0.05;
  int optimal = 0, infeasible = 0, unflagged = 0;
  double gap_max = 0.0, bound_max = 0.0, used_max = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = 1.95 * u(rng);
    const model::ChainPose pose = model::CalcChainPose(robot, q);
    Eigen::VectorXd nrm(m);
    for (int k = 0; k < m; ++k) nrm[k] = u(rng);
    nrm.normalize();
    Eigen::MatrixXd S(m, m);
    if (m == 2) {
      S << nrm[1], -nrm[0], nrm[0], nrm[1];
    } else {
      Eigen::Vector3d t = Eigen::Vector3d(nrm).unitOrthogonal();
      S.row(0) = t.transpose();
      S.row(1) = Eigen::Vector3d(nrm).cross(t).transpose();
      S.row(2) = nrm.transpose();
    }
    control::TaskReference r;
    r.F_d = -(1.0 + 19.0 * u01(rng)) * nrm;
    r.Fdot_d = Eigen::VectorXd::Zero(m);
    const Eigen::VectorXd x =
        model::WorldToTask(robot, pose.X_WT.translation());
    r.x_d = x + 0.02 * Eigen::VectorXd::NullaryExpr(m, [&] { return u(rng); });
    r.xdot_d = Eigen::VectorXd::Zero(m);
    const Eigen::VectorXd F = (0.5 + u01(rng)) * r.F_d;
    const control::TaskState s =
        MakeTaskState(robot, q, pose, r.F_d, F, S, false);
    const control::VelocityQp qp =
        control::MakeVelocityQp(s, r, control::Gains{}, bounds, 1000.0, form);
    const ExactQpSolution exact = SolveQpExactly(qp);
    const control::RnnResult rnn = control::SolveRnnEquilibrium(
        qp, control::RnnState::Zero(n, qp.num_equalities()),
        control::RnnOptions{});
    if (exact.status == ExactQpSolution::Status::kOptimal) {
      ++optimal;
      EXPECT_EQ(rnn.summary.status, control::SolveStatus::kConverged)
          << "trial " << trial;
      gap_max = std::max(
          gap_max, (rnn.state.omega - exact.omega).lpNorm<Eigen::Infinity>());
      // The primal-dual certificate of the network's state must certify the
      // converged state, and its bound must hold against the exact optimum
      // of the QP it names (the bounds moved onto the command), for the state
      // and for commands moved off it with the state's duals.
      const control::PrimalDualCertificate cert =
          control::CalcPrimalDualCertificate(qp, rnn.state.omega,
                                             rnn.state.lambda1,
                                             rnn.state.lambda2, kMaxMove);
      EXPECT_LE(cert.constraint_move, kMaxMove) << trial;
      bound_max = std::max(bound_max, cert.distance_bound);
      std::mt19937 probe_rng(trial);  // the instances' draws stay as they were
      for (int probe = 0; probe <= n; ++probe) {
        Eigen::VectorXd w = rnn.state.omega;
        if (probe > 0) w[probe - 1] += 1e-4 * u(probe_rng);
        w = w.cwiseMax(qp.w_min).cwiseMin(qp.w_max);
        control::VelocityQp moved;
        const control::PrimalDualCertificate c =
            control::CalcPrimalDualCertificate(qp, w, rnn.state.lambda1,
                                               rnn.state.lambda2, kMaxMove,
                                               &moved);
        const ExactQpSolution at_moved = SolveQpExactly(moved);
        ASSERT_EQ(at_moved.status, ExactQpSolution::Status::kOptimal)
            << trial << " probe " << probe << ": " << at_moved.message;
        const double distance = (w - at_moved.omega).norm();
        used_max = std::max(used_max, distance / c.distance_bound);
        EXPECT_LE(distance, c.distance_bound) << trial << " probe " << probe;
      }
    } else {
      ASSERT_EQ(exact.status, ExactQpSolution::Status::kInfeasible)
          << exact.message;
      ++infeasible;
      // Never a false claim of an optimum; infeasible where it can tell.
      EXPECT_NE(rnn.summary.status, control::SolveStatus::kConverged)
          << "trial " << trial;
      unflagged += rnn.summary.status != control::SolveStatus::kInfeasible;
    }
  }
  RecordProperty("optimal", optimal);
  RecordProperty("infeasible", infeasible);
  char gap_text[32];
  std::snprintf(gap_text, sizeof gap_text, "%.3g", gap_max);
  RecordProperty("gap_max", gap_text);
  RecordProperty("unflagged", unflagged);
  std::snprintf(gap_text, sizeof gap_text, "%.3g", bound_max);
  RecordProperty("certificate_bound_max", gap_text);
  std::snprintf(gap_text, sizeof gap_text, "%.3g", used_max);
  RecordProperty("distance_over_bound_max", gap_text);
  // Some instances are infeasible (x_d too far for the escape-velocity bounds
  // near a limit). Most must be optimal.
  EXPECT_GT(optimal, 800);
  // The KKT tolerance 1e-10 and the Hessian's smallest eigenvalue ρ = 0.05 on
  // the free set bound the distance to the optimum by about 1e-10/ρ = 2e-9;
  // measured (gtest --gtest_output=xml records gap_max): 2.0e-9 for the
  // conditioned rows, 7.0e-9 for the literal ones, whose force rows scaled by
  // k_f make the residual a weaker bound. Each case's bound is 10x its
  // measured gap.
  EXPECT_LT(gap_max, rc.gap_bound);
  // The certificate's bound on the distance, measured: 2.3e-9 (planar) and
  // 2.0e-9 (iiwa) with the conditioned rows, about the exact gap; 8.9e-7 with
  // the literal ones, whose k_f-scaled rows and duals make the rounding
  // allowance large. Each limit is about 10x its measured bound.
  EXPECT_LT(bound_max, rc.certificate_bound);
  // Infeasible instances the RNN reports as max_iterations instead, its
  // relaxation not converging: 1 of the iiwa's 122 (trial 814), none else.
  EXPECT_LE(unflagged, rc.max_unflagged);
}

INSTANTIATE_TEST_SUITE_P(
    Robots, RandomQpTest,
    ::testing::Values(RobotCase{"planar4.urdf", model::TaskSpace::kXY,
                                control::Formulation::kConditioned, 2e-8, 0,
                                3e-8},
                      RobotCase{"iiwa7.urdf", model::TaskSpace::kXYZ,
                                control::Formulation::kConditioned, 2e-8, 1,
                                3e-8},
                      RobotCase{"planar4.urdf", model::TaskSpace::kXY,
                                control::Formulation::kLiteral, 7e-8, 0,
                                1e-5}),
    [](const auto& test_info) {
      return std::string(test_info.param.task == model::TaskSpace::kXY
                             ? "planar4"
                             : "iiwa7") +
             (test_info.param.kind == control::Formulation::kLiteral
                  ? "_literal"
                  : "_conditioned");
    });

}  // namespace
}  // namespace mfstudy::study
