#include "vsgrasp/servo/nominal_kinematics.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <stdexcept>
#include <visp3/core/vpEigenConversion.h>

namespace vsgrasp::servo {

vpHomogeneousMatrix to_vp(const Eigen::Isometry3d& T) {
  vpHomogeneousMatrix M;
  vp::eigen2visp(Eigen::MatrixXd(T.matrix()), M);
  return M;
}

Eigen::Isometry3d to_eigen(const vpHomogeneousMatrix& M) {
  Eigen::Matrix4d m;
  vp::visp2eigen(M, m);
  Eigen::Isometry3d T;
  T.matrix() = m;
  return T;
}

NominalKinematics::NominalKinematics(std::shared_ptr<const RobotModel> model) : model_(std::move(model)) {
  if (!model_) throw std::invalid_argument("NominalKinematics: no model");
  arm_ = model_->chain("torso", "r_wrist");
  grip_ = model_->chain("torso", "r_gripper");
  head_ = model_->chain("torso", "CameraBottom_optical_frame");
  for (std::size_t i = 0; i < kArmJoints.size(); ++i)
    if (arm_.dof() != 5 || arm_.joint_names()[i] != kArmJoints[i])
      throw RobotModelError(model_->source() + ": the arm chain torso -> r_wrist must be RShoulderPitch .. RWristYaw");
  if (head_.dof() != 2 || head_.joint_names()[0] != "HeadYaw" || head_.joint_names()[1] != "HeadPitch")
    throw RobotModelError(model_->source() + ": the head chain must be HeadYaw, HeadPitch");
  eMh_ = to_vp(model_->fixed_transform("r_wrist", "r_gripper"));
  bMt_ = to_vp(model_->fixed_transform("base_footprint", "torso"));
}

Eigen::Vector2d NominalKinematics::head_pointing_velocity(const Eigen::Vector2d& q, const Eigen::Vector3d& t_p,
                                                          double gain, double* error) const {
  const Eigen::Isometry3d tMc = head_.fk(q);
  const Eigen::Vector3d z = tMc.linear().col(2);
  Eigen::Vector3d d = t_p - tMc.translation();
  if (d.norm() < 1e-6) {
    if (error) *error = 0;
    return Eigen::Vector2d::Zero();
  }
  d.normalize();
  const Eigen::Vector3d w = z.cross(d);  // rotation (axis * sin angle) that brings z onto d
  const double angle = std::atan2(w.norm(), z.dot(d));
  if (error) *error = angle;
  const Eigen::Vector3d omega = w.norm() > 1e-12 ? Eigen::Vector3d(w.normalized() * angle * gain) : Eigen::Vector3d::Zero();
  const Eigen::Matrix<double, 3, Eigen::Dynamic> Jw = head_.jacobian_base(q).bottomRows<3>();
  // Only the component of omega that moves the optical axis matters: least squares.
  return Jw.completeOrthogonalDecomposition().solve(omega);
}

}  // namespace vsgrasp::servo
