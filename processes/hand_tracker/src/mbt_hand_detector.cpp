#include "vsgrasp/hand_tracker/mbt_hand_detector.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <Eigen/Geometry>
#include <iostream>
#include <sstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <visp3/core/vpImageConvert.h>
#include <visp3/mbt/vpMbGenericTracker.h>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::hand {

namespace {
void readable(const std::string& path, const char* what) {
  if (path.empty()) throw MbtHandError(std::string("no ") + what + " file given");
  std::ifstream f(path);
  if (!f) throw MbtHandError(path + ": cannot read the " + what);
}
// The model's highest face turned up (+z): the back of the hand.
std::vector<std::array<double, 3>> back_face_of(const HandEdgeModel& m, const std::string& cao) {
  std::vector<std::array<double, 3>> best;
  double best_z = -1e9;
  for (const auto& q : m.faces) {
    if (q.size() < 3) continue;
    std::vector<Eigen::Vector3d> f3;
    for (int k : q) f3.emplace_back(m.points[static_cast<std::size_t>(k)].x, m.points[static_cast<std::size_t>(k)].y,
                                    m.points[static_cast<std::size_t>(k)].z);
    const Eigen::Vector3d nrm = (f3[1] - f3[0]).cross(f3[2] - f3[1]).normalized();
    double z = 0;
    for (const auto& p : f3) z += p.z() / static_cast<double>(f3.size());
    if (nrm.z() > 0.9 && z > best_z) {
      best_z = z;
      best.clear();
      for (const auto& p : f3) best.push_back({p.x(), p.y(), p.z()});
    }
  }
  if (best.empty()) throw MbtHandError(cao + ": no face turned to +z (the back of the hand)");
  return best;
}

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}
}  // namespace

MbtHandDetector::MbtHandDetector(const MbtHandParams& params) : params_(params) {
  int type = 0;
  if (params_.features == "edge") type = vpMbGenericTracker::EDGE_TRACKER;
  else if (params_.features == "edge+klt") type = vpMbGenericTracker::EDGE_TRACKER | vpMbGenericTracker::KLT_TRACKER;
  else throw MbtHandError("features must be edge or edge+klt, got '" + params_.features + "'");
  readable(params_.model, "hand model (.cao)");
  readable(params_.config, "hand tracker settings (.xml)");
  tracker_ = std::make_unique<vpMbGenericTracker>(1, type);
  try {
    // ViSP 3.5 prints the model's contents on std::cout even when not
    // verbose; stdout belongs to the caller (the offline CSV, the bench's JSON).
    struct QuietCout {
      std::streambuf* saved = std::cout.rdbuf(nullptr);
      ~QuietCout() { std::cout.rdbuf(saved); }
    } quiet;
    tracker_->loadConfigFile(params_.config, false);
    tracker_->loadModel(params_.model, false);
  } catch (const vpException& e) {
    throw MbtHandError(params_.config + " / " + params_.model + ": ViSP refused them: " + e.getStringMessage());
  }
  try {
    HandEdgeModel edges = load_hand_edge_model(params_.model);
    back_ = back_face_of(edges, params_.model);
    search_ = std::make_unique<HandEdgeSearch>(std::move(edges), params_.search);
  } catch (const HandEdgeModelError& e) {
    throw MbtHandError(e.what());
  }
  tracker_->setDisplayFeatures(false);
  tracker_->setProjectionErrorComputation(true);
  tracker_->setScanLineVisibilityTest(params_.scanline_visibility);
  vpMe me = tracker_->getMovingEdge();
  me_range_ = static_cast<int>(me.getRange());
}

MbtHandDetector::~MbtHandDetector() = default;

void MbtHandDetector::set_camera(const camera_info_t& info) {
  cv::Mat K, D;
  to_cv(info, K, D);  // validates
  info_ = info;
  cam_ = to_vp_camera(info);
  tracker_->setCameraParameters(cam_);
  map1_.release();
  map2_.release();
  bool distorted = false;
  for (double d : info.distortion) distorted = distorted || d != 0;
  if (distorted) cv::initUndistortRectifyMap(K, D, cv::Mat(), K, cv::Size(info.width, info.height), CV_16SC2, map1_, map2_);
  have_camera_ = true;
  visp_started_ = false;
  reset();
}

void MbtHandDetector::undistort(const cv::Mat& gray) {
  cv::Mat u;
  if (!map1_.empty()) cv::remap(gray, u, map1_, map2_, cv::INTER_LINEAR);
  else u = gray;
  vpImageConvert::convert(u, I_);
  undistorted_ = u;
}

