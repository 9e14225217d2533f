#include "vsgrasp/hand_tracker/hand_tracker.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/ellipse_of_points.hpp"
#include "vsgrasp/vision/image_convert.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::hand {


HandTracker::HandTracker(const HandPlateLayout& layout, const HandTrackerParams& params)
    : layout_(layout),
      params_(params),
      detector_(make_plate_detector(params.detector, layout)),
      object_(detector_->object_points()),
      fit_(object_) {
  mMh_ = to_vp(to_pose(layout_.mMh));
}

void HandTracker::set_camera(const camera_info_t& info) {
  validate_camera_info(info);
  estimator_.set_camera(info);
  camera_ = info;
  have_camera_ = true;
}

void HandTracker::drop_track() {
  last_pose_.reset();
  last_centres_.clear();
}

void HandTracker::reset() {
  drop_track();
  detector_->reset();
}

tracked_pose_t HandTracker::lost(int64_t source_utime, const std::string& reason, const PlateObservation* obs) {
  drop_track();
  tracked_pose_t m;
  m.utime = 0;
  m.source_utime = source_utime;
  m.status = tracked_pose_t::STATUS_LOST;
  m.reason = reason;
  m.parent_frame = "c";
  m.child_frame = "h";
  m.pose = identity_pose();
  m.reprojection_error = 0;
  m.nfeatures = m.nfeatures_edge = m.nfeatures_klt = 0;
  m.processing_us = 0;
  m.detector = detector_->name();
  if (obs)
    for (const auto& c : obs->markers) {
      marker_detection_t d;
      d.id = -1;
      d.u = c.centre.x;
      d.v = c.centre.y;
      d.semi_major = c.semi_major;
      d.semi_minor = c.semi_minor;
      d.angle = c.angle;
      d.score = c.score;
      m.markers.push_back(d);
    }
  m.nmarkers = static_cast<int32_t>(m.markers.size());
  return m;
}

bool HandTracker::identify_from_last(const PlateObservation& obs, std::vector<cv::Point2d>& ordered, PoseResult& pose) {
  if (!last_pose_ || last_centres_.size() != object_.size()) return false;
  // Each layout marker takes the candidate nearest to where it was, within
  // half the distance to the nearest other marker.
  ordered.assign(object_.size(), {});
  std::vector<bool> taken(obs.markers.size(), false);
  for (std::size_t i = 0; i < object_.size(); ++i) {
    double gate = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < object_.size(); ++j)
      if (j != i) gate = std::min(gate, 0.5 * cv::norm(last_centres_[i] - last_centres_[j]));
    int best = -1;
    double best_d = gate;
    for (std::size_t k = 0; k < obs.markers.size(); ++k) {
      const double d = cv::norm(obs.markers[k].centre - last_centres_[i]);
      if (!taken[k] && d < best_d) {
        best_d = d;
        best = static_cast<int>(k);
      }
    }
    if (best < 0) return false;
    taken[static_cast<std::size_t>(best)] = true;
    ordered[i] = obs.markers[static_cast<std::size_t>(best)].centre;
  }
  return solve(ordered, pose, true);
}

bool HandTracker::ellipses_agree(const PlateObservation& obs, const std::vector<cv::Point2d>& ordered,
                                 const vpHomogeneousMatrix& cMm) {
  if (std::string(detector_->name()) != "roundel" || params_.ellipse_tolerance <= 0) return true;
  const int n = 16;
  for (std::size_t i = 0; i < ordered.size() && i < object_.size(); ++i) {
    const MarkerCandidate* c = nullptr;
    for (const auto& m : obs.markers)
      if (m.centre == ordered[i]) c = &m;
    if (!c) continue;
    // The outer circle's image, from its rim projected with the pose.
    std::vector<Eigen::Vector3d> rim;
    const double r = layout_.outer_diameter / 2;
    for (int k = 0; k < n; ++k) rim.push_back(object_[i] + Eigen::Vector3d(r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n), 0));
    const EllipseAxes axes = ellipse_of_rim_points(estimator_.project(rim, cMm));
    const double a = axes.semi_major, b = axes.semi_minor;
    const double tol_a = params_.ellipse_tolerance * a + 1.5, tol_b = params_.ellipse_tolerance * b + 1.5;
    if (std::abs(c->semi_major - a) > tol_a || std::abs(c->semi_minor - b) > tol_b) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "roundel %zu is %.1f x %.1f px, the pose predicts %.1f x %.1f px", i, c->semi_major,
                    c->semi_minor, a, b);
      why_ = buf;
      return false;
    }
  }
  return true;
}

