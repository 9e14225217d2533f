#pragma once
// Pose of the marker plate from its identified markers, with ViSP's vpPose:
// a linear initialisation (Dementhon / Lagrange, the better of the two) then
// virtual visual servoing, or VVS alone from the last pose when tracking.
// Image points are undistorted with the camera's plumb-bob model first; the
// reprojection error is measured back in distorted pixels.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/camera_info_t.hpp"

namespace vsgrasp::hand {

struct PoseResult {
  bool ok = false;
  vpHomogeneousMatrix cMm;
  double rms_px = 0;      // RMS reprojection error
  double max_px = 0;      // largest reprojection error
};

class PlatePoseEstimator {
 public:
  void set_camera(const camera_info_t& info);  // throws CameraModelError
  bool has_camera() const { return !K_.empty(); }
  // object: marker centres in the plate frame; image: the same markers in
  // pixels. init: the last pose, or nullptr for a linear initialisation.
  PoseResult estimate(const std::vector<Eigen::Vector3d>& object, const std::vector<cv::Point2d>& image,
                      const vpHomogeneousMatrix* init) const;
  std::vector<cv::Point2d> project(const std::vector<Eigen::Vector3d>& object, const vpHomogeneousMatrix& cMm) const;

 private:
  cv::Mat K_, D_;
};

}  // namespace vsgrasp::hand
