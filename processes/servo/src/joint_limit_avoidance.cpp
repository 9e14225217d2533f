// Own version, not vpServo's (ViSP 3.5): its getLargeP() blends into I - J^+J below ||e|| = 0.1 (fixed; metres here, so all of stage 2: zero for the square task) and its secondaryTaskJointLimitAvoidance() skips a joint when |qdot_i| >= |(P g)_i| (test_servo_visp.cpp shows both).
#include "vsgrasp/servo/joint_limit_avoidance.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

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
