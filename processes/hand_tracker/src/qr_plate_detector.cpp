#include "vsgrasp/hand_tracker/qr_plate_detector.hpp"

#include <opencv2/imgproc.hpp>

namespace vsgrasp::hand {

PlateObservation QrPlateDetector::detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) {
  (void)hints;  // OpenCV's detector always searches the whole image
  PlateObservation obs;
  obs.full_search = true;
  std::vector<cv::Point2f> corners;
  bool ok = false;
  try {
    ok = qr_.detect(gray, corners) && corners.size() == 4;
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) {
    obs.failure = "no QR code found";
    return obs;
  }
  // Refine to sub-pixel on the corner structure.
  cv::cornerSubPix(gray, corners, cv::Size(3, 3), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 20, 0.01));
  for (const auto& c : corners) obs.markers.push_back({{c.x, c.y}, 0, 0, 0, 1.0});
  obs.identified = true;  // OpenCV returns them top-left, top-right, bottom-right, bottom-left of the code
  return obs;
}

}  // namespace vsgrasp::hand
