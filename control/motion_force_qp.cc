#include "control/motion_force_qp.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mfstudy::control {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("MakeVelocityQp: " + what);
}

void CheckSizes(const TaskState& s, const TaskReference& r,
                const JointBounds& b) {
  const Eigen::Index n = s.q.size(), m = s.x.size();
  Require(n > 0 && m > 0, "empty task state");
  Require(s.J.rows() == m && s.J.cols() == n, "J must be m x n");
  Require(s.H.rows() == n && s.H.cols() == n, "H must be n x n");
  Require(s.F.size() == m && s.S_t.rows() == m && s.S_t.cols() == m,
          "F, S_t must be of size m");
  Require(r.x_d.size() == m && r.xdot_d.size() == m && r.F_d.size() == m &&
              r.Fdot_d.size() == m,
          "reference vectors must be of size m");
  for (const Eigen::VectorXd* v :
       {&b.q_min, &b.q_max, &b.dq_min, &b.dq_max, &b.tau_min, &b.tau_max})
    Require(v->size() == n, "joint bounds must be of size n");
}

Eigen::VectorXd Normal(const Eigen::MatrixXd& S_t) {
  return S_t.row(S_t.rows() - 1).transpose();
}

}  // namespace

Eigen::MatrixXd CalcForceSelector(const Eigen::MatrixXd& S_t) {
  const Eigen::VectorXd n = Normal(S_t);
  return n * n.transpose();
}

Eigen::MatrixXd CalcMotionSelector(const Eigen::MatrixXd& S_t) {
  return Eigen::MatrixXd::Identity(S_t.rows(), S_t.rows()) -
         CalcForceSelector(S_t);
}

Eigen::MatrixXd CalcForceMotionMatrix(const Eigen::MatrixXd& S_t, double k_f) {
  const Eigen::Index m = S_t.rows();
  Eigen::MatrixXd A(2 * m, m);
  A << k_f * CalcForceSelector(S_t), CalcMotionSelector(S_t);
  return A;
}

Eigen::VectorXd CalcTaskError(const TaskState& s, const TaskReference& r) {
  const Eigen::Index m = s.x.size();
  Eigen::VectorXd e(2 * m);
  e << s.F - r.F_d, CalcMotionSelector(s.S_t) * (s.x - r.x_d);
  return e;
}

Eigen::VectorXd CalcTaskReferenceRate(const TaskState& s,
                                      const TaskReference& r, double k_f,
                                      double k) {
  const Eigen::Index m = s.x.size();
  Eigen::VectorXd rdot_d = Eigen::VectorXd::Zero(2 * m);
  rdot_d.head(m) = r.Fdot_d;
  return rdot_d + CalcForceMotionMatrix(s.S_t, k_f) * r.xdot_d -
         k * CalcTaskError(s, r);
}

Eigen::VectorXd CalcObjectiveGradient(const TaskState& s,
                                      const TaskReference& r) {
  return s.H.transpose() * (s.J.transpose() * r.F_d);
}

void CalcVelocityBounds(const TaskState& s, const JointBounds& bounds,
                        double alpha, Eigen::VectorXd* w_min,
                        Eigen::VectorXd* w_max) {
  *w_min = (alpha * (bounds.q_min - s.q)).cwiseMax(bounds.dq_min);
  *w_max = (alpha * (bounds.q_max - s.q)).cwiseMin(bounds.dq_max);
}

void CalcTorqueRateConstraint(const TaskState& s, const TaskReference& r,
                              const JointBounds& bounds, double beta,
                              Eigen::MatrixXd* G, Eigen::VectorXd* h) {
  const Eigen::Index n = s.q.size();
  const Eigen::VectorXd tau = s.J.transpose() * s.F;
  const Eigen::VectorXd JtFdot = s.J.transpose() * r.Fdot_d;
  G->resize(2 * n, n);
  *G << -s.H, s.H;
  h->resize(2 * n);
  *h << JtFdot - beta * (bounds.tau_min - tau),
      beta * (bounds.tau_max - tau) - JtFdot;
}

void CalcOrientationRows(const TaskState& s, const TaskReference& r, double k_o,
                         Eigen::MatrixXd* rows, Eigen::VectorXd* rhs) {
  const Eigen::Vector3d z_d = r.z_d.normalized();
  const Eigen::Vector3d t1 = z_d.unitOrthogonal(), t2 = z_d.cross(t1);
  const Eigen::Vector3d rate = k_o * s.z_tool.cross(z_d);
  rows->resize(2, s.J_w.cols());
  rows->row(0) = t1.transpose() * s.J_w;
  rows->row(1) = t2.transpose() * s.J_w;
  rhs->resize(2);
  *rhs << t1.dot(rate), t2.dot(rate);
}

double CalcOrientationError(const TaskState& s, const TaskReference& r) {
  const Eigen::Vector3d z_d = r.z_d.normalized();
  return std::atan2(s.z_tool.cross(z_d).norm(), s.z_tool.dot(z_d));
}

