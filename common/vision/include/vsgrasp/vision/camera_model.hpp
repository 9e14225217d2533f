#pragma once
// vsgrasp::camera_info_t <-> ViSP vpCameraParameters and OpenCV K / D.
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>
#include <visp3/core/vpCameraParameters.h>

#include "vsgrasp/camera_info_t.hpp"

namespace vsgrasp {

class CameraModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws CameraModelError unless: positive size, finite K with fx, fy > 0,
// K = [fx s cx; 0 fy cy; 0 0 1], a known distortion model with the right
// number of finite coefficients (plumb_bob: 5, also 4 or 8 accepted; none: 0).
void validate_camera_info(const camera_info_t& info);

// ViSP perspective projection without distortion (ViSP's distortion model
// differs from plumb-bob: undistort with OpenCV where distortion matters).
vpCameraParameters to_vp_camera(const camera_info_t& info);

// K (3x3 CV_64F) and D (1xN CV_64F, possibly empty).
void to_cv(const camera_info_t& info, cv::Mat& K, cv::Mat& D);

camera_info_t make_camera_info(int width, int height, double fx, double fy, double cx, double cy,
                               const std::vector<double>& plumb_bob = {},
                               const std::string& frame_id = "CameraBottom_optical_frame");
camera_info_t camera_info_from_cv(const cv::Mat& K, const cv::Mat& D, int width, int height,
                                  const std::string& frame_id = "CameraBottom_optical_frame");
camera_info_t camera_info_from_vp(const vpCameraParameters& cam, int width, int height,
                                  const std::string& frame_id = "CameraBottom_optical_frame");

}  // namespace vsgrasp
