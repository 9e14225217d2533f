#pragma once
// Own version, not ViSP's vpRobot::saturateVelocities: that one is in visp_robot (not linked) and passes non-finite values on, where this returns zero (a safe stop).
// Velocity saturation that keeps the direction of the command: if any
// component exceeds its bound, the whole vector is scaled by the same factor.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace vsgrasp::servo {

// Returns v scaled by min(1, min_i max_i / |v_i|); the scale applied is
// written to *scale. Bounds <= 0 or non-finite components give a zero vector.
inline Eigen::VectorXd saturate_keep_direction(const Eigen::VectorXd& v, const Eigen::VectorXd& max_abs,
                                               double* scale = nullptr) {
  double s = 1.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]) || !(max_abs[i] > 0)) {
      if (scale) *scale = 0;
      return Eigen::VectorXd::Zero(v.size());
    }
    if (std::abs(v[i]) > max_abs[i]) s = std::min(s, max_abs[i] / std::abs(v[i]));
  }
  if (scale) *scale = s;
  return v * s;
}

}  // namespace vsgrasp::servo
