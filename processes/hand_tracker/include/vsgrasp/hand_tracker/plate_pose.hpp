#pragma once
// Pose of the marker plate from its identified markers, with ViSP's vpPose:
// a linear initialisation (Dementhon / Lagrange, the better of the two) then
// virtual visual servoing, or VVS alone from the last pose when tracking.
// Image points are undistorted with the camera's plumb-bob model first; the
// reprojection error is measured back in distorted pixels.
//
// A plane seen through 4 points has two poses that explain the image almost
// equally well when the plate is small or nearly facing the camera (the
// planar ambiguity: the second pose is the first with its normal reflected
// about the line of sight). estimate_both() gives both: the two solutions of
// IPPE (Collins and Bartoli 2014, OpenCV's SOLVEPNP_IPPE), each refined by
// ViSP's VVS; the caller chooses.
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

struct PlanarSolutions {
  PoseResult best;            // the smaller reprojection error
  PoseResult second;          // the other branch; ok = false if it is not a distinct valid pose
  double separation_rad = 0;  // rotation between the two
};

class PlatePoseEstimator {
 public:
  void set_camera(const camera_info_t& info);  // throws CameraModelError
  bool has_camera() const { return !K_.empty(); }
  // object: marker centres in the plate frame; image: the same markers in
  // pixels. init: the last pose, or nullptr for a linear initialisation.
  PoseResult estimate(const std::vector<Eigen::Vector3d>& object, const std::vector<cv::Point2d>& image,
                      const vpHomogeneousMatrix* init) const;
  // Both planar solutions, refined (object points on z = 0).
  PlanarSolutions estimate_both(const std::vector<Eigen::Vector3d>& object, const std::vector<cv::Point2d>& image) const;
  std::vector<cv::Point2d> project(const std::vector<Eigen::Vector3d>& object, const vpHomogeneousMatrix& cMm) const;

 private:
  // The checks (in front, seen from the front) and the pixel residual of cMm.
  PoseResult finish(const vpHomogeneousMatrix& cMm, const std::vector<Eigen::Vector3d>& object,
                    const std::vector<cv::Point2d>& image) const;
  cv::Mat K_, D_;
};

}  // namespace vsgrasp::hand
