#include "vsgrasp/viewer/status_panel.hpp"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vsgrasp::viewer {

namespace {
const cv::Scalar kWhite(235, 235, 235), kGreen(80, 230, 80), kOrange(0, 165, 255), kRed(70, 70, 255), kGrey(170, 170, 170);

cv::Scalar status_colour(int8_t s) {
  return s == tracked_pose_t::STATUS_TRACKING ? kGreen : s == tracked_pose_t::STATUS_INITIALISING ? kOrange : kRed;
}

std::string tracker_text(const char* what, const std::optional<tracked_pose_t>& p, bool object) {
  if (!p) return std::string(what) + " -";
  std::string s = std::string(what) + " " + tracked_status_name(p->status);
  if (p->status == tracked_pose_t::STATUS_LOST) {
    if (!p->reason.empty()) s += " (" + p->reason.substr(0, 40) + ")";
    return s;
  }
  if (object)
    s += fmt::format(" proj {:.1f} deg {}e+{}k", p->reprojection_error, p->nfeatures_edge, p->nfeatures_klt);
  else
    s += fmt::format(" {:.2f} px {} markers", p->reprojection_error, p->nmarkers);
  return s;
}
}  // namespace

std::string tracked_status_name(int8_t status) {
  switch (status) {
    case tracked_pose_t::STATUS_LOST: return "LOST";
    case tracked_pose_t::STATUS_TRACKING: return "TRACKING";
    case tracked_pose_t::STATUS_INITIALISING: return "INITIALISING";
  }
  return std::to_string(status);
}

std::string servo_stage_name(int8_t stage) {
  switch (stage) {
    case servo_status_t::STAGE_NONE: return "NONE";
    case servo_status_t::STAGE_BASE: return "BASE";
    case servo_status_t::STAGE_ARM: return "ARM";
  }
  return std::to_string(stage);
}

std::vector<PanelLine> panel_lines(const PairedFrame& f) {
  std::vector<PanelLine> out;
  std::string head = fmt::format("t {:.3f} s", static_cast<double>(f.utime) * 1e-6);
  out.push_back({head, kWhite});
  out.push_back({tracker_text("OBJECT", f.object, true), f.object ? status_colour(f.object->status) : kGrey});
  out.push_back({tracker_text("HAND", f.hand, false), f.hand ? status_colour(f.hand->status) : kGrey});
  if (f.servo) {
    const servo_status_t& s = *f.servo;
    std::string t = fmt::format("SERVO {} stage {} |e| {:.1f} mm {:.1f} deg gain {:.3f} it {}",
                                s.state_name.empty() ? std::to_string(s.state) : s.state_name,
                                servo_stage_name(s.stage), s.error_translation * 1000, s.error_rotation * 180 / M_PI,
                                s.gain, s.iteration);
    if (!f.servo_exact) t += fmt::format(" ({:.0f} ms before)", static_cast<double>(f.utime - s.source_utime) * 1e-3);
    const bool bad = s.state == servo_status_t::STATE_FAILED || s.state == servo_status_t::STATE_STOPPED;
    out.push_back({t, bad ? kRed : kWhite});
    if (bad && !s.failure_reason.empty()) out.push_back({"  " + s.failure_reason.substr(0, 70), kRed});
  }
  return out;
}

int draw_panel(cv::Mat& bgr, const std::vector<PanelLine>& lines) {
  if (lines.empty() || bgr.empty()) return 0;
  const double scale = bgr.cols >= 600 ? 0.45 : 0.35;
  const int step = bgr.cols >= 600 ? 16 : 13;
  const int h = std::min(bgr.rows, static_cast<int>(lines.size()) * step + 6);
  cv::Mat band = bgr(cv::Rect(0, 0, bgr.cols, h));
  band *= 0.35;  // darken, keep a hint of the image
  for (std::size_t i = 0; i < lines.size(); ++i)
    cv::putText(bgr, lines[i].text, cv::Point(5, static_cast<int>(i + 1) * step), cv::FONT_HERSHEY_SIMPLEX, scale,
                lines[i].colour, 1, cv::LINE_AA);
  return h;
}

}  // namespace vsgrasp::viewer
