#pragma once
// What the real camera does to a perfect pinhole render: lens distortion
// (plumb-bob, through a precomputed remap), exposure gain, blur and sensor
// noise. Deterministic for a given RNG state.
#include <opencv2/core.hpp>
#include <vector>

#include "vsgrasp/sim_render/gl_renderer.hpp"

namespace vsgrasp::sim {

struct ImageEffects {
  double exposure_gain = 1.0;
  double blur_sigma = 0.0;   // px
  double noise_sigma = 0.0;  // grey levels
};

class LensDistortion {
 public:
  // camera: the output intrinsics; k: plumb-bob k1 k2 p1 p2 k3 (empty: none).
  LensDistortion(const PinholeCamera& camera, const std::vector<double>& k, int max_margin = 64);
  bool enabled() const { return enabled_; }
  // The pinhole camera to render (with a margin around the output image).
  const PinholeCamera& render_camera() const { return render_; }
  // Distorts a render of render_camera() into the output image.
  cv::Mat apply(const cv::Mat& pinhole) const;

 private:
  bool enabled_ = false;
  PinholeCamera render_;
  cv::Mat map1_, map2_;
};

// Gaussian sensor noise from a precomputed table (drawing 1M Gaussian
// samples per frame would cost more than rendering): each frame adds a
// window of the table at a random offset, with saturation.
class SensorNoise {
 public:
  void apply(cv::Mat& image, double sigma, cv::RNG& rng);

 private:
  void build(const cv::Size& size, int type, double sigma);
  double sigma_ = -1;
  cv::Size size_;
  int type_ = -1;
  cv::Mat positive_, negative_;  // |noise| split by sign, twice the image height
};

// Applies them to a BGR (CV_8UC3) or gray (CV_8UC1) image. Noise of sigma
// on each of B, G, R is noise of kGrayNoiseFactor * sigma on their luma
// (0.299 R + 0.587 G + 0.114 B, independent channels): a gray image gets
// that, so that rendering gray and converting a BGR render give the same
// image statistics.
void apply_effects(cv::Mat& image, const ImageEffects& fx, SensorNoise& noise, cv::RNG& rng);
constexpr double kGrayNoiseFactor = 0.66856;  // sqrt(0.299^2 + 0.587^2 + 0.114^2)

}  // namespace vsgrasp::sim
