#pragma once

#include <Eigen/Core>
#include <string>

#include "control/motion_force_qp.h"

namespace mfstudy::study {

/// The exact optimum of one tick's QP (20), from CGAL's exact quadratic
/// programming solver (arithmetic in CGAL::Gmpzf, so the doubles of the QP are
/// taken as exact rationals): a certificate for the RNN, not a controller.
struct ExactQpSolution {
  enum class Status { kOptimal, kInfeasible, kUnbounded };
  Status status{Status::kInfeasible};
  Eigen::VectorXd
      omega;           ///< the optimum, rounded to double (valid if kOptimal)
  double objective{};  ///< cᵀω + ½‖Eω − b‖² + ½ρ‖ω‖² at the optimum
};

/// Solves the QP exactly. Infinite bounds are treated as absent.
ExactQpSolution SolveQpExactly(const control::VelocityQp& qp);

/// The QP objective cᵀω + ½‖Eω − b‖² + ½ρ‖ω‖² in double precision.
double CalcQpObjective(const control::VelocityQp& qp,
                       const Eigen::VectorXd& omega);

}  // namespace mfstudy::study
