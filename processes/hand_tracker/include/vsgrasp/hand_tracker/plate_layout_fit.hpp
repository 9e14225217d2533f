#pragma once
// Candidates against the plate's marker layout before any pose: the affine
// map from the layout plane to the image explains the right markers in the
// right order to within the perspective of a small plate, and maps each
// roundel's circle to an ellipse of the size measured. The least-squares
// fit is a fixed linear map of the image points (the layout does not
// change), so an ordering costs a few dozen multiplications.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "vsgrasp/hand_tracker/plate_detector.hpp"

namespace vsgrasp::hand {

class LayoutFit {
 public:
  // object: the markers in the plate frame (z = 0), layout order.
  explicit LayoutFit(const std::vector<Eigen::Vector3d>& object);

  std::size_t size() const { return n_; }
  // RMS residual of the best affine map from the layout to these image
  // points (layout order), relative to their spread; infinity when the map
  // mirrors the plate (it is seen from its front).
  double residual(const std::vector<cv::Point2d>& image) const;
  // The affine map's linear part (image px per plate m), for the same points.
  Eigen::Matrix2d linear(const std::vector<cv::Point2d>& image) const;
  // Where that map puts layout point (x, y).
  cv::Point2d predict(const std::vector<cv::Point2d>& image, const Eigen::Vector2d& xy) const;

  struct Option {
    double residual = 0;
    std::vector<int> index;  // index[i]: the candidate taken for layout marker i
  };
  // Every group of size() among the first max_candidates that could be the
  // plate (with group_check: alike in size and no farther apart than the
  // layout allows for that size), in each of its angular orderings (every
  // rotation, both directions) that does not mirror the plate; best first.
  std::vector<Option> orderings(const std::vector<MarkerCandidate>& candidates, std::size_t max_candidates,
                                bool group_check) const;

 private:
  std::size_t n_;
  Eigen::MatrixXd P_;  // affine parameters (a b c d e f) = P * (u0 v0 u1 v1 ...)
  Eigen::MatrixXd R_;  // residual vector = R * (u0 v0 u1 v1 ...)
};

// Roundel candidates alike enough in size to be the same circles on one
// plate, and no farther apart than its layout allows for that size.
bool plausible_group(const std::vector<MarkerCandidate>& candidates, const std::vector<int>& pick);

}  // namespace vsgrasp::hand
