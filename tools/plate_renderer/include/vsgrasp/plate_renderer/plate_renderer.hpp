#pragma once
// An independent renderer of the hand's marker plate, for measuring the hand
// tracker on images that do not come from the simulator's renderer.
//
// The plate of models/hand_plate.yaml (white, black rings, white discs) and
// a rounded "hand" around it are drawn once as a high-resolution texture
// (20 px per mm). A frame is the exact image of that plane under a pose cMm
// and the plumb-bob camera: every pixel of the plate's bounding box is
// supersampled (4 x 4 rays); each ray's undistorted direction (precomputed,
// the inverse of the plumb-bob model) is intersected with the plate plane
// through the inverse homography and the texture sampled there, then the
// samples are box-filtered down. The background carries clutter (dark and
// light blobs, roundel-like rings, lines), and the frame may get an occluder,
// motion blur, defocus, an exposure change and sensor noise. The ground
// truth (projected centres, which roundels are wholly in view and not
// occluded) is exact.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/files/hand_plate_layout.hpp"

namespace vsgrasp::bench {

// What is around the plate and what happens to the image: drawn at random
// from a seed by random_appearance(), or set by hand.
struct PlateAppearance {
  double background = 120, background_gradient = 0;  // grey level, and its change across the image
  double gradient_angle = 0;
  double plate_white = 235, ring_black = 25, hand = 90;  // grey levels before the exposure gain
  int clutter = 0;          // number of clutter items on the background
  bool occluder = false;    // a bar or blob drawn over the plate's area
  double motion_px = 0, motion_angle = 0;  // motion blur: length (px) and direction
  double defocus_sigma = 0;                // Gaussian defocus (px)
  double gain = 1, offset = 0;             // exposure: I' = gain I + offset, clipped
  double noise_sigma = 0;                  // Gaussian sensor noise (grey levels)
  uint64_t seed = 0;                       // clutter, occluder and noise
};

struct PlateTruth {
  std::vector<cv::Point2d> centres;      // projected roundel centres (distorted pixels), layout order
  std::vector<bool> roundel_in_view;     // the whole ring inside the image
  std::vector<bool> roundel_occluded;    // the occluder touches the ring
  bool all_visible() const;              // every roundel in view and not occluded
};

class PlateRenderer {
 public:
  PlateRenderer(const HandPlateLayout& layout, const camera_info_t& camera, int supersample = 4);
  // A grey 8-bit frame of the plate at cMm with this appearance.
  cv::Mat render(const vpHomogeneousMatrix& cMm, const PlateAppearance& a, PlateTruth* truth = nullptr) const;
  // Projection with the camera's distortion.
  std::vector<cv::Point2d> project(const std::vector<Eigen::Vector3d>& plate_points, const vpHomogeneousMatrix& cMm) const;
  const camera_info_t& camera() const { return camera_; }
  // The ray (undistorted normalised coordinates) of a distorted pixel.
  cv::Point2d undistort(const cv::Point2d& pixel) const;
  // The image of each roundel's outer circle at cMm, as an ellipse fitted to
  // its projected rim (diagnostics: how large the rings the detector missed were).
  struct Ellipse {
    double semi_major = 0, semi_minor = 0;
  };
  std::vector<Ellipse> roundel_ellipses(const vpHomogeneousMatrix& cMm) const;

 private:
  HandPlateLayout layout_;
  camera_info_t camera_;
  cv::Mat K_, D_;
  int ss_;
  double ppm_ = 20000;       // texture pixels per metre
  double half_x_, half_y_;   // half extent of the texture (plate + hand), m
  cv::Mat texture_;          // CV_32FC3: plate grey (0 black .. 1 white), plate coverage, hand coverage
  cv::Mat rays_;             // CV_32FC2, supersampled: undistorted normalised coordinates of each sub-pixel
};

// A random appearance: clutter, blur, exposure, noise, sometimes an occluder.
PlateAppearance random_appearance(std::mt19937_64& rng, double occluder_probability = 0.1);

// The plate centred on the ray of image point (u, v) at distance d, its
// normal tilted by `tilt` from the line of sight towards azimuth `azimuth`,
// turned by `roll` about its normal.
vpHomogeneousMatrix plate_pose_on_ray(const PlateRenderer& r, double u, double v, double d, double tilt, double azimuth,
                                      double roll);

// One frame of the benchmark's single-frame set: distance 0.2-0.6 m, tilt
// 0-60 deg (uniform in angle), any azimuth and roll, the plate centre
// anywhere in the image, a random appearance (occluder 1 in 10).
struct RandomView {
  vpHomogeneousMatrix cMm;
  PlateAppearance appearance;
  double distance = 0, tilt = 0;
};
RandomView random_single_view(const PlateRenderer& r, uint64_t seed, int index);

}  // namespace vsgrasp::bench
