// CGAL's exact QP solver; CGAL types stay in this file.
#include "study/certify/qp_certificate.h"

#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <Eigen/QR>
#include <cmath>

namespace mfstudy::study {

ExactQpSolution SolveQpExactly(const control::VelocityQp& qp) {
  using ET = CGAL::Gmpzf;
  using Program = CGAL::Quadratic_program<double>;
  const int n = qp.num_dofs();
  Program program(CGAL::SMALLER, false, 0, false, 0);
  // The objective cᵀω + ½‖Eω − b‖² + ½ρ‖ω‖² = ½ωᵀQω + (c − Eᵀb)ᵀω + const, with
  // Q = ρI + EᵀE. CGAL minimises xᵀDx + c'ᵀx and takes the entries of 2D = Q.
  const Eigen::MatrixXd Q =
      qp.rho * Eigen::MatrixXd::Identity(n, n) + qp.E.transpose() * qp.E;
  const Eigen::VectorXd lin = qp.c - qp.E.transpose() * qp.b;
  // Exact arithmetic takes finite numbers only (GMP traps on inf and NaN);
  // infinite bounds and inequality limits are absent, not data.
  if (!Q.allFinite() || !lin.allFinite() || !qp.G.allFinite() ||
      qp.h.hasNaN() || qp.w_min.hasNaN() || qp.w_max.hasNaN() ||
      !qp.b.allFinite()) {
    ExactQpSolution out;
    out.message = "non-finite QP data: not solved";
    return out;
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) program.set_d(i, j, Q(i, j));
    program.set_c(i, lin[i]);
    if (std::isfinite(qp.w_min[i])) program.set_l(i, true, qp.w_min[i]);
    if (std::isfinite(qp.w_max[i])) program.set_u(i, true, qp.w_max[i]);
  }
  // Rounded redundant rows (the literal A J has m of them) are no longer
  // exactly dependent in exact arithmetic: hand CGAL an orthonormal basis of
  // the row space instead, after checking that b lies in it.
  Eigen::MatrixXd E_red;
  Eigen::VectorXd b_red;
  if (qp.num_equalities() > 0) {
    // E P = Q R with column pivoting: Q's first rank columns span range(E).
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(qp.E);
    qr.setThreshold(1e-12);
    const int rank = static_cast<int>(qr.rank());
    const Eigen::MatrixXd U =
        Eigen::MatrixXd(qr.householderQ()).leftCols(rank);
    const double off_range = (qp.b - U * (U.transpose() * qp.b)).norm();
    if (off_range > 1e-9 * (1.0 + qp.b.norm())) {
      ExactQpSolution out;
      out.status = ExactQpSolution::Status::kInfeasible;
      out.message = "b is outside the range of E: E w = b has no solution";
      return out;
    }
    E_red = U.transpose() * qp.E;
    b_red = U.transpose() * qp.b;
  }
  int row = 0;
  for (int r = 0; r < E_red.rows(); ++r, ++row) {
    for (int j = 0; j < n; ++j) program.set_a(j, row, E_red(r, j));
    program.set_b(row, b_red[r]);
    program.set_r(row, CGAL::EQUAL);
  }
  for (int r = 0; r < qp.G.rows(); ++r) {
    if (!std::isfinite(qp.h[r])) continue;
    for (int j = 0; j < n; ++j) program.set_a(j, row, qp.G(r, j));
    program.set_b(row, qp.h[r]);
    program.set_r(row, CGAL::SMALLER);
    ++row;
  }
  // Bland's rule: the default pricing can cycle on the degenerate vertices
  // that active joint limits produce.
  CGAL::Quadratic_program_options options;
  options.set_pricing_strategy(CGAL::QP_BLAND);
  const CGAL::Quadratic_program_solution<ET> solution =
      CGAL::solve_quadratic_program(program, ET(), options);
  ExactQpSolution out;
  if (solution.is_infeasible()) {
    out.status = ExactQpSolution::Status::kInfeasible;
    out.message = "no w satisfies the constraints";
    return out;
  }
  if (solution.is_unbounded()) {
    out.status = ExactQpSolution::Status::kUnbounded;
    out.message = "the objective is unbounded below";
    return out;
  }
  out.status = ExactQpSolution::Status::kOptimal;
  out.message.clear();
  out.omega.resize(n);
  int j = 0;
  for (auto it = solution.variable_values_begin();
       it != solution.variable_values_end(); ++it)
    out.omega[j++] = CGAL::to_double(*it);
  return out;
}

}  // namespace mfstudy::study
