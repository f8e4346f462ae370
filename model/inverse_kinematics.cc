#include "model/inverse_kinematics.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "model/kinematics.h"

namespace mfstudy::model {
namespace {

// r = [task components of p_WT(q) − p; z_T(q) − axis (if any)], with the
// analytic Jacobian: translational rows from (2), axis rows a_i × z_T.
class ToolPoseResidual final : public ceres::CostFunction {
 public:
  ToolPoseResidual(const RobotModel& model, const ToolPoseRequest& request)
      : model_(model), request_(request) {
    set_num_residuals(model.task_dim() + (request.axis_W ? 3 : 0));
    mutable_parameter_block_sizes()->push_back(model.num_dofs());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = model_.num_dofs(), m = model_.task_dim();
    const Eigen::Map<const Eigen::VectorXd> q(parameters[0], n);
    const ChainPose pose = CalcChainPose(model_, q);
    Eigen::Map<Eigen::VectorXd> r(residuals, num_residuals());
    r.head(m) = WorldToTask(
        model_, Eigen::Vector3d(pose.X_WT.translation() - request_.p_W));
    const Eigen::Vector3d z = pose.X_WT.linear().col(2);
    if (request_.axis_W) r.tail(3) = z - *request_.axis_W;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                               Eigen::RowMajor>>
          J(jacobians[0], num_residuals(), n);
      J.topRows(m) = CalcToolJacobian3(pose).topRows(m);
      if (request_.axis_W)
        for (int i = 0; i < n; ++i)
          J.block<3, 1>(m, i) = pose.axis_W[i].cross(z);
    }
    return true;
  }

 private:
  const RobotModel& model_;
  const ToolPoseRequest& request_;
};

}  // namespace

namespace {

// One local solve from `seed`.
InverseKinematicsSummary SolveFromSeed(const RobotModel& model,
                                       const ToolPoseRequest& request,
                                       const InverseKinematicsOptions& options,
                                       const Eigen::VectorXd& seed) {
  const int n = model.num_dofs();
  InverseKinematicsSummary out;
  out.q = seed;
  ceres::Problem problem;
  problem.AddResidualBlock(new ToolPoseResidual(model, request), nullptr,
                           out.q.data());
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(options.q_min[i]))
      problem.SetParameterLowerBound(out.q.data(), i, options.q_min[i]);
    if (std::isfinite(options.q_max[i]))
      problem.SetParameterUpperBound(out.q.data(), i, options.q_max[i]);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 0;
  solver.gradient_tolerance = 0;
  solver.parameter_tolerance = 1e-15;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);

  const ChainPose pose = CalcChainPose(model, out.q);
  out.position_error_m =
      WorldToTask(model, Eigen::Vector3d(pose.X_WT.translation() - request.p_W))
          .norm();
  if (request.axis_W) {
    const Eigen::Vector3d z = pose.X_WT.linear().col(2);
    out.axis_error_rad =
        std::atan2(z.cross(*request.axis_W).norm(), z.dot(*request.axis_W));
  }
  const bool solved = out.position_error_m <= options.position_tolerance_m &&
                      out.axis_error_rad <= options.axis_tolerance_rad;
  out.status = solved ? InverseKinematicsSummary::Status::kSolved
                      : InverseKinematicsSummary::Status::kUnreachable;
  out.message = (solved ? "solved" : "unreachable within the joint limits") +
                std::string(": position error ") +
                std::to_string(out.position_error_m) + " m, axis error " +
                std::to_string(out.axis_error_rad) + " rad after " +
                std::to_string(summary.iterations.size()) + " iterations";
  return out;
}

// The i-th point (from 1) of the radical-inverse sequence in base `base`.
double RadicalInverse(int i, int base) {
  double x = 0, f = 1.0 / base;
  for (; i > 0; i /= base, f /= base) x += f * (i % base);
  return x;
}

}  // namespace

std::vector<Eigen::VectorXd> CalcRestartSeeds(const Eigen::VectorXd& q_min,
                                              const Eigen::VectorXd& q_max,
                                              int count) {
  static const int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29,
                                31, 37, 41, 43, 47, 53, 59, 61, 67, 71};
  const int n = static_cast<int>(q_min.size());
  Eigen::VectorXd lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = std::max(q_min[i], -M_PI);
    hi[i] = std::min(q_max[i], M_PI);
    if (!(lo[i] <= hi[i])) lo[i] = hi[i] = std::clamp(0.0, q_min[i], q_max[i]);
  }
  std::vector<Eigen::VectorXd> seeds;
  if (count <= 0) return seeds;
  Eigen::VectorXd nudged(n);
  for (int i = 0; i < n; ++i)
    nudged[i] = std::clamp(0.5 * (lo[i] + hi[i]) + 0.3, lo[i], hi[i]);
  seeds.push_back(nudged);
  for (int k = 1; static_cast<int>(seeds.size()) < count; ++k) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i)
      q[i] = lo[i] + (hi[i] - lo[i]) *
                         RadicalInverse(k, kPrimes[i % std::size(kPrimes)]);
    seeds.push_back(q);
  }
  return seeds;
}

InverseKinematicsSummary SolveToolPose(
    const RobotModel& model, const ToolPoseRequest& request,
    const InverseKinematicsOptions& options) {
  const int n = model.num_dofs();
  if (options.seed.size() != n || options.q_min.size() != n ||
      options.q_max.size() != n)
    throw std::invalid_argument(
        "SolveToolPose: seed and limits must have n entries");
  for (int i = 0; i < n; ++i)
    if (!(options.seed[i] >= options.q_min[i] &&
          options.seed[i] <= options.q_max[i]))
      throw std::invalid_argument("SolveToolPose: the seed of joint " +
                                  std::to_string(i + 1) +
                                  " is outside its limits");
  InverseKinematicsSummary best =
      SolveFromSeed(model, request, options, options.seed);
  if (best.status == InverseKinematicsSummary::Status::kSolved) return best;
  const std::vector<Eigen::VectorXd> restarts =
      CalcRestartSeeds(options.q_min, options.q_max, options.max_restarts);
  for (size_t k = 0; k < restarts.size(); ++k) {
    InverseKinematicsSummary s =
        SolveFromSeed(model, request, options, restarts[k]);
    if (s.status == InverseKinematicsSummary::Status::kSolved) {
      s.message += " (from restart seed " + std::to_string(k + 1) + " of " +
                   std::to_string(restarts.size()) +
                   "; the seed given did not solve)";
      return s;
    }
    if (s.position_error_m + s.axis_error_rad <
        best.position_error_m + best.axis_error_rad)
      best = s;
  }
  best.message += " (best of the seed and " + std::to_string(restarts.size()) +
                  " restart seeds)";
  return best;
}

}  // namespace mfstudy::model