bool HandTracker::choose(const PlanarSolutions& both, PoseResult& pose) {
  const PoseResult& A = both.best;
  const PoseResult& B = both.second;
  if (!B.ok || both.separation_rad < params_.harmless_separation_deg * M_PI / 180 || A.rms_px > params_.max_reprojection_px) {
    // One solution, two the servo cannot tell apart, or none that explains
    // the image (the caller refuses it for its residual).
    pose = A;
    return true;
  }
  const double ratio = B.rms_px / std::max(A.rms_px, params_.residual_floor_px);
  if (last_pose_) {
    // Continuity with the last published pose, when it clearly favours one branch.
    const double dA = rotation_distance(A.cMm, *last_pose_), dB = rotation_distance(B.cMm, *last_pose_);
    if (dA <= 0.5 * dB) {
      pose = A;
      return true;
    }
    if (dB <= 0.5 * dA) {
      // The image overrules the history only by a wide margin.
      pose = ratio >= 2 * params_.ambiguity_ratio ? A : B;
      return true;
    }
  }
  if (ratio >= params_.ambiguity_ratio) {
    pose = A;
    return true;
  }
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "ambiguous plane pose: two solutions %.0f deg apart with residuals %.2f and %.2f px (ratio %.1f below %.1f)%s",
                both.separation_rad * 180 / M_PI, A.rms_px, B.rms_px, ratio, params_.ambiguity_ratio,
                last_pose_ ? ", the last pose favours neither" : " and no last pose to decide");
  why_ = buf;
  return false;
}

bool HandTracker::solve(const std::vector<cv::Point2d>& ordered, PoseResult& pose, bool use_last) {
  if (!params_.resolve_ambiguity) {
    pose = estimator_.estimate(object_, ordered, use_last && last_pose_ ? &*last_pose_ : nullptr);
  } else {
    const PlanarSolutions both = estimator_.estimate_both(object_, ordered);
    if (!both.best.ok) {
      why_ = "no valid pose for the identified markers";
      pose = PoseResult();
      return false;
    }
    if (!choose(both, pose)) return false;
  }
  if (pose.ok && pose.rms_px > params_.max_reprojection_px)
    why_ = "reprojection error " + std::to_string(pose.rms_px) + " px above " + std::to_string(params_.max_reprojection_px);
  return pose.ok && pose.rms_px <= params_.max_reprojection_px;
}

