#pragma once
// Projection of camera-frame 3D points to pixels with the camera's
// calibration and lens distortion (plumb-bob k1 k2 p1 p2 [k3], or the
// 8-coefficient rational model; the same equations as cv::projectPoints).
//
// A polynomial distortion model folds back beyond some radius: a point far
// outside the field of view can land inside the image. Points beyond the
// radius where the distortion stops being monotonic, and points behind the
// near plane, are "not projectable": segments are clipped there instead of
// being drawn across the image.
#include <opencv2/core.hpp>
#include <optional>
#include <vector>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/camera_info_t.hpp"

namespace vsgrasp::viewer {

class Projector {
 public:
  // Throws CameraModelError (common/camera_model) on a bad calibration.
  explicit Projector(const camera_info_t& info, double near_m = 0.01);

  int width() const { return width_; }
  int height() const { return height_; }
  // Largest normalised radius sqrt(x^2 + y^2) (x = X/Z, y = Y/Z) projected.
  double max_radius() const { return max_radius_; }

  // Pixel of a camera-frame point, or nothing if it is not projectable.
  std::optional<cv::Point2d> project(const cv::Point3d& cP) const;
  // A camera-frame segment as polylines of pixels: subdivided into `pieces`
  // so that the distortion bends it, split where points are not projectable,
  // clipped to the near plane first.
  std::vector<std::vector<cv::Point2d>> project_segment(const cv::Point3d& a, const cv::Point3d& b,
                                                        int pieces = 16) const;

 private:
  cv::Point2d distort_to_pixel(double x, double y) const;
  int width_ = 0, height_ = 0;
  double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0, skew_ = 0;
  double k_[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // k1 k2 p1 p2 k3 k4 k5 k6
  double near_ = 0.01;
  double max_radius_ = 0;
};

// M * p for a rigid transform.
cv::Point3d transform(const vpHomogeneousMatrix& M, const cv::Point3d& p);

}  // namespace vsgrasp::viewer
