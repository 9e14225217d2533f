#include "vsgrasp/object_tracker/far_texture.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vsgrasp::object {

namespace {
// Sums over rectangles from integral images (CV_64F, one row and column larger).
struct Sums {
  cv::Mat xx, yy, xy, g;
  double at(const cv::Mat& s, int x0, int y0, int x1, int y1) const {
    return s.at<double>(y1, x1) - s.at<double>(y0, x1) - s.at<double>(y1, x0) + s.at<double>(y0, x0);
  }
};

// The structure tensor's eigenvalues of sums a = sum gx^2, b = sum gy^2, c = sum gx gy.
void eigen(double a, double b, double c, double* l1, double* l2) {
  const double m = 0.5 * (a + b), d = std::sqrt(0.25 * (a - b) * (a - b) + c * c);
  *l1 = m + d;
  *l2 = std::max(0.0, m - d);
}
}  // namespace

std::vector<FarTextureCandidate> find_far_texture(const cv::Mat& I, const FarTextureParams& p, int max_candidates) {
  std::vector<FarTextureCandidate> out;
  if (I.empty() || I.type() != CV_8UC1 || !(p.scale_step > 1) || !(p.object_width > 0) || !(p.object_height > 0)) return out;
  cv::Mat f, gx, gy;
  I.convertTo(f, CV_32F);
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  // The texture map: the structure tensor's smaller eigenvalue over a small
  // neighbourhood, per the local mean grey level squared (the light's
  // intensity cancels), saturated (t / (t + k)) so that a single corner
  // does not outweigh a textured area.
  const cv::Size nb(p.tensor_px, p.tensor_px);
  cv::Mat a, b, c, mean;
  cv::boxFilter(gx.mul(gx), a, CV_32F, nb);
  cv::boxFilter(gy.mul(gy), b, CV_32F, nb);
  cv::boxFilter(gx.mul(gy), c, CV_32F, nb);
  cv::boxFilter(f, mean, CV_32F, cv::Size(2 * p.tensor_px + 1, 2 * p.tensor_px + 1));
  cv::Mat T(I.size(), CV_32F);
  for (int y = 0; y < I.rows; ++y) {
    const float *pa = a.ptr<float>(y), *pb = b.ptr<float>(y), *pc = c.ptr<float>(y), *pm = mean.ptr<float>(y);
    float* pt = T.ptr<float>(y);
    for (int x = 0; x < I.cols; ++x) {
      const float m = 0.5f * (pa[x] + pb[x]), d = std::sqrt(0.25f * (pa[x] - pb[x]) * (pa[x] - pb[x]) + pc[x] * pc[x]);
      const float mu = std::max(pm[x], 8.0f);
      const float t = std::max(0.0f, m - d) / (mu * mu);
      pt[x] = t / (t + static_cast<float>(p.saturation));
    }
  }
  cv::Mat S;
  cv::integral(T, S, CV_64F);
  auto sum = [&](int x0, int y0, int x1, int y1) {
    return S.at<double>(y1, x1) - S.at<double>(y0, x1) - S.at<double>(y1, x0) + S.at<double>(y0, x0);
  };
  const double aspect = p.object_width / p.object_height;
  std::vector<FarTextureCandidate> all;
  for (double h = p.min_height_px; h <= p.max_height_px; h *= p.scale_step) {
    const int wh = static_cast<int>(std::lround(h)), ww = std::max(4, static_cast<int>(std::lround(h * aspect)));
    const int r = std::max(2, static_cast<int>(std::lround(p.ring * ww)));
    const int step = std::max(1, static_cast<int>(std::lround(p.stride * ww)));
    for (int y0 = r; y0 + wh + r <= I.rows; y0 += step)
      for (int x0 = r; x0 + ww + r <= I.cols; x0 += step) {
        const int x1 = x0 + ww, y1 = y0 + wh;
        const double area = static_cast<double>(ww) * wh;
        const double inside = sum(x0, y0, x1, y1) / area;
        if (inside < p.min_inside) continue;
        const double ring_area = static_cast<double>(ww + 2 * r) * (wh + 2 * r) - area;
        const double ring = (sum(x0 - r, y0 - r, x1 + r, y1 + r) - inside * area) / ring_area;
        const double score = (inside - ring) * std::pow(h / p.min_height_px, p.size_weight);
        if (score < p.min_score) continue;
        FarTextureCandidate k;
        k.box = cv::Rect2d(x0, y0, ww, wh);
        k.centre = cv::Point2d(x0 + 0.5 * ww, y0 + 0.5 * wh);
        k.score = score;
        k.inside = inside;
        k.ring = ring;
        all.push_back(k);
      }
  }
  std::sort(all.begin(), all.end(), [](const FarTextureCandidate& u, const FarTextureCandidate& v) { return u.score > v.score; });
  for (const FarTextureCandidate& k : all) {
    if (static_cast<int>(out.size()) >= max_candidates) break;
    bool overlaps = false;
    for (const FarTextureCandidate& o : out) overlaps = overlaps || (k.box & o.box).area() > 0;
    if (!overlaps) out.push_back(k);
  }
  return out;
}

}  // namespace vsgrasp::object
