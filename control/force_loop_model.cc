#include "control/force_loop_model.h"

#include <cmath>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

namespace mfstudy::control {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// The joint coordinate's map over one tick with the command held:
// s_{k+1} = phi s_k + gamma u_k, y = s[0].
struct TickMap {
  Eigen::MatrixXd phi;
  Eigen::VectorXd gamma;
};

// Ideal joints: y grows by u Δt.
TickMap CalcIdealTickMap(double tick_s) {
  return {Eigen::MatrixXd::Constant(1, 1, 1.0),
          Eigen::VectorXd::Constant(1, tick_s)};
}

// The sampled PI velocity loop on s = [y, ẏ, I]: each update integrates the
// speed error into I (rad/s² per the servo's discrete integral), commands
// the acceleration K_p (b u − ẏ) + I and holds it for h, while the contact
// spring pulls back at ω_c² y; the hold is exact (a matrix exponential).
TickMap CalcPiServoTickMap(const ServoLoopOptions& o, double tick_s) {
  const double h = 1.0 / o.rate_hz;
  const double k_p = kTwoPi * o.bandwidth_hz;
  const double c = k_p * h / o.integral_time_s;
  const double w2 =
      o.contact_frequency_rad_per_s * o.contact_frequency_rad_per_s;
  Eigen::Matrix3d hold_generator = Eigen::Matrix3d::Zero();
  hold_generator << 0, 1, 0, -w2, 0, 1, 0, 0, 0;
  const Eigen::Matrix3d hold = (hold_generator * h).exp();
  const Eigen::Matrix2d e = hold.topLeftCorner<2, 2>();
  const Eigen::Vector2d f = hold.topRightCorner<2, 1>();
  // The update's acceleration a = a_s·s + a_u u.
  const Eigen::RowVector3d a_s(0, -(k_p + c), 1);
  const double a_u = k_p * o.setpoint_weight + c;
  Eigen::Matrix3d p = Eigen::Matrix3d::Zero();
  p.topLeftCorner<2, 2>() = e;
  p.topRows<2>() += f * a_s;
  p.row(2) << 0, -c, 1;
  Eigen::Vector3d q;
  q << f * a_u, c;
  const int updates = static_cast<int>(std::lround(tick_s * o.rate_hz));
  TickMap map{Eigen::MatrixXd::Identity(3, 3), Eigen::VectorXd::Zero(3)};
  for (int i = 0; i < updates; ++i) {
    map.gamma = p * map.gamma + q;
    map.phi = p * map.phi;
  }
  return map;
}

}  // namespace

bool ForceLoopOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* rule) {
    if (why) *why = rule;
    return false;
  };
  if (!(gain_k_per_s > 0)) return fail("gain_k_per_s: must be > 0");
  if (!(tick_s > 0)) return fail("tick_s: must be > 0");
  if (delay_ticks < 0 || delay_ticks > 1000)
    return fail("delay_ticks: must be in [0, 1000]");
  if (!(filter_cutoff_hz >= 0)) return fail("filter_cutoff_hz: must be >= 0");
  if (servo) {
    const ServoLoopOptions& s = servo_loop;
    if (!(s.rate_hz > 0 && std::lround(tick_s * s.rate_hz) >= 1))
      return fail("servo_loop.rate_hz: at least one update per tick");
    if (!(s.bandwidth_hz > 0)) return fail("servo_loop.bandwidth_hz: > 0");
    if (!(s.integral_time_s > 0))
      return fail("servo_loop.integral_time_s: > 0");
    if (!(s.setpoint_weight >= 0 && s.setpoint_weight <= 1))
      return fail("servo_loop.setpoint_weight: in [0, 1]");
    if (!(s.contact_frequency_rad_per_s >= 0))
      return fail("servo_loop.contact_frequency_rad_per_s: >= 0");
  }
  return true;
}

Eigen::MatrixXd CalcForceLoopMatrix(const ForceLoopOptions& o, double ratio) {
  const TickMap joint = o.servo ? CalcPiServoTickMap(o.servo_loop, o.tick_s)
                                : CalcIdealTickMap(o.tick_s);
  const int ns = static_cast<int>(joint.phi.rows());
  const int d = o.delay_ticks;
  // State: [s, the filter's last output, the d filtered readings waiting].
  const int filter_col = ns, queue_col = ns + 1;
  const int n = ns + 1 + d;
  const double g = o.filter_cutoff_hz > 0
                       ? -std::expm1(-kTwoPi * o.filter_cutoff_hz * o.tick_s)
                       : 1.0;
  // This tick's filtered reading: (1 − g) last + g y.
  Eigen::RowVectorXd filtered = Eigen::RowVectorXd::Zero(n);
  filtered[0] = g;
  filtered[filter_col] = 1.0 - g;
  // What the controller reads: this tick's reading, or the one d ticks old.
  Eigen::RowVectorXd read = Eigen::RowVectorXd::Zero(n);
  if (d == 0)
    read = filtered;
  else
    read[queue_col + d - 1] = 1.0;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a.topLeftCorner(ns, ns) = joint.phi;
  a.topRows(ns) -= o.gain_k_per_s * ratio * joint.gamma * read;
  a.row(filter_col) = filtered;
  if (d > 0) a.row(queue_col) = filtered;
  for (int i = 1; i < d; ++i) a(queue_col + i, queue_col + i - 1) = 1.0;
  return a;
}

double CalcRootRadius(const ForceLoopOptions& options, double ratio) {
  const Eigen::MatrixXd a = CalcForceLoopMatrix(options, ratio);
  return Eigen::EigenSolver<Eigen::MatrixXd>(a, false)
      .eigenvalues()
      .cwiseAbs()
      .maxCoeff();
}

double CalcCriticalRatio(const ForceLoopOptions& options) {
  const double kLowest = 1e-6, kHighest = 1e9, kStep = 1.25;
  double stable = kLowest;
  for (double r = kLowest; r <= kHighest; r *= kStep) {
    if (CalcRootRadius(options, r) > 1.0) {
      double unstable = r;
      while (unstable - stable > 1e-9 * unstable) {
        const double mid = std::sqrt(stable * unstable);
        (CalcRootRadius(options, mid) > 1.0 ? unstable : stable) = mid;
      }
      return unstable;
    }
    stable = r;
  }
  return std::numeric_limits<double>::infinity();
}

double CalcIdealCriticalGain(int delay_ticks) {
  return 2.0 * std::sin(M_PI / (2.0 * (2.0 * delay_ticks + 1.0)));
}

}  // namespace mfstudy::control