namespace {

bool Invalid(std::string* error, const char* what) {
  if (error) *error = what;
  return false;
}

// Gains, damping and scales beyond 1e6 overflow the QP's rows (squared in
// EᵀE); no controller needs them.
bool IsPositiveFinite(double x) { return x > 0 && x <= 1e6; }

}  // namespace

bool Gains::IsValid(std::string* error) const {
  if (!IsPositiveFinite(k)) return Invalid(error, "k: must be > 0 and <= 1e6");
  if (!IsPositiveFinite(alpha))
    return Invalid(error, "alpha: must be > 0 and <= 1e6");
  if (!IsPositiveFinite(beta))
    return Invalid(error, "beta: must be > 0 and <= 1e6");
  if (!IsPositiveFinite(k_orientation))
    return Invalid(error, "k_orientation: must be > 0 and <= 1e6");
  return true;
}

bool JointBounds::IsValid(std::string* error) const {
  const struct {
    const Eigen::VectorXd& lo;
    const Eigen::VectorXd& hi;
    const char* lo_name;
    const char* hi_name;
  } pairs[] = {{q_min, q_max, "q_min", "q_max"},
               {dq_min, dq_max, "dq_min", "dq_max"},
               {tau_min, tau_max, "tau_min", "tau_max"}};
  for (const auto& p : pairs) {
    if (p.lo.size() != p.hi.size()) {
      if (error)
        *error = std::string(p.hi_name) + ": size differs from " + p.lo_name;
      return false;
    }
    for (Eigen::Index i = 0; i < p.lo.size(); ++i) {
      if (!(p.lo[i] < p.hi[i])) {
        if (error)
          *error = std::string(p.hi_name) + ": entry " + std::to_string(i) +
                   " must be > " + p.lo_name + "[" + std::to_string(i) +
                   "] (min must be < max)";
        return false;
      }
    }
  }
  return true;
}

std::string_view ToString(Formulation kind) {
  switch (kind) {
    case Formulation::kLiteral:
      return "literal";
    case Formulation::kConditioned:
      return "conditioned";
  }
  return "unknown";
}

bool QpFormulation::IsValid(std::string* error) const {
  if (!(rho >= 0) || !(rho <= 1e6))
    return Invalid(error, "rho: must be >= 0 and <= 1e6");
  if (!IsPositiveFinite(row_scale))
    return Invalid(error, "row_scale: must be > 0 and <= 1e6");
  return true;
}

VelocityQp MakeVelocityQp(const TaskState& s, const TaskReference& r,
                          const Gains& gains, const JointBounds& bounds,
                          double k_f, const QpFormulation& form) {
  CheckSizes(s, r, bounds);
  Require(k_f > 0, "k_f must be > 0");
  std::string invalid;
  Require(bounds.IsValid(&invalid), invalid);
  Require(gains.IsValid(&invalid), invalid);
  Require(form.IsValid(&invalid), invalid);
  VelocityQp qp;
  const Eigen::Index n = s.q.size(), m = s.x.size();
  qp.c = form.optimise ? CalcObjectiveGradient(s, r) : Eigen::VectorXd::Zero(n);
  qp.rho = form.rho;
  if (form.kind == Formulation::kLiteral) {
    qp.E = CalcForceMotionMatrix(s.S_t, k_f) * s.J;
    qp.b = CalcTaskReferenceRate(s, r, k_f, gains.k);
  } else {
    // Rows of S_t: tangents first, normal last (see the header).
    const Eigen::VectorXd nrm = Normal(s.S_t);
    qp.E = s.S_t * s.J;
    qp.b.resize(m);
    qp.b.head(m - 1) =
        s.S_t.topRows(m - 1) * (r.xdot_d - gains.k * (s.x - r.x_d));
    qp.b(m - 1) = nrm.dot(r.xdot_d) +
                  (nrm.dot(r.Fdot_d) - gains.k * nrm.dot(s.F - r.F_d)) / k_f;
    qp.E *= form.row_scale;
    qp.b *= form.row_scale;
  }
  if (s.J_w.size() > 0) {
    Require(s.J_w.rows() == 3 && s.J_w.cols() == n, "J_w must be 3 x n");
    Eigen::MatrixXd rows;
    Eigen::VectorXd rhs;
    CalcOrientationRows(s, r, gains.k_orientation, &rows, &rhs);
    const double scale =
        form.kind == Formulation::kLiteral ? 1.0 : form.row_scale;
    Eigen::MatrixXd E(qp.E.rows() + 2, n);
    E << qp.E, scale * rows;
    Eigen::VectorXd b(qp.b.size() + 2);
    b << qp.b, scale * rhs;
    qp.E = E;
    qp.b = b;
  }
  CalcVelocityBounds(s, bounds, gains.alpha, &qp.w_min, &qp.w_max);
  CalcTorqueRateConstraint(s, r, bounds, gains.beta, &qp.G, &qp.h);
  return qp;
}

}  // namespace mfstudy::control
