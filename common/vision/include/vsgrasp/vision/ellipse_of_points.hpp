// The semi-axes of an ellipse from points sampled evenly in angle on it (a
// circle's rim projected into the image): their covariance is a^2/2 and b^2/2
// along the ellipse's axes.
#pragma once

#include <opencv2/core/types.hpp>
#include <vector>

namespace vsgrasp {

struct EllipseAxes {
  double semi_major = 0, semi_minor = 0;
};

EllipseAxes ellipse_of_rim_points(const std::vector<cv::Point2d>& rim);

}  // namespace vsgrasp
