#include "vsgrasp/vision/camera_model.hpp"

#include <cmath>

namespace vsgrasp {

void validate_camera_info(const camera_info_t& info) {
  if (info.width <= 0 || info.height <= 0)
    throw CameraModelError("camera size " + std::to_string(info.width) + "x" +
                           std::to_string(info.height) + " is not positive");
  for (double k : info.K)
    if (!std::isfinite(k)) throw CameraModelError("K has a non-finite entry");
  if (!(info.K[0] > 0) || !(info.K[4] > 0))
    throw CameraModelError("focal lengths must be positive (fx " + std::to_string(info.K[0]) +
                           ", fy " + std::to_string(info.K[4]) + ")");
  if (info.K[3] != 0 || info.K[6] != 0 || info.K[7] != 0 || info.K[8] != 1)
    throw CameraModelError("K must be [fx s cx; 0 fy cy; 0 0 1]");
  if (info.ndistortion != static_cast<int32_t>(info.distortion.size()))
    throw CameraModelError("ndistortion does not match the distortion array");
  for (double d : info.distortion)
    if (!std::isfinite(d)) throw CameraModelError("distortion has a non-finite coefficient");
  const auto n = info.distortion.size();
  if (info.distortion_model == "none" || info.distortion_model.empty()) {
    for (double d : info.distortion)
      if (d != 0) throw CameraModelError("distortion model 'none' with non-zero coefficients");
  } else if (info.distortion_model == "plumb_bob") {
    if (n != 4 && n != 5 && n != 8)
      throw CameraModelError("plumb_bob needs 4, 5 or 8 coefficients, got " + std::to_string(n));
  } else {
    throw CameraModelError("unknown distortion model '" + info.distortion_model + "'");
  }
}

vpCameraParameters to_vp_camera(const camera_info_t& info) {
  validate_camera_info(info);
  return vpCameraParameters(info.K[0], info.K[4], info.K[2], info.K[5]);
}

void to_cv(const camera_info_t& info, cv::Mat& K, cv::Mat& D) {
  validate_camera_info(info);
  K = cv::Mat(3, 3, CV_64F);
  for (int i = 0; i < 9; ++i) K.at<double>(i / 3, i % 3) = info.K[i];
  D = cv::Mat(1, static_cast<int>(info.distortion.size()), CV_64F);
  for (std::size_t i = 0; i < info.distortion.size(); ++i)
    D.at<double>(0, static_cast<int>(i)) = info.distortion[i];
}

camera_info_t make_camera_info(int width, int height, double fx, double fy, double cx, double cy,
                               const std::vector<double>& plumb_bob, const std::string& frame_id) {
  camera_info_t info;
  info.utime = 0;
  info.width = width;
  info.height = height;
  const double K[9] = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  for (int i = 0; i < 9; ++i) info.K[i] = K[i];
  info.distortion_model = plumb_bob.empty() ? "none" : "plumb_bob";
  info.distortion = plumb_bob;
  info.ndistortion = static_cast<int32_t>(plumb_bob.size());
  info.frame_id = frame_id;
  validate_camera_info(info);
  return info;
}

camera_info_t camera_info_from_cv(const cv::Mat& K, const cv::Mat& D, int width, int height,
                                  const std::string& frame_id) {
  if (K.rows != 3 || K.cols != 3) throw CameraModelError("K must be 3x3");
  cv::Mat K64, D64;
  K.convertTo(K64, CV_64F);
  std::vector<double> d;
  if (!D.empty()) {
    D.reshape(1, 1).convertTo(D64, CV_64F);
    d.assign(D64.ptr<double>(0), D64.ptr<double>(0) + D64.cols);
  }
  camera_info_t info = make_camera_info(width, height, K64.at<double>(0, 0), K64.at<double>(1, 1),
                                        K64.at<double>(0, 2), K64.at<double>(1, 2), {}, frame_id);
  info.K[1] = K64.at<double>(0, 1);
  bool all_zero = true;
  for (double v : d) all_zero = all_zero && v == 0;
  if (!d.empty() && !all_zero) {
    info.distortion_model = "plumb_bob";
    info.distortion = d;
    info.ndistortion = static_cast<int32_t>(d.size());
  }
  validate_camera_info(info);
  return info;
}

camera_info_t camera_info_from_vp(const vpCameraParameters& cam, int width, int height,
                                  const std::string& frame_id) {
  return make_camera_info(width, height, cam.get_px(), cam.get_py(), cam.get_u0(), cam.get_v0(), {},
                          frame_id);
}

}  // namespace vsgrasp
