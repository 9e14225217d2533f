// The plate's 4 roundels through RoundelDetector, searched for as a plate.
#include "vsgrasp/hand_tracker/roundel_plate_detector.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace vsgrasp::hand {

namespace {

std::vector<MarkerCandidate> as_candidates(const std::vector<Roundel>& rs) {
  std::vector<MarkerCandidate> c;
  c.reserve(rs.size());
  for (const auto& r : rs) c.push_back({{r.u, r.v}, r.semi_major, r.semi_minor, r.angle, r.score});
  return c;
}

// The ellipse of a circle of radius r under the linear map L: its semi-axes
// are r times L's singular values, its major axis the eigenvector of L L^T
// with the larger eigenvalue (closed form for 2 x 2).
struct Predicted {
  double a, b, angle;
};
Predicted circle_image(const Eigen::Matrix2d& L, double r) {
  const Eigen::Matrix2d M = L * L.transpose();
  const double tr = M(0, 0) + M(1, 1), root = std::sqrt(std::max(0.0, tr * tr / 4 - M.determinant()));
  return {r * std::sqrt(tr / 2 + root), r * std::sqrt(std::max(0.0, tr / 2 - root)), 0.5 * std::atan2(2 * M(0, 1), M(0, 0) - M(1, 1))};
}

// Whether a roundel has the ellipse predicted for it: the semi-axes within
// tol (fraction) + 1.5 px, and, when it is clearly elongated, the major axis
// within 25 deg.
bool ellipse_fits(const Roundel& r, const Predicted& p, double tol) {
  if (std::abs(r.semi_major - p.a) > tol * p.a + 1.5 || std::abs(r.semi_minor - p.b) > tol * p.b + 1.5) return false;
  if (p.b < 0.8 * p.a && r.semi_minor < 0.85 * r.semi_major) {
    double d = std::fmod(std::abs(r.angle - p.angle), M_PI);
    d = std::min(d, M_PI - d);
    if (d > 25 * M_PI / 180) return false;
  }
  return true;
}

int mid_level(const Roundel& r) { return static_cast<int>(std::lround((r.black + r.white) / 2)); }

std::vector<Eigen::Vector3d> roundel_centres(const HandPlateLayout& layout) {
  std::vector<Eigen::Vector3d> o;
  for (std::size_t i = 0; i < layout.centres.size(); ++i) o.push_back(layout.centre3(i));
  return o;
}

}  // namespace

RoundelPlateDetector::RoundelPlateDetector(const HandPlateLayout& layout, const RoundelPlateParams& params)
    : layout_(layout), params_(params), object_(roundel_centres(layout)), fit_(object_) {
  RoundelParams p;
  p.inner_to_outer = layout.inner_diameter / layout.outer_diameter;
  detector_ = RoundelDetector(p);
}

std::vector<Eigen::Vector3d> RoundelPlateDetector::object_points() const { return object_; }

std::vector<int> RoundelPlateDetector::layout_group(const std::vector<Roundel>& candidates) const {
  const auto cands = as_candidates(candidates);
  const double radius = layout_.outer_diameter / 2;
  for (const auto& o : fit_.orderings(cands, cands.size(), true)) {
    if (o.residual > params_.max_affine_residual) break;
    std::vector<cv::Point2d> pts;
    for (int i : o.index) pts.push_back(cands[static_cast<std::size_t>(i)].centre);
    const Predicted p = circle_image(fit_.linear(pts), radius);
    bool sizes = true;
    for (int i : o.index) sizes = sizes && ellipse_fits(candidates[static_cast<std::size_t>(i)], p, params_.ellipse_tolerance);
    if (sizes) return o.index;
  }
  return {};
}

void RoundelPlateDetector::merge(std::vector<Roundel>& pool, const std::vector<Roundel>& more) {
  for (const auto& r : more) {
    bool same = false;
    for (auto& p : pool)
      if (std::hypot(p.u - r.u, p.v - r.v) < std::max(1.0, 0.25 * std::min(p.semi_minor, r.semi_minor))) {
        if (r.score > p.score) p = r;
        same = true;
        break;
      }
    if (!same) pool.push_back(r);
  }
}

