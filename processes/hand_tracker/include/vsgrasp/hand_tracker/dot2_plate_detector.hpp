#pragma once
// Baseline: the roundels' black rings as ViSP vpDot2 blobs (centre of gravity
// of a dark connected region), searched in the whole image when lost and
// tracked blob by blob otherwise.
#include <visp3/blob/vpDot2.h>

#include "vsgrasp/hand_tracker/plate_detector.hpp"

namespace vsgrasp::hand {

class Dot2PlateDetector : public PlateDetector {
 public:
  explicit Dot2PlateDetector(const HandPlateLayout& layout) : layout_(layout) {}
  const char* name() const override { return "dot2"; }
  std::vector<Eigen::Vector3d> object_points() const override;
  PlateObservation detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) override;
  void feedback(bool success, const PlateObservation& used) override;

 private:
  HandPlateLayout layout_;
  std::vector<vpDot2> dots_;  // tracked dots, layout order, after a success
  bool tracking_ = false;
  double last_size_ = 20;
};

}  // namespace vsgrasp::hand
