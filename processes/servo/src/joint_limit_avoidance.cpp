// Own version, not vpServo's (ViSP 3.5): its getLargeP() blends into I - J^+J below ||e|| = 0.1 (fixed; metres here, so all of stage 2: zero for the square task) and its secondaryTaskJointLimitAvoidance() skips a joint when |qdot_i| >= |(P g)_i| (test_servo_visp.cpp shows both).
#include "vsgrasp/servo/joint_limit_avoidance.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <vector>

namespace vsgrasp::servo {

Eigen::MatrixXd large_projection_operator(const Eigen::MatrixXd& J, const Eigen::VectorXd& e) {
  const Eigen::Index n = J.cols();
  const Eigen::VectorXd Jte = J.transpose() * e;  // n
  const double d = Jte.squaredNorm();             // e^T J J^T e
  if (!(d > 1e-18)) return Eigen::MatrixXd::Identity(n, n);
  return Eigen::MatrixXd::Identity(n, n) - Jte * Jte.transpose() / d;
}

Eigen::MatrixXd blended_projection_operator(const Eigen::MatrixXd& J, const Eigen::VectorXd& e, double e0) {
  const Eigen::Index n = J.cols();
  const Eigen::MatrixXd Jp = J.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd Pe = Eigen::MatrixXd::Identity(n, n) - Jp * J;
  const double x = e.norm() / std::max(e0, 1e-12);
  const double s = 1.0 / (1.0 + std::exp(-12.0 * (x - 0.5)));
  return s * large_projection_operator(J, e) + (1.0 - s) * Pe;
}

void critical_bounds(const Eigen::VectorXd& qmin, const Eigen::VectorXd& qmax, const JointLimitAvoidanceOptions& o,
                     Eigen::VectorXd* lower, Eigen::VectorXd* upper) {
  const Eigen::VectorXd d = qmax - qmin;
  *lower = qmin + o.rho * (1.0 - o.rho1) * d;
  *upper = qmax - o.rho * (1.0 - o.rho1) * d;
}

double min_joint_limit_margin(const Eigen::VectorXd& q, const Eigen::VectorXd& qmin, const Eigen::VectorXd& qmax) {
  double m = INFINITY;
  for (Eigen::Index i = 0; i < q.size(); ++i) m = std::min({m, q[i] - qmin[i], qmax[i] - q[i]});
  return m;
}

Eigen::VectorXd rates_off_limits(const Eigen::MatrixXd& J, const Eigen::VectorXd& v, const Eigen::VectorXd& qdot,
                                 const Eigen::VectorXd& q, const Eigen::VectorXd& qmin, const Eigen::VectorXd& qmax,
                                 double margin, double gain) {
  const Eigen::Index n = q.size();
  // The bounds of each joint's rate: [down, up].
  Eigen::VectorXd down(n), up(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    up[i] = gain * std::max(0.0, qmax[i] - margin - q[i]);
    down[i] = -gain * std::max(0.0, q[i] - (qmin[i] + margin));
  }
  Eigen::VectorXd r = qdot;
  std::vector<bool> held(static_cast<std::size_t>(n), false);
  for (Eigen::Index pass = 0; pass < n; ++pass) {
    bool clamped = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (held[static_cast<std::size_t>(i)] || (r[i] <= up[i] && r[i] >= down[i])) continue;
      r[i] = std::clamp(r[i], down[i], up[i]);
      held[static_cast<std::size_t>(i)] = true;
      clamped = true;
    }
    if (!clamped) break;
    // The rest of the task on the free joints.
    std::vector<Eigen::Index> free;
    Eigen::VectorXd rest = v;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (held[static_cast<std::size_t>(i)])
        rest -= J.col(i) * r[i];
      else
        free.push_back(i);
    }
    if (free.empty()) break;
    Eigen::MatrixXd Jf(J.rows(), static_cast<Eigen::Index>(free.size()));
    for (std::size_t j = 0; j < free.size(); ++j) Jf.col(static_cast<Eigen::Index>(j)) = J.col(free[j]);
    const Eigen::VectorXd rf = Jf.completeOrthogonalDecomposition().solve(rest);
    for (std::size_t j = 0; j < free.size(); ++j) r[free[j]] = rf[static_cast<Eigen::Index>(j)];
  }
  // A last pass: a free joint that the re-solve pushed past its bound is clamped too.
  for (Eigen::Index i = 0; i < n; ++i) r[i] = std::clamp(r[i], down[i], up[i]);
  return r;
}

namespace {
// 0 at x = 0, 1 at x = 1, smooth (C1) in between.
double smooth_step(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
}  // namespace

JointLimitAvoidanceResult joint_limit_avoidance(const Eigen::MatrixXd& J, const Eigen::VectorXd& e,
                                                const Eigen::VectorXd& q, const Eigen::VectorXd& q1,
                                                const Eigen::VectorXd& qmin, const Eigen::VectorXd& qmax,
                                                const JointLimitAvoidanceOptions& o) {
  const Eigen::Index n = q.size();
  JointLimitAvoidanceResult r;
  r.q2 = Eigen::VectorXd::Zero(n);
  r.P = blended_projection_operator(J, e, o.e0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d = qmax[i] - qmin[i];
    if (!(d > 0)) continue;
    const double zone = o.rho * d;                  // activation zone width
    const double crit = o.rho * (1.0 - o.rho1) * d; // distance of the critical bound to the limit
    double depth = -1;  // 0 at the start of the zone, 1 at the critical bound
    bool towards = false;
    if (q[i] < qmin[i] + zone) {
      depth = (qmin[i] + zone - q[i]) / (zone - crit);
      towards = q1[i] < 0;
    } else if (q[i] > qmax[i] - zone) {
      depth = (q[i] - (qmax[i] - zone)) / (zone - crit);
      towards = q1[i] > 0;
    }
    if (depth < 0 || !towards) continue;
    // Beyond the critical bound the reversal keeps growing with the depth.
    const double f = depth <= 1 ? (1.0 + o.lambda_tune) * smooth_step(depth) : (1.0 + o.lambda_tune) * depth;
    const double pii = r.P(i, i);
    if (std::abs(pii) < o.min_projection) {
      r.not_correctable.push_back(static_cast<int>(i));
      continue;
    }
    const double c = -f * q1[i] / pii;
    r.q2 += c * r.P.col(i);
    r.active.push_back(static_cast<int>(i));
  }
  return r;
}

}  // namespace vsgrasp::servo
