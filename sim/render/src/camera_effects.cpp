#include "vsgrasp/sim/camera_effects.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace vsgrasp::sim {

LensDistortion::LensDistortion(const PinholeCamera& cam, const std::vector<double>& k, int margin) : render_(cam) {
  bool any = false;
  for (double v : k) any = any || v != 0.0;
  enabled_ = any;
  if (!enabled_) return;
  render_.width = cam.width + 2 * margin;
  render_.height = cam.height + 2 * margin;
  render_.cx = cam.cx + margin;
  render_.cy = cam.cy + margin;
  // For every output (distorted) pixel, where it comes from in the pinhole render.
  std::vector<cv::Point2f> distorted;
  distorted.reserve(static_cast<std::size_t>(cam.width) * cam.height);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) distorted.emplace_back(static_cast<float>(u), static_cast<float>(v));
  const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  std::vector<cv::Point2f> normalised;
  cv::undistortPoints(distorted, normalised, K, cv::Mat(k), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
  cv::Mat mx(cam.height, cam.width, CV_32FC1), my(cam.height, cam.width, CV_32FC1);
  for (int v = 0, i = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u, ++i) {
      mx.at<float>(v, u) = static_cast<float>(render_.fx * normalised[static_cast<std::size_t>(i)].x + render_.cx);
      my.at<float>(v, u) = static_cast<float>(render_.fy * normalised[static_cast<std::size_t>(i)].y + render_.cy);
    }
  cv::convertMaps(mx, my, map1_, map2_, CV_16SC2);
}

cv::Mat LensDistortion::apply(const cv::Mat& pinhole) const {
  if (!enabled_) return pinhole;
  cv::Mat out;
  cv::remap(pinhole, out, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

void apply_effects(cv::Mat& image, const ImageEffects& fx, cv::RNG& rng) {
  if (fx.exposure_gain != 1.0) image.convertTo(image, -1, fx.exposure_gain, 0);
  if (fx.blur_sigma > 0.05) cv::GaussianBlur(image, image, cv::Size(0, 0), fx.blur_sigma);
  if (fx.noise_sigma > 0) {
    cv::Mat noise(image.size(), CV_16SC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, fx.noise_sigma);
    cv::Mat wide;
    image.convertTo(wide, CV_16SC3);
    wide += noise;
    wide.convertTo(image, CV_8UC3);
  }
}

}  // namespace vsgrasp::sim
