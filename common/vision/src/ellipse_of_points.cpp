#include "vsgrasp/vision/ellipse_of_points.hpp"

#include <algorithm>
#include <cmath>

namespace vsgrasp {

EllipseAxes ellipse_of_rim_points(const std::vector<cv::Point2d>& rim) {
  if (rim.empty()) return {};
  const double n = static_cast<double>(rim.size());
  cv::Point2d mean(0, 0);
  for (const auto& p : rim) mean += p * (1.0 / n);
  double sxx = 0, syy = 0, sxy = 0;
  for (const auto& p : rim) {
    sxx += (p.x - mean.x) * (p.x - mean.x) / n;
    syy += (p.y - mean.y) * (p.y - mean.y) / n;
    sxy += (p.x - mean.x) * (p.y - mean.y) / n;
  }
  const double tr = sxx + syy, root = std::sqrt(std::max(0.0, tr * tr / 4 - (sxx * syy - sxy * sxy)));
  return {std::sqrt(2 * (tr / 2 + root)), std::sqrt(2 * std::max(0.0, tr / 2 - root))};
}

}  // namespace vsgrasp