bool HandTracker::identify_full(const PlateObservation& obs, std::vector<cv::Point2d>& ordered, PoseResult& pose) {
  const std::size_t n = std::min<std::size_t>(obs.markers.size(), static_cast<std::size_t>(params_.max_candidates));
  const std::size_t m = object_.size();
  if (n < m) return false;
  struct Option {
    double residual;
    std::vector<cv::Point2d> points;
  };
  // Every m-subset of the best candidates, in angular order around their
  // centroid, every rotation and both directions, by the affine residual.
  std::vector<Option> options;
  for (const auto& o : fit_.orderings(obs.markers, n, params_.resolve_ambiguity)) {
    std::vector<cv::Point2d> pts;
    for (int i : o.index) pts.push_back(obs.markers[static_cast<std::size_t>(i)].centre);
    options.push_back({o.residual, pts});
  }
  const std::size_t tried = std::min<std::size_t>(options.size(), 6);
  if (!params_.resolve_ambiguity) {
    // The tracker before issue 11: the smallest residual, no margin.
    bool found = false;
    for (std::size_t k = 0; k < tried; ++k) {
      const PoseResult p = estimator_.estimate(object_, options[k].points, nullptr);
      if (p.ok && (!found || p.rms_px < pose.rms_px)) {
        pose = p;
        ordered = options[k].points;
        found = true;
      }
    }
    return found && pose.rms_px <= params_.max_reprojection_px;
  }
  struct Solved {
    PlanarSolutions both;
    std::size_t option;
  };
  std::vector<Solved> solved;
  for (std::size_t k = 0; k < tried; ++k) {
    const PlanarSolutions b = estimator_.estimate_both(object_, options[k].points);
    // An ordering whose roundels do not have the sizes its pose predicts is
    // no candidate (4 clutter rings can fit the layout's shape, rarely its sizes too).
    if (b.best.ok && ellipses_agree(obs, options[k].points, b.best.cMm)) solved.push_back({b, k});
  }
  if (solved.empty()) {
    if (why_.empty()) why_ = "markers could not be identified";
    return false;
  }
  std::sort(solved.begin(), solved.end(), [](const Solved& a, const Solved& b) { return a.both.best.rms_px < b.both.best.rms_px; });
  const PoseResult& best = solved[0].both.best;
  if (params_.min_order_margin > 0 && best.rms_px <= params_.max_reprojection_px) {
    // The next ordering that means another pose must explain the image
    // clearly worse; otherwise the identification is a guess.
    for (std::size_t j = 1; j < solved.size(); ++j) {
      const PoseResult& o = solved[j].both.best;
      if (rotation_distance(o.cMm, best.cMm) < 5 * M_PI / 180 && translation_distance(o.cMm, best.cMm) < 0.01) continue;
      const double margin = o.rms_px / std::max(best.rms_px, params_.residual_floor_px);
      if (margin < params_.min_order_margin) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "marker order ambiguous: best %.2f px, another ordering %.2f px (margin %.1f below %.1f)",
                      best.rms_px, o.rms_px, margin, params_.min_order_margin);
        why_ = buf;
        return false;
      }
      break;
    }
  }
  ordered = options[solved[0].option].points;
  if (!choose(solved[0].both, pose)) return false;
  const double limit = last_pose_ ? params_.max_reprojection_px : std::min(params_.max_reprojection_px, params_.max_identification_px);
  if (pose.rms_px > limit) {
    why_ = "reprojection error " + std::to_string(pose.rms_px) + " px above " + std::to_string(limit);
    return false;
  }
  return true;
}

std::vector<cv::Point2d> HandTracker::ring_bias(const vpHomogeneousMatrix& cMm) const {
  // Centroid of the projected annulus (outer polygon minus inner polygon)
  // minus the projection of its centre.
  const int n = 48;
  std::vector<cv::Point2d> bias;
  for (std::size_t i = 0; i < object_.size(); ++i) {
    std::vector<Eigen::Vector3d> pts = {object_[i]};
    for (double r : {layout_.outer_diameter / 2, layout_.inner_diameter / 2})
      for (int k = 0; k < n; ++k)
        pts.push_back(object_[i] + Eigen::Vector3d(r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n), 0));
    const auto img = estimator_.project(pts, cMm);
    auto polygon = [&](int first, double& area, cv::Point2d& c) {
      area = 0;
      c = {0, 0};
      for (int k = 0; k < n; ++k) {
        const cv::Point2d& p = img[static_cast<std::size_t>(first + k)];
        const cv::Point2d& q = img[static_cast<std::size_t>(first + (k + 1) % n)];
        const double cr = p.x * q.y - q.x * p.y;
        area += cr / 2;
        c += (p + q) * cr;
      }
      c *= 1.0 / (6 * area);
    };
    double ao, ai;
    cv::Point2d co, ci;
    polygon(1, ao, co);
    polygon(1 + n, ai, ci);
    bias.push_back((co * ao - ci * ai) * (1.0 / (ao - ai)) - img[0]);
  }
  return bias;
}

tracked_pose_t HandTracker::process(const image_t& image) {
  if (!have_camera_) return lost(image.utime, "no camera calibration yet (CAMERA_BOTTOM_INFO)");
  cv::Mat gray;
  try {
    validate_image(image, camera_.width, camera_.height);
    gray = to_gray_mat(image);
  } catch (const ImageError& e) {
    return lost(image.utime, std::string("bad image: ") + e.what());
  }
  return process(gray, image.utime);
}

