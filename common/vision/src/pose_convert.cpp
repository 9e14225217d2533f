#include "vsgrasp/vision/pose_convert.hpp"

#include <cmath>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpThetaUVector.h>

namespace vsgrasp {

bool is_valid_pose(const pose_t& p) {
  for (double v : p.translation)
    if (!std::isfinite(v)) return false;
  double n2 = 0;
  for (double v : p.quaternion) {
    if (!std::isfinite(v)) return false;
    n2 += v * v;
  }
  return std::abs(std::sqrt(n2) - 1.0) < 1e-3;
}

vpHomogeneousMatrix to_vp(const pose_t& p) {
  if (!is_valid_pose(p)) throw PoseError("pose has a non-finite value or a non-unit quaternion");
  const double* q = p.quaternion;
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  // vpQuaternionVector is (x, y, z, w).
  vpQuaternionVector qv(q[1] / n, q[2] / n, q[3] / n, q[0] / n);
  vpRotationMatrix R(qv);
  vpTranslationVector t(p.translation[0], p.translation[1], p.translation[2]);
  return vpHomogeneousMatrix(t, R);
}

pose_t to_pose(const vpHomogeneousMatrix& M) {
  Eigen::Matrix3d R;
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) R(i, j) = M[i][j];
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // canonical hemisphere
  pose_t p;
  for (unsigned i = 0; i < 3; ++i) p.translation[i] = M[i][3];
  p.quaternion[0] = q.w();
  p.quaternion[1] = q.x();
  p.quaternion[2] = q.y();
  p.quaternion[3] = q.z();
  return p;
}

Eigen::Isometry3d to_eigen(const pose_t& p) {
  if (!is_valid_pose(p)) throw PoseError("pose has a non-finite value or a non-unit quaternion");
  Eigen::Quaterniond q(p.quaternion[0], p.quaternion[1], p.quaternion[2], p.quaternion[3]);
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.translation[0], p.translation[1], p.translation[2]);
  return T;
}

pose_t to_pose(const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  pose_t p;
  for (int i = 0; i < 3; ++i) p.translation[i] = T.translation()[i];
  p.quaternion[0] = q.w();
  p.quaternion[1] = q.x();
  p.quaternion[2] = q.y();
  p.quaternion[3] = q.z();
  return p;
}

pose_t identity_pose() {
  pose_t p;
  p.translation[0] = p.translation[1] = p.translation[2] = 0;
  p.quaternion[0] = 1;
  p.quaternion[1] = p.quaternion[2] = p.quaternion[3] = 0;
  return p;
}

double translation_distance(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  return (a.getTranslationVector() - b.getTranslationVector()).frobeniusNorm();
}

double rotation_distance(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  vpRotationMatrix dR = a.getRotationMatrix().t() * b.getRotationMatrix();
  vpThetaUVector tu(dR);
  return std::sqrt(tu.sumSquare());
}

}  // namespace vsgrasp
