#include "vsgrasp/hand_tracker/roundel_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vsgrasp::hand {

RoundelDetector::RoundelDetector(const RoundelParams& p) : params_(p), threshold_(p.initial_threshold) {}

RoundelDetector::Segment RoundelDetector::fill(int start, bool want_black, uint32_t id, long cap, const cv::Rect& bounds) {
  // Scan-line flood fill: whole runs of a row at a time, their sums in closed
  // form, so a large dark background costs a few nanoseconds per pixel.
  Segment s;
  const int sx0 = start % width_, sy0 = start / width_;
  s.x0 = s.x1 = sx0;
  s.y0 = s.y1 = sy0;
  const int bx0 = bounds.x, bx1 = bounds.x + bounds.width - 1, by0 = bounds.y, by1 = bounds.y + bounds.height - 1;
  auto same = [&](int idx) { return mark_[static_cast<std::size_t>(idx)] < frame_base_ && black(idx) == want_black; };
  stack_.clear();
  stack_.push_back(start);
  while (!stack_.empty()) {
    const int seed = stack_.back();
    stack_.pop_back();
    if (!same(seed)) continue;
    const int y = seed / width_, row = y * width_;
    int xl = seed - row, xr = xl;
    while (xl - 1 >= bx0 && same(row + xl - 1)) --xl;
    while (xr + 1 <= bx1 && same(row + xr + 1)) ++xr;
    // The run [xl, xr] of row y.
    long isum = 0;
    uint32_t* m = &mark_[static_cast<std::size_t>(row + xl)];
    const uint8_t* d = data_ + row + xl;
    for (int x = xl; x <= xr; ++x, ++m, ++d) {
      *m = id;
      isum += *d;
    }
    const double n = xr - xl + 1, sumx = 0.5 * (xl + xr) * n;
    const double sumxx = (static_cast<double>(xr) * (xr + 1) * (2.0 * xr + 1) - static_cast<double>(xl - 1) * xl * (2.0 * xl - 1)) / 6.0;
    s.n += static_cast<long>(n);
    s.sx += sumx;
    s.sy += n * y;
    s.sxx += sumxx;
    s.syy += n * y * static_cast<double>(y);
    s.sxy += sumx * y;
    s.si += static_cast<double>(isum);
    stats_.pixels_tested += static_cast<long>(n) + 2;
    s.x0 = std::min(s.x0, xl);
    s.x1 = std::max(s.x1, xr);
    s.y0 = std::min(s.y0, y);
    s.y1 = std::max(s.y1, y);
    if (xl == 0 || xr == width_ - 1 || y == 0 || y == height_ - 1) s.clipped = true;
    if ((xl == bx0 && xl > 0 && same(row + xl - 1)) || (xr == bx1 && xr < width_ - 1 && same(row + xr + 1))) s.clipped = true;
    if (cap > 0 && s.n > cap) s.clipped = true;  // keep filling: it is seen once, but is no candidate
    // Seeds in the rows above and below: one per run of matching pixels.
    for (int ny : {y - 1, y + 1}) {
      if (ny < 0 || ny >= height_) continue;
      if (ny < by0 || ny > by1) {
        for (int x = xl; x <= xr; ++x)
          if (same(ny * width_ + x)) {
            s.clipped = true;
            break;
          }
        continue;
      }
      const int nrow = ny * width_;
      bool in_run = false;
      for (int x = std::max(bx0, xl - 1); x <= std::min(bx1, xr + 1); ++x) {
        const bool ok = same(nrow + x);
        if (ok && !in_run) stack_.push_back(nrow + x);
        in_run = ok;
      }
    }
  }
  ++stats_.segments;
  return s;
}

