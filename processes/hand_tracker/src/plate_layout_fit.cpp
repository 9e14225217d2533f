#include "vsgrasp/hand_tracker/plate_layout_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace vsgrasp::hand {

namespace {

// The next m-subset of 0..n-1 in lexicographic order; false after the last.
bool next_subset(std::vector<int>& pick, std::size_t n) {
  const std::size_t m = pick.size();
  int i = static_cast<int>(m) - 1;
  while (i >= 0 && pick[static_cast<std::size_t>(i)] == static_cast<int>(n - m) + i) --i;
  if (i < 0) return false;
  ++pick[static_cast<std::size_t>(i)];
  for (std::size_t j = static_cast<std::size_t>(i) + 1; j < m; ++j) pick[j] = pick[j - 1] + 1;
  return true;
}

Eigen::VectorXd stack(const std::vector<cv::Point2d>& image) {
  Eigen::VectorXd b(2 * static_cast<Eigen::Index>(image.size()));
  for (std::size_t i = 0; i < image.size(); ++i) {
    b[static_cast<Eigen::Index>(2 * i)] = image[i].x;
    b[static_cast<Eigen::Index>(2 * i + 1)] = image[i].y;
  }
  return b;
}

}  // namespace

LayoutFit::LayoutFit(const std::vector<Eigen::Vector3d>& object) : n_(object.size()) {
  const auto n = static_cast<Eigen::Index>(n_);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 6);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& o = object[static_cast<std::size_t>(i)];
    A.row(2 * i) << o.x(), o.y(), 1, 0, 0, 0;
    A.row(2 * i + 1) << 0, 0, 0, o.x(), o.y(), 1;
  }
  P_ = A.completeOrthogonalDecomposition().pseudoInverse();
  R_ = Eigen::MatrixXd::Identity(2 * n, 2 * n) - A * P_;
}

double LayoutFit::residual(const std::vector<cv::Point2d>& image) const {
  if (image.size() != n_) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd b = stack(image);
  const Eigen::VectorXd x = P_ * b;
  // A mirrored map: the plate seen from its back.
  if (x[0] * x[4] - x[1] * x[3] > 0) return std::numeric_limits<double>::infinity();
  cv::Point2d c(0, 0);
  for (const auto& p : image) c += p * (1.0 / static_cast<double>(n_));
  double spread = 0;
  for (const auto& p : image) spread += (p - c).dot(p - c);
  return std::sqrt((R_ * b).squaredNorm() / static_cast<double>(n_)) / std::sqrt(spread / static_cast<double>(n_) + 1e-12);
}

Eigen::Matrix2d LayoutFit::linear(const std::vector<cv::Point2d>& image) const {
  const Eigen::VectorXd x = P_ * stack(image);
  Eigen::Matrix2d L;
  L << x[0], x[1], x[3], x[4];
  return L;
}

cv::Point2d LayoutFit::predict(const std::vector<cv::Point2d>& image, const Eigen::Vector2d& xy) const {
  const Eigen::VectorXd x = P_ * stack(image);
  return {x[0] * xy.x() + x[1] * xy.y() + x[2], x[3] * xy.x() + x[4] * xy.y() + x[5]};
}

bool plausible_group(const std::vector<MarkerCandidate>& c, const std::vector<int>& pick) {
  double amin = 1e9, amax = 0;
  for (int i : pick) {
    const double a = c[static_cast<std::size_t>(i)].semi_major;
    amin = std::min(amin, a);
    amax = std::max(amax, a);
  }
  if (amax > 1.6 * amin + 2.0) return false;
  for (std::size_t i = 0; i < pick.size(); ++i)
    for (std::size_t j = i + 1; j < pick.size(); ++j)
      if (cv::norm(c[static_cast<std::size_t>(pick[i])].centre - c[static_cast<std::size_t>(pick[j])].centre) > 9.0 * amax + 4.0)
        return false;
  return true;
}

std::vector<LayoutFit::Option> LayoutFit::orderings(const std::vector<MarkerCandidate>& c, std::size_t max_candidates,
                                                    bool group_check) const {
  std::vector<Option> options;
  const std::size_t n = std::min(c.size(), max_candidates), m = n_;
  if (n < m || m == 0) return options;
  std::vector<int> pick(m);
  std::iota(pick.begin(), pick.end(), 0);
  do {
    if (group_check && !plausible_group(c, pick)) continue;
    // Angular order around the group's centroid, then every rotation and both directions.
    cv::Point2d centroid(0, 0);
    for (int i : pick) centroid += c[static_cast<std::size_t>(i)].centre * (1.0 / static_cast<double>(m));
    std::vector<int> ring = pick;
    std::sort(ring.begin(), ring.end(), [&](int a, int b) {
      const cv::Point2d& pa = c[static_cast<std::size_t>(a)].centre;
      const cv::Point2d& pb = c[static_cast<std::size_t>(b)].centre;
      return std::atan2(pa.y - centroid.y, pa.x - centroid.x) < std::atan2(pb.y - centroid.y, pb.x - centroid.x);
    });
    std::vector<cv::Point2d> pts(m);
    for (int dir = 0; dir < 2; ++dir)
      for (std::size_t rot = 0; rot < m; ++rot) {
        Option o;
        o.index.resize(m);
        for (std::size_t i = 0; i < m; ++i) {
          o.index[i] = ring[dir ? (rot + m - i) % m : (rot + i) % m];
          pts[i] = c[static_cast<std::size_t>(o.index[i])].centre;
        }
        o.residual = residual(pts);
        if (std::isfinite(o.residual)) options.push_back(std::move(o));
      }
  } while (next_subset(pick, n));
  std::stable_sort(options.begin(), options.end(), [](const Option& a, const Option& b) { return a.residual < b.residual; });
  return options;
}

}  // namespace vsgrasp::hand