bool RoundelPlateDetector::complete(const cv::Mat& gray, std::vector<Roundel>& pool) {
  const std::size_t m = object_.size();
  if (m != 4 || pool.size() < 3) return false;
  const double radius = layout_.outer_diameter / 2;
  struct Triple {
    double error;
    cv::Point2d where;
    Predicted ellipse;
    int threshold;
  };
  std::vector<Triple> triples;
  const std::size_t n = std::min<std::size_t>(pool.size(), 12);
  const auto cands = as_candidates(pool);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        if (!plausible_group(cands, {static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)})) continue;
        const std::size_t c[3] = {i, j, k};
        // The layout marker left out, and the 6 ways to give the other 3 to the candidates.
        for (std::size_t missing = 0; missing < m; ++missing) {
          std::size_t L[3], q = 0;
          for (std::size_t t = 0; t < m; ++t)
            if (t != missing) L[q++] = t;
          Eigen::Matrix3d X;
          for (int t = 0; t < 3; ++t) X.col(t) << object_[L[t]].x(), object_[L[t]].y(), 1;
          const Eigen::Matrix3d Xi = X.inverse();
          std::size_t perm[3] = {0, 1, 2};
          do {
            Eigen::Matrix<double, 2, 3> U;
            for (int t = 0; t < 3; ++t) U.col(t) << pool[c[perm[t]]].u, pool[c[perm[t]]].v;
            const Eigen::Matrix<double, 2, 3> A = U * Xi;  // image = A * (x, y, 1)
            const Eigen::Matrix2d lin = A.leftCols<2>();
            if (lin.determinant() > 0) continue;  // mirrored: the plate seen from its back
            const Predicted p = circle_image(lin, radius);
            double err = 0;
            bool fits = true;
            for (int t = 0; t < 3; ++t) {
              const Roundel& r = pool[c[perm[t]]];
              fits = fits && ellipse_fits(r, p, params_.ellipse_tolerance);
              err += std::abs(r.semi_major - p.a) / p.a + std::abs(r.semi_minor - p.b) / p.b;
            }
            if (!fits) continue;
            const Eigen::Vector2d w = A * Eigen::Vector3d(object_[missing].x(), object_[missing].y(), 1);
            const int t0 = (mid_level(pool[i]) + mid_level(pool[j]) + mid_level(pool[k])) / 3;
            triples.push_back({err, {w.x(), w.y()}, p, t0});
          } while (std::next_permutation(perm, perm + 3));
        }
      }
  std::sort(triples.begin(), triples.end(), [](const Triple& a, const Triple& b) { return a.error < b.error; });
  const cv::Rect image(0, 0, gray.cols, gray.rows);
  int windows = 0;
  std::vector<cv::Point2d> searched;
  for (const auto& t : triples) {
    if (windows >= 4) break;
    // The affine image of a perspective view: the fourth is near, not at, the prediction.
    const double half = 2.0 * t.ellipse.a + 4;
    bool again = false;
    for (const auto& s : searched) again = again || cv::norm(s - t.where) < 0.5 * half;
    if (again) continue;
    const cv::Rect win = cv::Rect(static_cast<int>(t.where.x - half), static_cast<int>(t.where.y - half), static_cast<int>(2 * half) + 1,
                                  static_cast<int>(2 * half) + 1) & image;
    if (win.area() <= 0) continue;
    searched.push_back(t.where);
    ++windows;
    // Its own threshold first: between the darkest of its ring and the
    // brightest of its disc, which blur brings towards each other (the
    // prediction is near the centre: the disc is within a third of the
    // ellipse of it); then steps around the three's threshold.
    const cv::Rect ring = cv::Rect(static_cast<int>(t.where.x - t.ellipse.a - 2), static_cast<int>(t.where.y - t.ellipse.a - 2),
                                   static_cast<int>(2 * t.ellipse.a + 5), static_cast<int>(2 * t.ellipse.a + 5)) & image;
    const double d = std::max(1.0, 0.35 * t.ellipse.b);
    const cv::Rect disc = cv::Rect(static_cast<int>(t.where.x - d), static_cast<int>(t.where.y - d), static_cast<int>(2 * d + 1),
                                   static_cast<int>(2 * d + 1)) & image;
    std::vector<int> levels;
    if (ring.area() > 0 && disc.area() > 0) {
      double lo = 0, hi = 0, unused = 0;
      cv::minMaxLoc(gray(ring), &lo, &unused);
      cv::minMaxLoc(gray(disc), &unused, &hi);
      if (hi - lo > 16) levels.push_back(static_cast<int>(std::lround((lo + hi) / 2)));
    }
    for (int k : {0, -1, 1, -2, 2, -3, 3, -4, 4}) levels.push_back(t.threshold + 8 * k);
    std::vector<int> done;
    for (int level : levels) {
      bool again = level < 8 || level > 248;
      for (int u : done) again = again || std::abs(u - level) < 4;
      if (again) continue;
      done.push_back(level);
      const auto found = detector_.detect_at(gray, level, 4, win);
      std::vector<Roundel> near;
      for (const auto& r : found)
        if (std::hypot(r.u - t.where.x, r.v - t.where.y) < half && ellipse_fits(r, t.ellipse, params_.ellipse_tolerance)) near.push_back(r);
      if (!near.empty()) {
        merge(pool, near);
        if (!layout_group(pool).empty()) return true;
      }
    }
  }
  return false;
}