RoundelDetector::Verdict RoundelDetector::test_candidate(int idx, Roundel* out) {
  const cv::Rect image(0, 0, width_, height_);
  const long max_ring = static_cast<long>(params_.max_ring_fraction * width_ * height_);
  const Segment ring = fill(idx, true, next_id_++, max_ring, image);
  if (ring.clipped) return Verdict::clipped;
  if (ring.n < params_.min_ring_pixels) return Verdict::small;
  const double cx = ring.sx / ring.n, cy = ring.sy / ring.n;
  const int ci = static_cast<int>(std::lround(cy)) * width_ + static_cast<int>(std::lround(cx));
  if (mark_[static_cast<std::size_t>(ci)] >= frame_base_) return Verdict::filled;  // centre already taken (part of the ring?)
  ++stats_.pixels_tested;
  if (black(ci)) return Verdict::filled;  // a filled blob, not a ring
  // The disc must stay inside the ring's bounding box.
  const cv::Rect box(ring.x0, ring.y0, ring.x1 - ring.x0 + 1, ring.y1 - ring.y0 + 1);
  const Segment disc = fill(ci, false, next_id_++, ring.n * 4, box);
  if (disc.clipped || disc.n < 2) return Verdict::open_disc;

  // Concentricity.
  const double dx = disc.sx / disc.n, dy = disc.sy / disc.n;
  // Ellipse of the whole roundel (ring + disc) from the pixel covariance.
  const double n = static_cast<double>(ring.n + disc.n);
  const double mx = (ring.sx + disc.sx) / n, my = (ring.sy + disc.sy) / n;
  const double cxx = (ring.sxx + disc.sxx) / n - mx * mx, cyy = (ring.syy + disc.syy) / n - my * my,
               cxy = (ring.sxy + disc.sxy) / n - mx * my;
  const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
  const double disc_root = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l1 = tr / 2 + disc_root, l2 = tr / 2 - disc_root;
  if (l2 <= 0) return Verdict::round;
  // A uniform ellipse with semi-axes a, b has covariance eigenvalues a^2/4, b^2/4.
  const double a = 2 * std::sqrt(l1), b = 2 * std::sqrt(l2);
  const double centre_tol = 1.0 + params_.concentricity * b;
  if (std::hypot(dx - cx, dy - cy) > centre_tol) return Verdict::concentric;
  // Roundness: the pixels fill the fitted ellipse.
  const double area = M_PI * a * b;
  const double rho2 = params_.inner_to_outer * params_.inner_to_outer;
  const double fill_err = std::abs(n / area - 1.0);
  if (fill_err > params_.roundness_tolerance) return Verdict::round;
  // Disc-to-ring ratio of the layout (thresholding blurs it: generous).
  const double expected = rho2 / (1 - rho2), measured = static_cast<double>(disc.n) / ring.n;
  const double ratio = measured / expected, ratio_err = std::abs(std::log(ratio));
  if (ratio < params_.ratio_min || ratio > params_.ratio_max) return Verdict::ratio;

  // Sub-pixel centre: the centroid of the ring's darkness, each pixel of a
  // band around the fitted ellipse weighted by how black it is between the
  // disc's white and the ring's black (anti-aliased edges count in part).
  const double black_level = ring.si / ring.n, white_level = disc.si / disc.n;
  double wx = mx, wy = my;
  if (white_level - black_level > 10) {
    const double ca = std::cos(0.5 * std::atan2(2 * cxy, cxx - cyy)), sa = std::sin(0.5 * std::atan2(2 * cxy, cxx - cyy));
    const double ao = a + 1.5, bo = b + 1.5;
    const int x0 = std::max(0, static_cast<int>(std::floor(mx - ao))), x1 = std::min(width_ - 1, static_cast<int>(std::ceil(mx + ao)));
    const int y0 = std::max(0, static_cast<int>(std::floor(my - ao))), y1 = std::min(height_ - 1, static_cast<int>(std::ceil(my + ao)));
    double sw = 0, swx = 0, swy = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double ex = (x - mx) * ca + (y - my) * sa, ey = -(x - mx) * sa + (y - my) * ca;
        if ((ex * ex) / (ao * ao) + (ey * ey) / (bo * bo) > 1.0) continue;
        const double w = std::clamp((white_level - data_[y * width_ + x]) / (white_level - black_level), 0.0, 1.0);
        sw += w;
        swx += w * x;
        swy += w * y;
      }
    if (sw > 0) {
      wx = swx / sw;
      wy = swy / sw;
    }
  }
  out->u = wx;
  out->v = wy;
  out->semi_major = a;
  out->semi_minor = b;
  out->angle = 0.5 * std::atan2(2 * cxy, cxx - cyy);
  out->ring_pixels = static_cast<int>(ring.n);
  out->disc_pixels = static_cast<int>(disc.n);
  out->black = black_level;
  out->white = white_level;
  out->score = std::max(0.0, 1.0 - fill_err - 0.3 * ratio_err);
  return Verdict::roundel;
}

