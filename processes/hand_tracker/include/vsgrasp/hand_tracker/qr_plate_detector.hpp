#pragma once
// The QR plate of the paper's comparison: OpenCV's QR code detector gives the
// code's 4 corners, identified by the code's own orientation.
#include <opencv2/objdetect.hpp>

#include "vsgrasp/hand_tracker/plate_detector.hpp"

namespace vsgrasp::hand {

class QrPlateDetector : public PlateDetector {
 public:
  explicit QrPlateDetector(const HandPlateLayout& layout);
  const char* name() const override { return "qr"; }
  std::vector<Eigen::Vector3d> object_points() const override { return layout_.qr_corners(); }
  PlateObservation detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) override;

 private:
  HandPlateLayout layout_;
  cv::QRCodeDetector qr_;
  int modules_ = 21;
};

}  // namespace vsgrasp::hand
