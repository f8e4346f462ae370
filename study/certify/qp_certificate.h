#pragma once

#include <Eigen/Core>
#include <string>

#include "control/motion_force_qp.h"

namespace mfstudy::study {

/// The exact optimum of one tick's QP (20), from CGAL's exact quadratic
/// programming solver (arithmetic in CGAL::Gmpzf, so the doubles of the QP are
/// taken as exact rationals): a certificate for the RNN, not a controller.
struct ExactQpSolution {
  enum class Status { kNotSolved, kOptimal, kInfeasible, kUnbounded };
  Status status{Status::kNotSolved};
  /// Why there is no optimum (empty when kOptimal).
  std::string message{"SolveQpExactly was not called"};
  /// The optimum, rounded to double (valid if kOptimal).
  Eigen::VectorXd omega;
};

/// Solves the QP exactly. Infinite bounds are treated as absent; non-finite
/// data (or data whose products overflow) are kNotSolved, never handed to the
/// exact arithmetic.
ExactQpSolution SolveQpExactly(const control::VelocityQp& qp);

}  // namespace mfstudy::study
