#include "vsgrasp/viewer/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vsgrasp/viewer/status_panel.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::viewer {

namespace {
constexpr int kShift = 4;  // sub-pixel bits of the line drawing
constexpr double kScale = 1 << kShift;

cv::Point fixed(const cv::Point2d& p) {
  auto c = [](double v) { return static_cast<int>(std::lround(std::max(-1e5, std::min(1e5, v)) * kScale)); };
  return {c(p.x), c(p.y)};
}

void polyline(cv::Mat& img, const std::vector<cv::Point2d>& pts, const cv::Scalar& colour, int thickness, bool dashed) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    if (dashed && i % 2) continue;
    cv::line(img, fixed(pts[i]), fixed(pts[i + 1]), colour, thickness, cv::LINE_AA, kShift);
  }
}

bool drawable(const tracked_pose_t& p) {
  return p.status != tracked_pose_t::STATUS_LOST && is_valid_pose(p.pose);
}
}  // namespace

bool draw_model(cv::Mat& bgr, const Projector& cam, const CaoModel& model, const vpHomogeneousMatrix& cMo,
                const cv::Scalar& colour, int thickness, std::vector<cv::Point2d>* projected) {
  std::vector<cv::Point3d> cP;
  cP.reserve(model.points.size());
  for (const auto& p : model.points) cP.push_back(transform(cMo, p));
  // Hidden edges (every face they bound faces away from the camera) are not drawn.
  const cv::Point3d eye = transform(cMo.inverse(), {0, 0, 0});
  std::vector<char> visible(model.faces.size());
  for (std::size_t i = 0; i < model.faces.size(); ++i) visible[i] = face_visible(model, static_cast<int>(i), eye);
  bool any = false;
  for (std::size_t e = 0; e < model.edges.size(); ++e) {
    const auto& [a, b] = model.edges[e];
    const auto& faces = model.edge_faces[e];
    if (!faces.empty() && std::none_of(faces.begin(), faces.end(), [&](int f) { return visible[static_cast<std::size_t>(f)]; }))
      continue;
    for (const auto& run : cam.project_segment(cP[static_cast<std::size_t>(a)], cP[static_cast<std::size_t>(b)])) {
      polyline(bgr, run, colour, thickness, false);
      any = true;
    }
  }
  if (projected)
    for (const auto& p : cP)
      if (auto q = cam.project(p)) projected->push_back(*q);
  return any;
}

bool draw_axes(cv::Mat& bgr, const Projector& cam, const vpHomogeneousMatrix& cMf, double length, int thickness, bool dashed,
               const std::string& label, std::vector<cv::Point2d>* ends) {
  const cv::Point3d o = transform(cMf, {0, 0, 0});
  const cv::Point3d axes[3] = {transform(cMf, {length, 0, 0}), transform(cMf, {0, length, 0}), transform(cMf, {0, 0, length})};
  const cv::Scalar colours[3] = {cv::Scalar(40, 40, 255), cv::Scalar(40, 230, 40), cv::Scalar(255, 90, 30)};
  bool any = false;
  for (int i = 0; i < 3; ++i)
    for (const auto& run : cam.project_segment(o, axes[i], dashed ? 8 : 4)) {
      polyline(bgr, run, colours[i], thickness, dashed);
      any = true;
    }
  const auto po = cam.project(o);
  if (po && !label.empty())
    cv::putText(bgr, label, cv::Point(static_cast<int>(po->x) + 4, static_cast<int>(po->y) - 4), cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);
  if (ends && po) {
    ends->push_back(*po);
    for (const auto& a : axes)
      if (auto q = cam.project(a)) ends->push_back(*q);
  }
  return any;
}

