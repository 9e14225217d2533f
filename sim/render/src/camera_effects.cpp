#include "vsgrasp/sim_render/camera_effects.hpp"

#include <opencv2/calib3d.hpp>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vsgrasp::sim {

LensDistortion::LensDistortion(const PinholeCamera& cam, const std::vector<double>& k, int max_margin) : render_(cam) {
  bool any = false;
  for (double v : k) any = any || v != 0.0;
  enabled_ = any;
  if (!enabled_) return;
  // For every output (distorted) pixel, where it comes from in the pinhole render.
  std::vector<cv::Point2f> distorted;
  distorted.reserve(static_cast<std::size_t>(cam.width) * cam.height);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) distorted.emplace_back(static_cast<float>(u), static_cast<float>(v));
  const cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  std::vector<cv::Point2f> normalised;
  cv::undistortPoints(distorted, normalised, K, cv::Mat(k), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
  // Margin: how far outside the output image the distorted border reaches
  // into the pinhole image, plus room for bilinear interpolation.
  double reach = 0;
  for (std::size_t i = 0; i < normalised.size(); ++i) {
    const double u = cam.fx * normalised[i].x + cam.cx, v = cam.fy * normalised[i].y + cam.cy;
    reach = std::max({reach, -u, -v, u - (cam.width - 1), v - (cam.height - 1)});
  }
  const int margin = std::min(max_margin, static_cast<int>(std::ceil(reach)) + 2);
  render_.width = cam.width + 2 * margin;
  render_.height = cam.height + 2 * margin;
  render_.cx = cam.cx + margin;
  render_.cy = cam.cy + margin;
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

void SensorNoise::build(const cv::Size& size, int type, double sigma) {
  cv::RNG table_rng(0x5eed);
  cv::Mat n(size.height * 2, size.width, CV_MAKETYPE(CV_16S, CV_MAT_CN(type)));
  table_rng.fill(n, cv::RNG::NORMAL, 0, sigma);
  cv::Mat neg = -n;
  n.convertTo(positive_, CV_MAKETYPE(CV_8U, CV_MAT_CN(type)));  // saturates negatives to 0
  neg.convertTo(negative_, CV_MAKETYPE(CV_8U, CV_MAT_CN(type)));
  sigma_ = sigma;
  size_ = size;
  type_ = type;
}

void SensorNoise::apply(cv::Mat& image, double sigma, cv::RNG& rng) {
  if (sigma <= 0) return;
  if (sigma != sigma_ || image.size() != size_ || image.type() != type_) build(image.size(), image.type(), sigma);
  const int row = rng.uniform(0, size_.height);
  const cv::Rect win(0, row, size_.width, size_.height);
  cv::add(image, positive_(win), image);
  cv::subtract(image, negative_(win), image);
}

void apply_effects(cv::Mat& image, const ImageEffects& fx, SensorNoise& noise, cv::RNG& rng) {
  if (fx.exposure_gain != 1.0) image.convertTo(image, -1, fx.exposure_gain, 0);
  if (fx.blur_sigma > 0.05) cv::GaussianBlur(image, image, cv::Size(0, 0), fx.blur_sigma);
  noise.apply(image, image.channels() == 1 ? kGrayNoiseFactor * fx.noise_sigma : fx.noise_sigma, rng);
}

}  // namespace vsgrasp::sim
