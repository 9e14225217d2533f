#include "vsgrasp/hand_tracker/hand_tracker.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <numeric>

#include "vsgrasp/common/camera_model.hpp"
#include "vsgrasp/common/clock.hpp"
#include "vsgrasp/common/image_convert.hpp"
#include "vsgrasp/common/pose_convert.hpp"

namespace vsgrasp::hand {

namespace {

// RMS residual of the best affine map from the layout to the image points,
// relative to the points' spread: small for the right ordering.
double affine_residual(const std::vector<Eigen::Vector3d>& object, const std::vector<cv::Point2d>& img) {
  const int n = static_cast<int>(img.size());
  Eigen::MatrixXd A(2 * n, 6);
  Eigen::VectorXd b(2 * n);
  A.setZero();
  for (int i = 0; i < n; ++i) {
    const auto& o = object[static_cast<std::size_t>(i)];
    A.row(2 * i) << o.x(), o.y(), 1, 0, 0, 0;
    A.row(2 * i + 1) << 0, 0, 0, o.x(), o.y(), 1;
    b[2 * i] = img[static_cast<std::size_t>(i)].x;
    b[2 * i + 1] = img[static_cast<std::size_t>(i)].y;
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  // Reject reflections: the plate is seen from its front.
  if (x[0] * x[4] - x[1] * x[3] > 0) return std::numeric_limits<double>::infinity();
  cv::Point2d c(0, 0);
  for (const auto& p : img) c += p * (1.0 / n);
  double spread = 0;
  for (const auto& p : img) spread += (p - c).dot(p - c);
  return std::sqrt((A * x - b).squaredNorm() / n) / std::sqrt(spread / n + 1e-12);
}

}  // namespace

HandTracker::HandTracker(const HandPlateLayout& layout, const HandTrackerParams& params)
    : layout_(layout), params_(params), detector_(make_plate_detector(params.detector, layout)) {
  object_ = detector_->object_points();
  mMh_ = to_vp(to_pose(layout_.mMh));
}

void HandTracker::set_camera(const camera_info_t& info) {
  validate_camera_info(info);
  estimator_.set_camera(info);
  camera_ = info;
  have_camera_ = true;
}

void HandTracker::reset() {
  last_pose_.reset();
  last_centres_.clear();
}

tracked_pose_t HandTracker::lost(int64_t source_utime, const std::string& reason, const PlateObservation* obs) {
  reset();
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
  pose = estimator_.estimate(object_, ordered, &*last_pose_);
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
  std::vector<Option> options;
  // Every m-subset of the best candidates...
  std::vector<int> pick(m);
  std::iota(pick.begin(), pick.end(), 0);
  while (true) {
    std::vector<cv::Point2d> pts;
    for (int i : pick) pts.push_back(obs.markers[static_cast<std::size_t>(i)].centre);
    // ...in angular order around their centroid, every rotation and both directions.
    cv::Point2d c(0, 0);
    for (const auto& p : pts) c += p * (1.0 / m);
    std::sort(pts.begin(), pts.end(), [&](const cv::Point2d& a, const cv::Point2d& b) {
      return std::atan2(a.y - c.y, a.x - c.x) < std::atan2(b.y - c.y, b.x - c.x);
    });
    for (int dir = 0; dir < 2; ++dir) {
      for (std::size_t rot = 0; rot < m; ++rot) {
        std::vector<cv::Point2d> o(m);
        for (std::size_t i = 0; i < m; ++i) o[i] = pts[dir ? (rot + m - i) % m : (rot + i) % m];
        const double r = affine_residual(object_, o);
        if (std::isfinite(r)) options.push_back({r, o});
      }
    }
    // Next subset.
    int i = static_cast<int>(m) - 1;
    while (i >= 0 && pick[static_cast<std::size_t>(i)] == static_cast<int>(n - m) + i) --i;
    if (i < 0) break;
    ++pick[static_cast<std::size_t>(i)];
    for (std::size_t j = static_cast<std::size_t>(i) + 1; j < m; ++j) pick[j] = pick[j - 1] + 1;
  }
  std::sort(options.begin(), options.end(), [](const Option& a, const Option& b) { return a.residual < b.residual; });
  bool found = false;
  for (std::size_t k = 0; k < std::min<std::size_t>(options.size(), 6); ++k) {
    const PoseResult p = estimator_.estimate(object_, options[k].points, nullptr);
    if (p.ok && (!found || p.rms_px < pose.rms_px)) {
      pose = p;
      ordered = options[k].points;
      found = true;
    }
  }
  return found && pose.rms_px <= params_.max_reprojection_px;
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
  PlateObservation obs = detector_->detect(gray, last_pose_ ? last_centres_ : std::vector<cv::Point2d>{});
  std::vector<cv::Point2d> ordered;
  PoseResult pose;
  bool ok = false;
  if (obs.identified) {
    if (obs.markers.size() == object_.size()) {
      for (const auto& c : obs.markers) ordered.push_back(c.centre);
      pose = estimator_.estimate(object_, ordered, last_pose_ ? &*last_pose_ : nullptr);
      ok = pose.ok && pose.rms_px <= params_.max_reprojection_px;
    }
  } else if (obs.markers.size() >= object_.size()) {
    ok = identify_from_last(obs, ordered, pose) || identify_full(obs, ordered, pose);
  }
  PlateObservation used;
  if (ok)
    for (const auto& p : ordered)
      for (const auto& c : obs.markers)
        if (c.centre == p) used.markers.push_back(c);
  detector_->feedback(ok, ok ? used : obs);
  if (!ok) {
    std::string why = !obs.failure.empty() ? obs.failure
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
