#pragma once
// vsgrasp::pose_t <-> ViSP vpHomogeneousMatrix (and Eigen).
#include <Eigen/Geometry>
#include <stdexcept>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/pose_t.hpp"

namespace vsgrasp {

class PoseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// All seven numbers finite and the quaternion's norm within 1e-3 of 1.
bool is_valid_pose(const pose_t& p);
// Throws PoseError if the pose is not valid (NaN, inf, not a rotation).
vpHomogeneousMatrix to_vp(const pose_t& p);
pose_t to_pose(const vpHomogeneousMatrix& M);
Eigen::Isometry3d to_eigen(const pose_t& p);
pose_t to_pose(const Eigen::Isometry3d& T);
pose_t identity_pose();

// Translation (m) and rotation angle (rad) between two transforms.
double translation_distance(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b);
double rotation_distance(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b);

}  // namespace vsgrasp
