#pragma once
// urdf::Pose (urdfdom) as an Eigen isometry.
#include <Eigen/Geometry>
#include <urdf_model/pose.h>

namespace vsgrasp {

inline Eigen::Isometry3d urdf_pose(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

}  // namespace vsgrasp
