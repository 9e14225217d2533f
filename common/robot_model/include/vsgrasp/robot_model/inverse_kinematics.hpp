#pragma once
// Damped least-squares inverse kinematics on a KinematicChain, with joint
// limits. Weights select what matters: a 5-DOF arm cannot reach an arbitrary
// 6-DOF pose, so callers weight down the rotation they do not need (e.g. the
// yaw of the hand about a symmetric object).
#include <Eigen/Core>

#include "vsgrasp/robot_model/robot_model.hpp"

namespace vsgrasp {

struct IkOptions {
  int max_iterations = 300;
  double damping = 1e-4;   // lambda^2 of the damped least squares
  double step_limit = 0.3; // rad per iteration
  // Weights of (position x y z, rotation x y z) in the chain's base frame.
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
  double tolerance = 1e-7;  // weighted error norm at which to stop
};

struct IkResult {
  Eigen::VectorXd q;
  bool converged = false;
  double position_error = 0;  // m, unweighted
  double rotation_error = 0;  // rad, unweighted
  int iterations = 0;
};

// Pose error (p_target - p, rotation vector of R_target R^T), base frame.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d& current, const Eigen::Isometry3d& target);

IkResult solve_ik(const KinematicChain& chain, const Eigen::Isometry3d& base_M_target, const Eigen::VectorXd& q0,
                  const IkOptions& options = {});

}  // namespace vsgrasp