void RoundelDetector::scan(const cv::Rect& area, std::size_t wanted, std::vector<Roundel>& found) {
  for (int y = area.y; y < area.y + area.height; ++y) {
    const int row = y * width_;
    for (int x = area.x; x < area.x + area.width; ++x) {
      const int idx = row + x;
      if (mark_[static_cast<std::size_t>(idx)] >= frame_base_) continue;
      ++stats_.pixels_tested;
      if (!black(idx)) continue;
      Roundel r;
      if (test_candidate(idx, &r) == Verdict::roundel) {
        found.push_back(r);
        if (found.size() >= wanted) return;
      }
    }
  }
}

std::vector<Roundel> RoundelDetector::detect(const cv::Mat& gray, std::size_t wanted, const std::vector<cv::Point2d>& hints,
                                             bool full_search_if_missing) {
  stats_ = DetectorStats();
  begin_pass(gray);
  std::vector<Roundel> found;
  const cv::Rect image(0, 0, width_, height_);
  // Tracking: for each last centre not yet matched by a roundel found, scan a
  // window around it starting at the centre itself (inside the white disc,
  // so the ring is the first black met).
  const double gate = std::max(3.0, 0.5 * last_diameter_);
  for (const auto& h : hints) {
    if (found.size() >= wanted) break;
    bool matched = false;
    for (const auto& r : found) matched = matched || std::hypot(r.u - h.x, r.v - h.y) < gate;
    if (matched) continue;
    const double half = std::max(12.0, params_.window_scale * last_diameter_);
    const cv::Rect win = cv::Rect(static_cast<int>(h.x - half), static_cast<int>(h.y - half), static_cast<int>(2 * half),
                                  static_cast<int>(2 * half)) & image;
    if (win.empty()) continue;
    const int hx = std::clamp(static_cast<int>(std::lround(h.x)), win.x, win.x + win.width - 1);
    const int hy = std::clamp(static_cast<int>(std::lround(h.y)), win.y, win.y + win.height - 1);
    const std::size_t before = found.size();
    scan(cv::Rect(hx, hy, win.x + win.width - hx, 1), before + 1, found);  // rest of the centre's row
    if (found.size() == before) scan(cv::Rect(win.x, hy + 1, win.width, win.y + win.height - hy - 1), before + 1, found);
    if (found.size() == before) scan(cv::Rect(win.x, win.y, win.width, hy - win.y + 1), before + 1, found);
  }
  if (found.size() < wanted && (hints.empty() || full_search_if_missing)) {
    stats_.full_search = true;
    // The whole image; what is left of a candidate search costs nothing twice.
    stats_.thresholds.push_back(threshold_);
    scan(image, wanted + 8, found);  // a few spare candidates for identification
    if (found.size() < wanted) {
      // Lost with this threshold: one more try in the same frame with the
      // image's own (Otsu) threshold, from a subsampled histogram.
      const int otsu = otsu_threshold(gray);
      if (std::abs(otsu - threshold_) > 12) {
        threshold_ = otsu;
        frame_base_ = next_id_;
        found.clear();
        stats_.thresholds.push_back(threshold_);
        scan(image, wanted + 8, found);
      }
    }
  }
  std::sort(found.begin(), found.end(), [](const Roundel& a, const Roundel& b) { return a.score > b.score; });
  return found;
}

