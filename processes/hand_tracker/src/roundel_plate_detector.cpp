// The plate's 4 roundels through RoundelDetector.
#include "vsgrasp/hand_tracker/roundel_plate_detector.hpp"

namespace vsgrasp::hand {

RoundelPlateDetector::RoundelPlateDetector(const HandPlateLayout& layout) : layout_(layout) {
  RoundelParams p;
  p.inner_to_outer = layout.inner_diameter / layout.outer_diameter;
  detector_ = RoundelDetector(p);
}

std::vector<Eigen::Vector3d> RoundelPlateDetector::object_points() const {
  std::vector<Eigen::Vector3d> o;
  for (std::size_t i = 0; i < layout_.centres.size(); ++i) o.push_back(layout_.centre3(i));
  return o;
}

PlateObservation RoundelPlateDetector::detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) {
  PlateObservation obs;
  const auto found = detector_.detect(gray, layout_.centres.size(), hints, true);
  obs.full_search = detector_.stats().full_search;
  for (const auto& r : found) obs.markers.push_back({{r.u, r.v}, r.semi_major, r.semi_minor, r.angle, r.score});
  last_ = found;
  if (obs.markers.size() < layout_.centres.size())
    obs.failure = std::to_string(obs.markers.size()) + " of " + std::to_string(layout_.centres.size()) +
                  " roundels found (threshold " + std::to_string(detector_.threshold()) + ")";
  return obs;
}

void RoundelPlateDetector::feedback(bool success, const PlateObservation& used) {
  // Threshold from the roundels that made the pose.
  std::vector<Roundel> rs;
  for (const auto& m : used.markers)
    for (const auto& r : last_)
      if (std::abs(r.u - m.centre.x) < 1e-9 && std::abs(r.v - m.centre.y) < 1e-9) rs.push_back(r);
  detector_.feedback(success, rs);
}

}  // namespace vsgrasp::hand
