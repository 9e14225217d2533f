#pragma once
#include "vsgrasp/hand_tracker/plate_detector.hpp"
#include "vsgrasp/hand_tracker/roundel_detector.hpp"

namespace vsgrasp::hand {

class RoundelPlateDetector : public PlateDetector {
 public:
  explicit RoundelPlateDetector(const HandPlateLayout& layout);
  const char* name() const override { return "roundel"; }
  std::vector<Eigen::Vector3d> object_points() const override;
  PlateObservation detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) override;
  void feedback(bool success, const PlateObservation& used) override;
  const RoundelDetector& detector() const { return detector_; }

 private:
  HandPlateLayout layout_;
  RoundelDetector detector_;
  std::vector<Roundel> last_;
};

}  // namespace vsgrasp::hand
