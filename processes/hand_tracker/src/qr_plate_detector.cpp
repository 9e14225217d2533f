#include "vsgrasp/hand_tracker/qr_plate_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vsgrasp::hand {

QrPlateDetector::QrPlateDetector(const HandPlateLayout& layout) : layout_(layout) {
  // Modules per side of the plate's code, from the same encoding the simulator draws.
  cv::Mat code;
  cv::QRCodeEncoder::create()->encode(layout_.qr_text, code);
  modules_ = code.empty() ? 21 : cv::boundingRect(code < 128).width;
}

PlateObservation QrPlateDetector::detect(const cv::Mat& gray, const std::vector<cv::Point2d>& hints) {
  (void)hints;  // OpenCV's detector always searches the whole image
  PlateObservation obs;
  obs.full_search = true;
  std::vector<cv::Point2f> corners;
  bool ok = false;
  try {
    ok = qr_.detect(gray, corners) && corners.size() == 4;
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) {
    obs.failure = "no QR code found";
    return obs;
  }
  // Debian's OpenCV cannot decode (no quirc), so the code's orientation comes
  // from its finder patterns: three corners have one (dark centre, light ring
  // one module and a half out), the bottom-right corner has none.
  const double n = modules_;
  const std::vector<cv::Point2f> square = {{0, 0}, {float(n), 0}, {float(n), float(n)}, {0, float(n)}};
  const cv::Mat H = cv::getPerspectiveTransform(square, corners);
  auto sample = [&](double x, double y) {
    std::vector<cv::Point2f> in = {{float(x), float(y)}}, out;
    cv::perspectiveTransform(in, out, H);
    const int u = std::clamp(static_cast<int>(std::lround(out[0].x)), 0, gray.cols - 1);
    const int v = std::clamp(static_cast<int>(std::lround(out[0].y)), 0, gray.rows - 1);
    return static_cast<double>(gray.at<uint8_t>(v, u));
  };
  double score[4];
  for (int k = 0; k < 4; ++k) {
    const double cx = k == 0 || k == 3 ? 3.5 : n - 3.5, cy = k < 2 ? 3.5 : n - 3.5;
    double ring = 0;
    for (int a = 0; a < 8; ++a) ring += sample(cx + 2.0 * std::cos(a * M_PI / 4), cy + 2.0 * std::sin(a * M_PI / 4)) / 8;
    score[k] = ring - sample(cx, cy);
  }
  const int br = static_cast<int>(std::min_element(score, score + 4) - score);
  // Rotate so that the corner without a finder is the third (bottom-right).
  std::vector<cv::Point2f> ordered(4);
  for (int i = 0; i < 4; ++i) ordered[static_cast<std::size_t>(i)] = corners[static_cast<std::size_t>((br + 2 + i) % 4)];
  cv::cornerSubPix(gray, ordered, cv::Size(3, 3), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 20, 0.01));
  for (const auto& c : ordered) obs.markers.push_back({{c.x, c.y}, 0, 0, 0, 1.0});
  obs.identified = true;
  return obs;
}

}  // namespace vsgrasp::hand
