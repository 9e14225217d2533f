#pragma once
// A detector of the hand's marker plate: roundels (default), the QR code of
// the paper's comparison, or ViSP's vpDot2 blobs as a baseline. It reports
// marker centres in pixels, either already identified (in the layout's
// order) or as unordered candidates that the tracker identifies.
#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vsgrasp/files/hand_plate_layout.hpp"

namespace vsgrasp::hand {

struct MarkerCandidate {
  cv::Point2d centre;
  double semi_major = 0, semi_minor = 0, angle = 0;
  double score = 0;
};

struct PlateObservation {
  std::vector<MarkerCandidate> markers;
  bool identified = false;  // markers[i] is layout marker i
  bool full_search = false;
  std::string failure;      // why nothing usable was found
};

class PlateDetector {
 public:
  virtual ~PlateDetector() = default;
  virtual const char* name() const = 0;
  // Marker positions in the plate frame, in layout order.
  virtual std::vector<Eigen::Vector3d> object_points() const = 0;
  // hints: the last identified marker centres (layout order), empty when lost.
  virtual PlateObservation detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) = 0;
  // Whether the observation gave a pose (detectors adapt to it).
  virtual void feedback(bool success, const PlateObservation& used) { (void)success, (void)used; }
  // Forget what the frames before taught (the next frame is searched as a first one).
  virtual void reset() {}
};

// "roundel", "qr" or "dot2"; throws std::invalid_argument for anything else.
std::unique_ptr<PlateDetector> make_plate_detector(const std::string& kind, const HandPlateLayout& layout);

}  // namespace vsgrasp::hand