std::string RoundelDetector::explain(const cv::Mat& gray, int threshold, const cv::Point2d& centre, double radius) {
  begin_pass(gray);
  const int keep = threshold_;
  threshold_ = threshold;
  // The first black pixel met going right from the centre, then left.
  const int y = static_cast<int>(std::lround(centre.y));
  std::string v = "no black";
  bool met = false;
  if (y >= 0 && y < height_)
    for (int dir : {1, -1})
      for (int k = 0; !met && k <= static_cast<int>(radius) + 2; ++k) {
        const int x = static_cast<int>(std::lround(centre.x)) + dir * k;
        if (x < 0 || x >= width_) break;
        if (!black(y * width_ + x)) continue;
        Roundel r;
        static const char* names[] = {"roundel", "clipped", "small", "filled", "open disc", "concentric", "round", "ratio"};
        v = names[static_cast<int>(test_candidate(y * width_ + x, &r))];
        if (v == "roundel") {
          char buf[160];
          std::snprintf(buf, sizeof buf, "roundel (%.1f, %.1f) %.1f x %.1f ring %d disc %d", r.u, r.v, r.semi_major, r.semi_minor,
                        r.ring_pixels, r.disc_pixels);
          v = buf;
        }
        met = true;
      }
  threshold_ = keep;
  return v;
}

void RoundelDetector::begin_pass(const cv::Mat& gray) {
  CV_Assert(gray.type() == CV_8UC1 && gray.isContinuous());
  data_ = gray.data;
  if (gray.cols != width_ || gray.rows != height_) {
    width_ = gray.cols;
    height_ = gray.rows;
    mark_.assign(static_cast<std::size_t>(width_) * height_, 0);
    next_id_ = frame_base_ = 1;
  }
  if (next_id_ > 0xF0000000u) {  // ids about to wrap: clear once in a long while
    std::fill(mark_.begin(), mark_.end(), 0);
    next_id_ = 1;
  }
  frame_base_ = next_id_;  // everything marked before is from older frames (or passes)
}

std::vector<Roundel> RoundelDetector::detect_at(const cv::Mat& gray, int threshold, std::size_t max_found, const cv::Rect& area) {
  begin_pass(gray);
  const int keep = threshold_;
  threshold_ = std::clamp(threshold, 1, 255);
  std::vector<Roundel> found;
  const cv::Rect a = area.area() > 0 ? area & cv::Rect(0, 0, width_, height_) : cv::Rect(0, 0, width_, height_);
  stats_.thresholds.push_back(threshold_);
  if (a.area() > 0) scan(a, max_found, found);
  threshold_ = keep;
  std::sort(found.begin(), found.end(), [](const Roundel& x, const Roundel& y) { return x.score > y.score; });
  return found;
}

int RoundelDetector::otsu_threshold(const cv::Mat& gray) {
  long hist[256] = {0};
  long total = 0;
  for (int y = 0; y < gray.rows; y += 4) {
    const uint8_t* r = gray.ptr(y);
    for (int x = 0; x < gray.cols; x += 4, ++total) ++hist[r[x]];
  }
  double sum = 0;
  for (int i = 0; i < 256; ++i) sum += static_cast<double>(i) * hist[i];
  double sum_b = 0, best = -1;
  long w_b = 0;
  int t = 128;
  for (int i = 0; i < 256; ++i) {
    w_b += hist[i];
    if (w_b == 0) continue;
    const long w_f = total - w_b;
    if (w_f == 0) break;
    sum_b += static_cast<double>(i) * hist[i];
    const double m_b = sum_b / w_b, m_f = (sum - sum_b) / w_f;
    const double between = static_cast<double>(w_b) * w_f * (m_b - m_f) * (m_b - m_f);
    if (between > best) {
      best = between;
      t = i + 1;
    }
  }
  return std::clamp(t, 8, 248);
}

void RoundelDetector::feedback(bool success, const std::vector<Roundel>& used) {
  if (success && !used.empty()) {
    double level = 0;
    double d = 0;
    for (const auto& r : used) {
      level += (r.black + r.white) / 2;
      d = std::max(d, 2 * r.semi_major);
    }
    last_diameter_ = d;
    threshold_ = std::clamp(static_cast<int>(std::lround(level / used.size())), 16, 240);
    failures_ = 0;
    return;
  }
  // Binary subdivision of the grey range: 128, 64, 192, 32, 96, 160, 224, ...
  ++failures_;
  int k = failures_, level = 1;
  while (k >= level) {
    k -= level;
    level *= 2;
  }
  const int step = 256 / (2 * level);
  threshold_ = std::clamp(step * (2 * k + 1), 8, 248);
}

}  // namespace vsgrasp::hand