tracked_pose_t HandTracker::process(const cv::Mat& gray_in, int64_t source_utime) {
  const int64_t t0 = wall_utime();
  if (!have_camera_) return lost(source_utime, "no camera calibration");
  if (gray_in.empty() || gray_in.type() != CV_8UC1) return lost(source_utime, "image is not 8-bit grey");
  if (gray_in.cols != camera_.width || gray_in.rows != camera_.height)
    return lost(source_utime, "image is " + std::to_string(gray_in.cols) + "x" + std::to_string(gray_in.rows) +
                                  ", the calibration " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
  const cv::Mat gray = gray_in.isContinuous() ? gray_in : gray_in.clone();
  why_.clear();
  PlateObservation obs = detector_->detect(gray, last_pose_ ? last_centres_ : std::vector<cv::Point2d>{});
  std::vector<cv::Point2d> ordered;
  PoseResult pose;
  bool ok = false;
  if (obs.identified) {
    if (obs.markers.size() == object_.size()) {
      for (const auto& c : obs.markers) ordered.push_back(c.centre);
      ok = solve(ordered, pose, true);
    }
  } else if (obs.markers.size() >= object_.size()) {
    ok = identify_from_last(obs, ordered, pose) || identify_full(obs, ordered, pose);
    if (ok && params_.resolve_ambiguity && !ellipses_agree(obs, ordered, pose.cMm)) ok = false;
  }
  PlateObservation used;
  if (ok)
    for (const auto& p : ordered)
      for (const auto& c : obs.markers)
        if (c.centre == p) used.markers.push_back(c);
  detector_->feedback(ok, ok ? used : obs);
  if (!ok) {
    std::string why = !obs.failure.empty() ? obs.failure
                      : !why_.empty() ? why_
                      : pose.ok ? "reprojection error " + std::to_string(pose.rms_px) + " px above " +
                                      std::to_string(params_.max_reprojection_px)
                                : "markers could not be identified";
    tracked_pose_t m = lost(source_utime, why, &obs);
    m.processing_us = wall_utime() - t0;
    return m;
  }
  if (std::string(detector_->name()) != "qr") {
    // The image of a circle's centre is not the centre of its image: take
    // the perspective bias of each ring, seen with this pose, off the
    // measured centres and refine once.
    const auto bias = ring_bias(pose.cMm);
    std::vector<cv::Point2d> corrected(ordered.size());
    for (std::size_t i = 0; i < ordered.size(); ++i) corrected[i] = ordered[i] - bias[i];
    const PoseResult refined = estimator_.estimate(object_, corrected, &pose.cMm);
    if (refined.ok) pose = refined;
  }
  last_pose_ = pose.cMm;
  last_centres_ = ordered;

  tracked_pose_t m;
  m.source_utime = source_utime;
  m.status = tracked_pose_t::STATUS_TRACKING;
  m.reason = "";
  m.parent_frame = "c";
  m.child_frame = "h";
  m.pose = to_pose(pose.cMm * mMh_);
  m.reprojection_error = pose.rms_px;
  m.nfeatures = static_cast<int32_t>(ordered.size());
  m.nfeatures_edge = m.nfeatures_klt = 0;
  m.detector = detector_->name();
  for (std::size_t i = 0; i < used.markers.size(); ++i) {
    marker_detection_t d;
    d.id = static_cast<int32_t>(i);
    d.u = used.markers[i].centre.x;
    d.v = used.markers[i].centre.y;
    d.semi_major = used.markers[i].semi_major;
    d.semi_minor = used.markers[i].semi_minor;
    d.angle = used.markers[i].angle;
    d.score = used.markers[i].score;
    m.markers.push_back(d);
  }
  m.nmarkers = static_cast<int32_t>(m.markers.size());
  m.processing_us = wall_utime() - t0;
  m.utime = 0;
  return m;
}

}  // namespace vsgrasp::hand