PlateObservation RoundelPlateDetector::detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) {
  PlateObservation obs;
  const std::size_t m = object_.size();
  std::vector<Roundel> pool = detector_.detect(gray, m, hints, true);
  obs.full_search = detector_.stats().full_search;
  passes_ = 1;
  // The members of a group that fits the layout, or empty.
  auto group_in = [&](const std::vector<Roundel>& rs) {
    std::vector<Roundel> g;
    for (int i : layout_group(rs)) g.push_back(rs[static_cast<std::size_t>(i)]);
    return g;
  };
  std::vector<Roundel> group = group_in(pool);
  found_by_ = group.empty() ? "" : "threshold";
  // The whole search on a first frame, after a pose, and every few frames of a loss.
  const bool full = params_.full_search_every <= 1 || lost_streak_ % params_.full_search_every == 0;
  if (group.empty() && full) {
    // Not the plate at this threshold: more passes over the frame.
    obs.full_search = true;
    std::vector<int> tried = detector_.stats().thresholds;
    if (tried.empty()) {  // tracking windows only: the whole image at the same threshold first
      const auto found = detector_.detect_at(gray, detector_.threshold(), m + 8);
      merge(pool, found);
      group = group_in(found);
      if (!group.empty()) found_by_ = "threshold";
      ++passes_;
      tried.push_back(detector_.threshold());
    }
    auto untried = [&](int t) {
      for (int u : tried)
        if (std::abs(u - t) < params_.threshold_spacing) return false;
      return t >= 8 && t <= 248;
    };
    static const int ladder[] = {128, 64, 192, 96, 160, 40, 224, 112, 144, 80, 176, 208, 56, 24};
    std::size_t next_ladder = 0;
    bool from_levels = true;
    const int otsu = RoundelDetector::otsu_threshold(gray);
    bool otsu_done = !untried(otsu);
    while (group.empty() && passes_ < params_.max_passes) {
      int t = -1;
      const char* rule = "otsu";
      if (!otsu_done) {
        t = otsu;
        otsu_done = true;
      } else {
        // Alternately the middle of a ring found so far (the best first:
        // the plate's rings share their levels) and the next ladder step.
        rule = "levels";
        if (from_levels) {
          std::vector<const Roundel*> by_score;
          for (const auto& r : pool) by_score.push_back(&r);
          std::sort(by_score.begin(), by_score.end(), [](const Roundel* a, const Roundel* b) { return a->score > b->score; });
          for (const Roundel* r : by_score)
            if (untried(mid_level(*r))) {
              t = mid_level(*r);
              break;
            }
        }
        from_levels = !from_levels;
        if (t < 0) {
          while (next_ladder < std::size(ladder) && !untried(ladder[next_ladder])) ++next_ladder;
          if (next_ladder == std::size(ladder)) break;
          t = ladder[next_ladder++];
          rule = "ladder";
        }
      }
      tried.push_back(t);
      ++passes_;
      const auto found = detector_.detect_at(gray, t, m + 8);
      merge(pool, found);
      group = group_in(found);
      if (!group.empty()) found_by_ = rule;
    }
    if (group.empty()) {
      // The plate's roundels seen at different thresholds, then the layout's
      // window for a fourth.
      std::sort(pool.begin(), pool.end(), [](const Roundel& a, const Roundel& b) { return a.score > b.score; });
      if (pool.size() > 20) pool.resize(20);
      group = group_in(pool);
      if (!group.empty()) found_by_ = "union";
      if (group.empty() && complete(gray, pool)) {
        group = group_in(pool);
        if (!group.empty()) found_by_ = "completion";
      }
    }
  }
  // The group that fits the layout first (the tracker tries the best
  // candidates), then the rest by score.
  std::vector<Roundel> ordered = group;
  std::sort(pool.begin(), pool.end(), [](const Roundel& a, const Roundel& b) { return a.score > b.score; });
  merge(ordered, pool);
  for (const auto& r : ordered) obs.markers.push_back({{r.u, r.v}, r.semi_major, r.semi_minor, r.angle, r.score});
  last_ = ordered;
  const std::string passes = std::to_string(passes_) + (passes_ == 1 ? " pass" : " passes");
  if (obs.markers.size() < m)
    obs.failure = std::to_string(obs.markers.size()) + " of " + std::to_string(m) + " roundels found (" + passes + ")";
  else if (group.empty())
    obs.failure = "no " + std::to_string(m) + " of the " + std::to_string(obs.markers.size()) + " roundels found fit the layout (" + passes + ")";
  return obs;
}

void RoundelPlateDetector::feedback(bool success, const PlateObservation& used) {
  lost_streak_ = success ? 0 : lost_streak_ + 1;
  // Threshold from the roundels that made the pose.
  std::vector<Roundel> rs;
  for (const auto& m : used.markers)
    for (const auto& r : last_)
      if (std::abs(r.u - m.centre.x) < 1e-9 && std::abs(r.v - m.centre.y) < 1e-9) rs.push_back(r);
  detector_.feedback(success, rs);
}

}  // namespace vsgrasp::hand
