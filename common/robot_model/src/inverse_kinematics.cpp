#include "vsgrasp/robot_model/inverse_kinematics.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace vsgrasp {

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& current, const Eigen::Isometry3d& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

IkResult solve_ik(const KinematicChain& chain, const Eigen::Isometry3d& target, const Eigen::VectorXd& q0,
                  const IkOptions& o) {
  IkResult r;
  r.q = q0;
  const Eigen::VectorXd lo = chain.lower(), hi = chain.upper();
  const Eigen::Index n = static_cast<Eigen::Index>(chain.dof());
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::isfinite(lo[i])) r.q[i] = std::clamp(r.q[i], lo[i], hi[i]);
  const Eigen::Matrix<double, 6, 6> W = o.weights.asDiagonal();
  double best = std::numeric_limits<double>::infinity();
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    const Eigen::Matrix<double, 6, 1> e = pose_error(chain.fk(r.q), target);
    const double werr = (W * e).norm();
    if (werr < o.tolerance) {
      r.converged = true;
      break;
    }
    if (werr > best * (1 - 1e-9) && r.iterations > 50) break;  // no more progress
    best = std::min(best, werr);
    const Eigen::MatrixXd J = chain.jacobian_base(r.q);
    const Eigen::MatrixXd A = J.transpose() * W * W * J + o.damping * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd dq = A.ldlt().solve(J.transpose() * W * W * e);
    const double m = dq.cwiseAbs().maxCoeff();
    if (m > o.step_limit) dq *= o.step_limit / m;
    r.q += dq;
    for (Eigen::Index i = 0; i < n; ++i)
      if (std::isfinite(lo[i])) r.q[i] = std::clamp(r.q[i], lo[i], hi[i]);
  }
  const Eigen::Matrix<double, 6, 1> e = pose_error(chain.fk(r.q), target);
  r.position_error = e.head<3>().norm();
  r.rotation_error = e.tail<3>().norm();
  return r;
}

}  // namespace vsgrasp
