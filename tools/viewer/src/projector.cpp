#include "vsgrasp/viewer/projector.hpp"

#include <algorithm>
#include <cmath>

#include "vsgrasp/vision/camera_model.hpp"

namespace vsgrasp::viewer {

Projector::Projector(const camera_info_t& info, double near_m) : near_(near_m) {
  validate_camera_info(info);
  width_ = info.width;
  height_ = info.height;
  fx_ = info.K[0];
  skew_ = info.K[1];
  cx_ = info.K[2];
  fy_ = info.K[4];
  cy_ = info.K[5];
  if (info.distortion_model != "none")
    for (std::size_t i = 0; i < info.distortion.size() && i < 8; ++i) k_[i] = info.distortion[i];
  // Normalised radius of the farthest image corner (pinhole), with margin.
  double corner = 0;
  for (double u : {0.0, static_cast<double>(width_)})
    for (double v : {0.0, static_cast<double>(height_)}) corner = std::max(corner, std::hypot((u - cx_) / fx_, (v - cy_) / fy_));
  const double cap = std::max(2.0 * corner, 1.0);
  // The radial map r -> r * radial(r) must keep increasing up to the radius used.
  auto mapped = [&](double r) {
    const double r2 = r * r;
    const double num = 1 + r2 * (k_[0] + r2 * (k_[1] + r2 * k_[4]));
    const double den = 1 + r2 * (k_[5] + r2 * (k_[6] + r2 * k_[7]));
    return r * num / den;
  };
  max_radius_ = cap;
  const double step = cap / 2000;
  double prev = 0;
  for (double r = step; r <= cap; r += step) {
    const double m = mapped(r);
    if (!(m > prev)) {
      max_radius_ = r - step;
      break;
    }
    prev = m;
  }
}

cv::Point2d Projector::distort_to_pixel(double x, double y) const {
  const double r2 = x * x + y * y;
  const double radial = (1 + r2 * (k_[0] + r2 * (k_[1] + r2 * k_[4]))) / (1 + r2 * (k_[5] + r2 * (k_[6] + r2 * k_[7])));
  const double xd = x * radial + 2 * k_[2] * x * y + k_[3] * (r2 + 2 * x * x);
  const double yd = y * radial + k_[2] * (r2 + 2 * y * y) + 2 * k_[3] * x * y;
  return {fx_ * xd + skew_ * yd + cx_, fy_ * yd + cy_};
}

std::optional<cv::Point2d> Projector::project(const cv::Point3d& p) const {
  if (!(p.z >= near_) || !std::isfinite(p.x) || !std::isfinite(p.y)) return std::nullopt;
  const double x = p.x / p.z, y = p.y / p.z;
  if (std::hypot(x, y) > max_radius_) return std::nullopt;
  return distort_to_pixel(x, y);
}

std::vector<std::vector<cv::Point2d>> Projector::project_segment(const cv::Point3d& a0, const cv::Point3d& b0,
                                                                 int pieces) const {
  std::vector<std::vector<cv::Point2d>> out;
  cv::Point3d a = a0, b = b0;
  if (a.z < near_ && b.z < near_) return out;
  if (a.z < near_ || b.z < near_) {  // clip to the near plane
    const double s = (near_ - a.z) / (b.z - a.z);
    const cv::Point3d c = a + s * (b - a);
    (a.z < near_ ? a : b) = cv::Point3d(c.x, c.y, near_);
  }
  pieces = std::max(pieces, 1);
  std::vector<cv::Point2d> run;
  for (int i = 0; i <= pieces; ++i) {
    const double s = static_cast<double>(i) / pieces;
    const auto q = project(a + s * (b - a));
    if (q) {
      run.push_back(*q);
    } else if (!run.empty()) {
      if (run.size() >= 2) out.push_back(std::move(run));
      run.clear();
    }
  }
  if (run.size() >= 2) out.push_back(std::move(run));
  return out;
}

cv::Point3d transform(const vpHomogeneousMatrix& M, const cv::Point3d& p) {
  return {M[0][0] * p.x + M[0][1] * p.y + M[0][2] * p.z + M[0][3], M[1][0] * p.x + M[1][1] * p.y + M[1][2] * p.z + M[1][3],
          M[2][0] * p.x + M[2][1] * p.y + M[2][2] * p.z + M[2][3]};
}

}  // namespace vsgrasp::viewer