void MbtHandDetector::reset() { last_.reset(); }

void MbtHandDetector::seed(const vpHomogeneousMatrix& cMh, const std::optional<HandPrediction>& prediction) {
  last_ = Last{cMh, prediction};
}

std::string MbtHandDetector::back_of_hand_check() const {
  std::vector<cv::Point2f> poly;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> c3;
  for (const auto& p : back_) {
    const vpColVector h(std::vector<double>{p[0], p[1], p[2], 1.0});
    const vpColVector q = cMh_ * h;
    c3.emplace_back(q[0], q[1], q[2]);
    centre += c3.back() / static_cast<double>(back_.size());
  }
  const Eigen::Vector3d n = (c3[1] - c3[0]).cross(c3[2] - c3[1]);
  if (!(n.dot(centre) < 0)) return "the back of the hand is turned away from the camera";
  for (const auto& q : c3) {
    if (!(q.z() > 0.01)) return "the back of the hand is behind the camera";
    poly.emplace_back(static_cast<float>(cam_.get_u0() + cam_.get_px() * q.x() / q.z()),
                      static_cast<float>(cam_.get_v0() + cam_.get_py() * q.y() / q.z()));
  }
  cv::Point2f mid(0, 0);
  for (const auto& p : poly) mid += p * (1.0f / static_cast<float>(poly.size()));
  std::vector<cv::Point> inner, outer;
  for (const auto& p : poly) {
    inner.emplace_back(mid + 0.6f * (p - mid));
    outer.emplace_back(p);
  }
  if (cv::contourArea(inner) < 30) return "the back of the hand is seen too small or edge-on";
  const cv::Mat img(static_cast<int>(I_.getHeight()), static_cast<int>(I_.getWidth()), CV_8UC1,
                    const_cast<unsigned char*>(I_.bitmap));
  cv::Mat in_mask = cv::Mat::zeros(img.size(), CV_8UC1), face = cv::Mat::zeros(img.size(), CV_8UC1), band;
  cv::fillConvexPoly(in_mask, inner, cv::Scalar(255));
  cv::fillConvexPoly(face, outer, cv::Scalar(255));
  cv::dilate(face, band, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(13, 13)));
  band.setTo(0, face);
  if (cv::countNonZero(in_mask) < 30 || cv::countNonZero(band) < 30) return "the back of the hand is out of the image";
  cv::Scalar mean_in, sd_in;
  cv::meanStdDev(img, mean_in, sd_in, in_mask);
  double level_in = mean_in[0], level_band = cv::mean(img, band)[0];
  if (sd_in[0] > params_.max_back_stddev) {
    // Plain where it is not hidden: most of the face within half the spread
    // of its median grey level (a finger or a cable across a plain face),
    // and then the medians compared, not the means the occluder pulls.
    auto median_of = [&](const cv::Mat& mask) {
      std::vector<unsigned char> v;
      for (int y = 0; y < img.rows; ++y) {
        const unsigned char *m = mask.ptr<unsigned char>(y), *g = img.ptr<unsigned char>(y);
        for (int x = 0; x < img.cols; ++x)
          if (m[x]) v.push_back(g[x]);
      }
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      return std::make_pair(static_cast<double>(v[v.size() / 2]), v);
    };
    const auto [median_in, levels] = median_of(in_mask);
    std::size_t plain = 0;
    for (unsigned char g : levels) plain += std::abs(g - median_in) <= 0.5 * params_.max_back_stddev;
    const double fraction = static_cast<double>(plain) / static_cast<double>(levels.size());
    if (fraction < params_.min_back_plain_fraction)
      return "the back of the hand is not plain (grey levels vary by " + fixed(sd_in[0], 0) + ", at most " +
             fixed(params_.max_back_stddev, 0) + "; " + fixed(100 * fraction, 0) + "% within " +
             fixed(0.5 * params_.max_back_stddev, 0) + " of the median, at least " + fixed(100 * params_.min_back_plain_fraction, 0) +
             "%)";
    level_in = median_in;
    level_band = median_of(band).first;
  }
  if (std::abs(level_in - level_band) < params_.min_back_contrast)
    return "the back of the hand does not stand out (" + fixed(std::abs(level_in - level_band), 0) + " grey levels from around it, at least " +
           fixed(params_.min_back_contrast, 0) + ")";
  return "";
}

