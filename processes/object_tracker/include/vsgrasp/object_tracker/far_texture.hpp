#pragma once
// The box found from afar by what its texture looks like at low resolution,
// where too few keypoints are left on it to fit a pose (under 30 px wide
// beyond about 0.8 m). The box's faces are covered with blobs, shapes and
// lines of every orientation, dark and bright: over a window the size of the
// box, the structure tensor of the image gradients (J = sum of g g^T) has two
// large eigenvalues. The things around it do not: the striped table top and
// the striped distractor have one orientation (one large eigenvalue), the
// table's edges and legs are single edges, the wall and floor are flat.
//
// The texture map: at each pixel the smaller eigenvalue of J over a 3 x 3
// neighbourhood, per the local mean grey level squared (the light's intensity
// cancels), saturated (t / (t + saturation): one corner does not outweigh a
// textured area). A window the box's shape (its width and height from the
// model, upright: Pepper's camera does not roll) is slid over the map at
// several sizes; its score is the map's mean inside minus its mean in a ring
// as wide as the window around it, times (height / min_height_px)^size_weight
// (so that the whole box wins over a part of it: on the renders of
// tests/test_far_fix.cpp the chosen height is 0.85-1.25 of the box's
// projected one). The best windows are the candidates; a centre gives the
// direction the box is seen in, a height a rough range. The score does not
// tell the box from a textured patch when the box is out of view: a reader
// checks a candidate against where the box can be (the servo: on the
// table's plane at the range its size gives).
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace vsgrasp::object {

struct FarTextureParams {
  double object_width = 0.043, object_height = 0.141;  // m, the box's upright silhouette (from the model)
  double min_height_px = 30, max_height_px = 170;     // the window's height range searched
  double scale_step = 1.15;                            // between window sizes
  double stride = 0.2;                                 // of the window's width
  double ring = 1.0;                                   // the ring's width, of the window's width
  int tensor_px = 3;                                   // the structure tensor's neighbourhood (px)
  double saturation = 0.01;                            // t / (t + saturation), t the smaller eigenvalue per mean grey squared
  double min_inside = 0.1;                            // the texture map's mean inside the window
  double min_score = 0.05;                            // inside minus ring
  double size_weight = 0.5;                            // the score times (height / min_height_px)^size_weight: the whole box over a part of it
};

struct FarTextureCandidate {
  cv::Rect2d box;          // the window in the image (px)
  cv::Point2d centre;      // px
  double score = 0;        // inside minus ring
  double inside = 0, ring = 0;  // the texture map's means
};

// Candidates of grey image I (8-bit), best first, at most max_candidates, no
// two overlapping.
std::vector<FarTextureCandidate> find_far_texture(const cv::Mat& I, const FarTextureParams& p = {}, int max_candidates = 3);

}  // namespace vsgrasp::object