int draw_markers(cv::Mat& bgr, const tracked_pose_t& pose) {
  int n = 0;
  const cv::Scalar colour(255, 255, 0);
  for (const auto& m : pose.markers) {
    if (!std::isfinite(m.u) || !std::isfinite(m.v) || std::abs(m.u) > 1e5 || std::abs(m.v) > 1e5) continue;
    const cv::Point2d c(m.u, m.v);
    if (m.semi_major > 0 && m.semi_minor > 0 && std::isfinite(m.semi_major) && std::isfinite(m.semi_minor) &&
        m.semi_major < 1e4) {
      const double angle = std::isfinite(m.angle) ? m.angle * 180 / M_PI : 0;
      cv::ellipse(bgr, fixed(c), cv::Size(static_cast<int>(m.semi_major * kScale), static_cast<int>(m.semi_minor * kScale)),
                  angle, 0, 360, colour, 1, cv::LINE_AA, kShift);
    } else {
      cv::drawMarker(bgr, cv::Point(static_cast<int>(std::lround(m.u)), static_cast<int>(std::lround(m.v))), colour,
                     cv::MARKER_CROSS, 8, 1);
    }
    if (m.id >= 0)
      cv::putText(bgr, std::to_string(m.id), cv::Point(static_cast<int>(m.u + m.semi_major) + 2, static_cast<int>(m.v) - 2),
                  cv::FONT_HERSHEY_SIMPLEX, 0.35, colour, 1, cv::LINE_AA);
    ++n;
  }
  return n;
}

cv::Mat draw_overlay(const PairedFrame& f, const OverlayOptions& o, OverlayReport* report) {
  OverlayReport local;
  OverlayReport& r = report ? *report : local;
  r = OverlayReport();
  cv::Mat out;
  if (f.image.channels() == 1)
    cv::cvtColor(f.image, out, cv::COLOR_GRAY2BGR);
  else
    out = f.image.clone();

  std::optional<Projector> cam;
  if (f.camera) {
    try {
      if (f.camera->width != out.cols || f.camera->height != out.rows)
        r.note = "camera info is for " + std::to_string(f.camera->width) + "x" + std::to_string(f.camera->height) + ", image " +
                 std::to_string(out.cols) + "x" + std::to_string(out.rows);
      else
        cam.emplace(*f.camera);
    } catch (const std::exception& e) {
      r.note = std::string("bad camera info: ") + e.what();
    }
  } else {
    r.note = "no camera info";
  }

  std::optional<vpHomogeneousMatrix> cMo, cMh;
  if (f.object && drawable(*f.object)) cMo = to_vp(f.object->pose);
  if (f.hand && drawable(*f.hand)) cMh = to_vp(f.hand->pose);

  if (cam) {
    if (cMo && o.model) {
      const cv::Scalar colour = f.object->status == tracked_pose_t::STATUS_TRACKING ? kTrackingColour : kInitialisingColour;
      r.box_drawn = draw_model(out, *cam, *o.model, *cMo, colour, 2, &r.box_points);
    }
    if (cMo && o.oMh_star) {
      const vpHomogeneousMatrix cMhs = *cMo * *o.oMh_star;
      r.desired_drawn = draw_axes(out, *cam, cMhs, o.axis_length, 1, true, "h*");
      if (cMh) {  // the remaining translation error, hand to desired hand
        const auto a = cam->project(transform(*cMh, {0, 0, 0})), b = cam->project(transform(cMhs, {0, 0, 0}));
        if (a && b) cv::line(out, fixed(*a), fixed(*b), cv::Scalar(0, 255, 255), 1, cv::LINE_AA, kShift);
      }
    }
    if (cMh) r.hand_axes_drawn = draw_axes(out, *cam, *cMh, o.axis_length, 2, false, "h", &r.hand_axes);
  }
  // Detections are pixels of this image: drawn even without a calibration or a pose.
  if (f.hand) r.markers_drawn = draw_markers(out, *f.hand);

  if (o.panel) {
    auto lines = panel_lines(f);
    if (!r.note.empty()) lines.push_back({r.note, cv::Scalar(70, 70, 255)});
    r.panel_height = draw_panel(out, lines);
  }
  return out;
}

}  // namespace vsgrasp::viewer