tracked_pose_t MbtHandDetector::make(int64_t source_utime, int8_t status, const std::string& reason) const {
  tracked_pose_t m;
  m.utime = 0;
  m.source_utime = source_utime;
  m.status = status;
  m.reason = reason;
  m.parent_frame = "c";
  m.child_frame = "h";
  m.pose = status == tracked_pose_t::STATUS_TRACKING ? to_pose(cMh_) : identity_pose();
  m.reprojection_error = projection_error_;  // deg: ViSP's projection error
  m.nfeatures_edge = static_cast<int32_t>(edge_);
  m.nfeatures_klt = static_cast<int32_t>(klt_);
  m.nfeatures = m.nfeatures_edge + m.nfeatures_klt;
  m.processing_us = 0;
  m.detector = "mbt";
  m.nmarkers = 0;
  return m;
}

tracked_pose_t MbtHandDetector::process(const image_t& image) {
  edge_ = klt_ = 0;
  projection_error_ = 0;
  iterations_ = 0;
  if (!have_camera_) return make(image.utime, tracked_pose_t::STATUS_LOST, "no camera calibration yet (CAMERA_BOTTOM_INFO)");
  cv::Mat gray;
  try {
    validate_image(image, info_.width, info_.height);
    gray = to_gray_mat(image);
  } catch (const ImageError& e) {
    return make(image.utime, tracked_pose_t::STATUS_LOST, std::string("bad image: ") + e.what());
  }
  return process(gray, image.utime);
}

tracked_pose_t MbtHandDetector::process(const cv::Mat& gray, int64_t utime) {
  const int64_t t0 = wall_utime();
  edge_ = klt_ = 0;
  projection_error_ = 0;
  iterations_ = 0;
  refinement_ = {};
  auto done = [&](tracked_pose_t m) {
    m.processing_us = wall_utime() - t0;
    return m;
  };
  if (!have_camera_) return done(make(utime, tracked_pose_t::STATUS_LOST, "no camera calibration"));
  if (gray.empty() || gray.type() != CV_8UC1 || gray.cols != info_.width || gray.rows != info_.height)
    return done(make(utime, tracked_pose_t::STATUS_LOST,
                     "image is not " + std::to_string(info_.width) + "x" + std::to_string(info_.height) + " 8-bit grey"));
  const std::optional<HandPrediction> pred = prediction_;
  prediction_.reset();  // one frame's
  const bool recover = !last_;
  if (recover && !pred) return done(make(utime, tracked_pose_t::STATUS_LOST, "no joint state (ROBOT_STATE) to predict the hand from"));
  undistort(gray);

  vpHomogeneousMatrix start;
  if (recover) {
    start = pred->cMh();
  } else if (pred && last_->prediction) {
    const HandPrediction& a = *last_->prediction;
    start = pred->tMc.inverse() * a.tMc * last_->cMh * a.tMh.inverse() * pred->tMh;
  } else {
    start = last_->cMh;
  }
  const bool finite_start = std::isfinite(start[0][3]) && std::isfinite(start[1][3]) && std::isfinite(start[2][3]);
  if (!finite_start || !(start[2][3] > 0)) {
    reset();
    return done(make(utime, tracked_pose_t::STATUS_LOST, "the predicted hand is not in front of the camera"));
  }
  // ViSP prints its degenerate cases ("the image of the straight line is a
  // point") on std::cout: stdout belongs to the caller.
  struct QuietCout {
    std::streambuf* saved = std::cout.rdbuf(nullptr);
    ~QuietCout() { std::cout.rdbuf(saved); }
  } quiet;
  search_->set_image(undistorted_, cam_);
  hypotheses_ = 0;
  std::vector<vpHomogeneousMatrix> starts;
  if (recover && params_.coarse_search) {
    for (const auto& h : search_->search(start)) starts.push_back(h.cMh);
  }
  if (starts.empty()) starts.push_back(start);
  // Each start tracked; the healthy result with the best edge agreement is kept.
  struct Result {
    vpHomogeneousMatrix cMh;
    unsigned edge, klt;
    double pe, agreement;
    std::string why;
    HandEdgeSearch::Refinement refinement;
  };
  std::optional<Result> best, first;
  int iterations = 0;
  for (const vpHomogeneousMatrix& s0 : starts) {
    ++hypotheses_;
    Result r;
    try {
      fine(s0, recover);
      r = {cMh_, edge_, klt_, projection_error_, search_->score(cMh_), health(recover, pred), refinement_};
    } catch (const vpException& e) {
      r = {s0, 0, 0, 0, 0, std::string("tracking failed: ") + e.getStringMessage(), {}};
    }
    iterations += iterations_;
    if (!first) first = r;
    if (r.why.empty() && (!best || r.agreement > best->agreement)) best = r;
  }
  iterations_ = iterations;
  const Result& r = best ? *best : *first;
  cMh_ = r.cMh;
  edge_ = r.edge;
  klt_ = r.klt;
  projection_error_ = r.pe;
  edge_agreement_ = r.agreement;
  refinement_ = r.refinement;
  if (!r.why.empty()) {
    reset();
    return done(make(utime, tracked_pose_t::STATUS_LOST, r.why + (hypotheses_ > 1 ? " (best of " + std::to_string(hypotheses_) + " hypotheses)" : "")));
  }
  // Leave ViSP at the kept pose for the next frame.
  if (hypotheses_ > 1) tracker_->setPose(I_, cMh_);
  last_ = Last{cMh_, pred};
  return done(make(utime, tracked_pose_t::STATUS_TRACKING, ""));
}

