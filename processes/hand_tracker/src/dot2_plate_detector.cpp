#include "vsgrasp/hand_tracker/dot2_plate_detector.hpp"

#include <visp3/core/vpImage.h>
#include <visp3/core/vpImageConvert.h>

namespace vsgrasp::hand {

std::vector<Eigen::Vector3d> Dot2PlateDetector::object_points() const {
  std::vector<Eigen::Vector3d> o;
  for (std::size_t i = 0; i < layout_.centres.size(); ++i) o.push_back(layout_.centre3(i));
  return o;
}

PlateObservation Dot2PlateDetector::detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) {
  PlateObservation obs;
  vpImage<unsigned char> I;
  vpImageConvert::convert(gray, I);
  if (tracking_ && hints.size() == dots_.size()) {
    try {
      for (auto& d : dots_) d.track(I);
      for (const auto& d : dots_)
        obs.markers.push_back({{d.getCog().get_u(), d.getCog().get_v()}, d.getWidth() / 2, d.getHeight() / 2, 0, 1.0});
      obs.identified = true;  // each dot keeps its marker
      return obs;
    } catch (const vpException&) {
      tracking_ = false;
      obs.markers.clear();
    }
  }
  obs.full_search = true;
  vpDot2 model;
  model.setGrayLevelMin(0);
  model.setGrayLevelMax(100);
  model.setGrayLevelPrecision(0.8);
  model.setEllipsoidShapePrecision(0.0);  // the rings have a hole: no ellipsoid test
  model.setSizePrecision(0.4);
  model.setWidth(last_size_);
  model.setHeight(last_size_);
  model.setArea(last_size_ * last_size_ * 0.6);
  std::list<vpDot2> found;
  try {
    model.searchDotsInArea(I, 0, 0, I.getWidth(), I.getHeight(), found);
  } catch (const vpException& e) {
    obs.failure = std::string("vpDot2: ") + e.what();
    return obs;
  }
  dots_.assign(found.begin(), found.end());
  for (const auto& d : dots_)
    obs.markers.push_back({{d.getCog().get_u(), d.getCog().get_v()}, d.getWidth() / 2, d.getHeight() / 2, 0, 1.0});
  if (obs.markers.size() < layout_.centres.size())
    obs.failure = std::to_string(obs.markers.size()) + " of " + std::to_string(layout_.centres.size()) + " blobs found";
  return obs;
}

void Dot2PlateDetector::feedback(bool success, const PlateObservation& used) {
  if (!success) {
    tracking_ = false;
    // Vary the expected size between searches: the hand's distance is unknown when lost.
    last_size_ = last_size_ > 30 ? 10 : last_size_ * 1.4;
    return;
  }
  // Keep, in layout order, the dots the pose was made of.
  std::vector<vpDot2> ordered;
  double size = 0;
  for (const auto& m : used.markers)
    for (const auto& d : dots_)
      if (std::abs(d.getCog().get_u() - m.centre.x) < 1e-6 && std::abs(d.getCog().get_v() - m.centre.y) < 1e-6) {
        ordered.push_back(d);
        size = std::max(size, std::max(d.getWidth(), d.getHeight()));
      }
  if (ordered.size() == used.markers.size()) {
    dots_ = ordered;
    tracking_ = true;
    last_size_ = size;
  }
}

}  // namespace vsgrasp::hand
