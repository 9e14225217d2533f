#include "vsgrasp/viewer/status_panel.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

namespace vsgrasp::viewer {

namespace {
const cv::Scalar kWhite(235, 235, 235), kGreen(80, 230, 80), kOrange(0, 165, 255), kRed(70, 70, 255), kGrey(170, 170, 170);

cv::Scalar status_colour(int8_t s) {
  return s == tracked_pose_t::STATUS_TRACKING ? kGreen : s == tracked_pose_t::STATUS_INITIALISING ? kOrange : kRed;
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::string tracker_text(const char* what, const std::optional<tracked_pose_t>& p, bool object) {
  if (!p) return std::string(what) + " -";
  std::string s = std::string(what) + " " + tracked_status_name(p->status);
  if (p->status == tracked_pose_t::STATUS_LOST) {
    if (!p->reason.empty()) s += " (" + p->reason.substr(0, 40) + ")";
    return s;
  }
  if (object)
    s += fmt(" proj %.1f deg", p->reprojection_error) + " " + std::to_string(p->nfeatures_edge) + "e+" + std::to_string(p->nfeatures_klt) + "k";
  else
    s += fmt(" %.2f px", p->reprojection_error) + " " + std::to_string(p->nmarkers) + " markers";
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
  std::string head = fmt("t %.3f s", static_cast<double>(f.utime) * 1e-6);
  out.push_back({head, kWhite});
  out.push_back({tracker_text("OBJECT", f.object, true), f.object ? status_colour(f.object->status) : kGrey});
  out.push_back({tracker_text("HAND", f.hand, false), f.hand ? status_colour(f.hand->status) : kGrey});
  if (f.servo) {
    const servo_status_t& s = *f.servo;
    std::string t = "SERVO " + (s.state_name.empty() ? std::to_string(s.state) : s.state_name) + " stage " +
                    servo_stage_name(s.stage) + fmt(" |e| %.1f mm", s.error_translation * 1000) +
                    fmt(" %.1f deg", s.error_rotation * 180 / M_PI) + fmt(" gain %.3f", s.gain) +
                    " it " + std::to_string(s.iteration);
    if (!f.servo_exact) t += fmt(" (%.0f ms before)", static_cast<double>(f.utime - s.source_utime) * 1e-3);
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