void MbtHandDetector::fine(const vpHomogeneousMatrix& start, bool recover) {
  iterations_ = 0;
  vpMe me = tracker_->getMovingEdge();
  struct RestoreRange {
    vpMbGenericTracker& t;
    int range;
    ~RestoreRange() {
      vpMe m = t.getMovingEdge();
      m.setRange(static_cast<unsigned>(range));
      t.setMovingEdge(m);
    }
  } restore{*tracker_, me_range_};
  if (recover) {
    // A wider search from the start, the same image again until the pose settles.
    me.setRange(static_cast<unsigned>(std::max(me_range_, params_.init_range_px)));
    tracker_->setMovingEdge(me);
    tracker_->initFromPose(I_, start);
    visp_started_ = true;
    vpHomogeneousMatrix before = start;
    for (int i = 0; i < params_.init_iterations; ++i) {
      tracker_->track(I_);
      ++iterations_;
      tracker_->getPose(cMh_);
      const double moved = translation_distance(before, cMh_);
      before = cMh_;
      if (moved < params_.init_converged_m) break;
      tracker_->setPose(I_, cMh_);
    }
    me.setRange(static_cast<unsigned>(me_range_));
    tracker_->setMovingEdge(me);
    // One pass at the tracking range, from the settled pose.
    tracker_->setPose(I_, cMh_);
    tracker_->track(I_);
    ++iterations_;
  } else {
    if (visp_started_) {
      tracker_->setPose(I_, start);
    } else {
      tracker_->initFromPose(I_, start);  // seeded before ViSP ever started
      visp_started_ = true;
    }
    tracker_->track(I_);
    ++iterations_;
  }
  tracker_->getPose(cMh_);
  refinement_ = {};
  if (params_.refine) refinement_ = search_->refine(cMh_);
  edge_ = tracker_->getNbFeaturesEdge();
  klt_ = params_.features == "edge+klt" ? tracker_->getNbFeaturesKlt() : 0;
  projection_error_ = tracker_->getProjectionError();
}

std::string MbtHandDetector::health(bool recover, const std::optional<HandPrediction>& pred) {
  const int features = static_cast<int>(edge_ + klt_);
  const double max_pe = recover ? params_.max_init_projection_error_deg : params_.max_projection_error_deg;
  if (!std::isfinite(cMh_[0][3]) || !std::isfinite(cMh_[1][3]) || !(cMh_[2][3] > 0)) return "pose is not in front of the camera";
  if (features < params_.min_features)
    return std::to_string(features) + " edge and KLT features, fewer than " + std::to_string(params_.min_features);
  if (projection_error_ > max_pe)
    return "projection error " + fixed(projection_error_, 1) + " deg above " + fixed(max_pe, 1) + (recover ? " (from the prediction)" : "");
  if (const double a = search_->score(cMh_); a < params_.min_edge_agreement)
    return "edge agreement " + fixed(a, 2) + " below " + fixed(params_.min_edge_agreement, 2) + " (the model's edges are not on the image's)";
  if (params_.back_check)
    if (std::string b = back_of_hand_check(); !b.empty()) return b;
  if (pred) {
    const vpHomogeneousMatrix p = pred->cMh();
    const double dt = translation_distance(p, cMh_), dr = rotation_distance(p, cMh_);
    if (dt > params_.max_prediction_error_m || dr > params_.max_prediction_error_deg * M_PI / 180)
      return "pose " + fixed(dt * 1000, 0) + " mm, " + fixed(dr * 180 / M_PI, 1) + " deg from the joints' prediction (at most " +
             fixed(params_.max_prediction_error_m * 1000, 0) + " mm, " + fixed(params_.max_prediction_error_deg, 0) + " deg)";
  }
  return "";
}

}  // namespace vsgrasp::hand
