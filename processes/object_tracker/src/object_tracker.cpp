#include "vsgrasp/object_tracker/object_tracker.hpp"

#include <cstdlib>
#include <iostream>
#include <visp3/gui/vpDisplayX.h>

#include <chrono>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <visp3/core/vpImageConvert.h>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/object_tracker/hand_silhouette.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::object {

ObjectTracker::ObjectTracker(const ObjectTrackerParams& params) : params_(params), anchor_(params.anchor) {
  int type = 0;
  if (params_.features == "edge") type = vpMbGenericTracker::EDGE_TRACKER;
  else if (params_.features == "klt") type = vpMbGenericTracker::KLT_TRACKER;
  else if (params_.features == "edge+klt") type = vpMbGenericTracker::EDGE_TRACKER | vpMbGenericTracker::KLT_TRACKER;
  else throw ModelFileError("features must be edge, klt or edge+klt, got '" + params_.features + "'");
  const CaoSummary cao = check_cao(params_.model);
  bbox_min_ = Eigen::Vector3d(cao.bbox_min[0], cao.bbox_min[1], cao.bbox_min[2]);
  bbox_max_ = Eigen::Vector3d(cao.bbox_max[0], cao.bbox_max[1], cao.bbox_max[2]);
  check_tracker_xml(params_.config);
  tracker_ = std::make_unique<vpMbGenericTracker>(1, type);
  try {
    // ViSP 3.5 prints the model's contents ("> 8 points") on std::cout even
    // when not verbose; stdout belongs to the caller (the benchmark's JSON).
    struct QuietCout {
      std::streambuf* saved = std::cout.rdbuf(nullptr);
      ~QuietCout() { std::cout.rdbuf(saved); }
    } quiet;
    tracker_->loadConfigFile(params_.config, false);
    tracker_->loadModel(params_.model, false);
  } catch (const vpException& e) {
    throw ModelFileError(params_.config + " / " + params_.model + ": ViSP refused them: " + e.getStringMessage());
  }
  tracker_->setDisplayFeatures(false);
  // ViSP keeps a pointer to the mask: the member's contents are set per frame.
  tracker_->setMask(mask_);
  tracker_->setProjectionErrorComputation(true);
  if (params_.features == "edge+klt") {
    // The weight of the moving edges against the KLT points in the joint
    // estimate: the textured box's many straight lines pull moving-edge sites
    // off the silhouette (see processes/README.md).
    if (!(params_.edge_factor >= 0 && params_.edge_factor <= 1)) throw ModelFileError("edge_factor must be in [0, 1]");
    tracker_->setFeatureFactors({{vpMbGenericTracker::EDGE_TRACKER, params_.edge_factor},
                                 {vpMbGenericTracker::KLT_TRACKER, 1.0}});
  }
}

ObjectTracker::~ObjectTracker() = default;

void ObjectTracker::set_camera(const camera_info_t& info) {
  cv::Mat K, D;
  to_cv(info, K, D);  // validates
  info_ = info;
  cam_ = to_vp_camera(info);
  tracker_->setCameraParameters(cam_);
  map1_.release();
  map2_.release();
  bool distorted = false;
  for (double d : info.distortion) distorted = distorted || d != 0;
  if (distorted)
    cv::initUndistortRectifyMap(K, D, cv::Mat(), K, cv::Size(info.width, info.height), CV_16SC2, map1_, map2_);
  have_camera_ = true;
}

void ObjectTracker::undistort(const cv::Mat& gray) {
  cv::Mat u;
  if (!map1_.empty()) cv::remap(gray, u, map1_, map2_, cv::INTER_LINEAR);
  else u = gray;
  vpImageConvert::convert(u, I_);
  // No hand mask unless process() sets one: every pixel allowed (ViSP reads
  // the mask at any initialisation too, initFromPose and initClick included).
  if (mask_.getHeight() != I_.getHeight() || mask_.getWidth() != I_.getWidth()) mask_.resize(I_.getHeight(), I_.getWidth(), true);
  else std::fill(mask_.bitmap, mask_.bitmap + mask_.getSize(), true);
}

void ObjectTracker::init_from_pose(const cv::Mat& gray, const vpHomogeneousMatrix& cMo) {
  undistort(gray);
  tracker_->initFromPose(I_, cMo);
  cMo_ = cMo;
  initialised_ = true;
  last_.reset();
  keypoints_.reset();
}

void ObjectTracker::init_click(const cv::Mat& gray, const std::string& init_file) {
  // ViSP's manual initialisation: the user clicks the .init file's 3D points
  // in a window (X11), the pose follows by vpPose.
  if (!std::getenv("DISPLAY") || !*std::getenv("DISPLAY"))
    throw std::runtime_error("--init-click needs a display ($DISPLAY is not set): use --init-pose or --auto-init");
  check_init_file(init_file);
  undistort(gray);
  vpDisplayX display(I_, 0, 0, "vsgrasp-object-tracker: click the points of " + init_file);
  tracker_->initClick(I_, init_file, true);
  tracker_->getPose(cMo_);
  initialised_ = true;
  last_.reset();
  keypoints_.reset();
}

tracked_pose_t ObjectTracker::make(int64_t source_utime, int8_t status, const std::string& reason) const {
  tracked_pose_t m;
  m.utime = 0;
  m.source_utime = source_utime;
  m.status = status;
  m.reason = reason;
  m.parent_frame = "c";
  m.child_frame = "o";
  m.pose = status == tracked_pose_t::STATUS_TRACKING ? to_pose(cMo_) : identity_pose();
  m.reprojection_error = projection_error_;
  m.nfeatures_edge = static_cast<int32_t>(edge_);
  m.nfeatures_klt = static_cast<int32_t>(klt_);
  m.nfeatures = m.nfeatures_edge + m.nfeatures_klt;
  m.processing_us = 0;
  m.detector = "mbt-" + params_.features;
  m.nmarkers = 0;
  return m;
}

tracked_pose_t ObjectTracker::process(const image_t& image) {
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

tracked_pose_t ObjectTracker::process(const cv::Mat& gray, int64_t utime) {
  const int64_t t0 = wall_utime();
  edge_ = klt_ = 0;
  projection_error_ = 0;
  auto done = [&](tracked_pose_t m) {
    m.processing_us = wall_utime() - t0;
    return m;
  };
  if (!have_camera_) return done(make(utime, tracked_pose_t::STATUS_LOST, "no camera calibration"));
  if (gray.empty() || gray.type() != CV_8UC1 || gray.cols != info_.width || gray.rows != info_.height)
    return done(make(utime, tracked_pose_t::STATUS_LOST,
                     "image is not " + std::to_string(info_.width) + "x" + std::to_string(info_.height) + " 8-bit grey"));
  undistort(gray);
  // The hand mask of this image (true where features may be): ViSP's moving
  // edges and KLT points drop what falls inside the hand (vpMeTracker::track,
  // vpMbtDistanceKltPoints), and none are seeded there.
  const cv::Mat hand = std::move(hand_);
  const cv::Mat core = std::move(hand_core_);
  hand_ = cv::Mat();
  hand_core_ = cv::Mat();
  last_masked_ = !hand.empty() && hand.type() == CV_8UC1 && hand.cols == gray.cols && hand.rows == gray.rows;
  const bool have_core = last_masked_ && !core.empty() && core.type() == CV_8UC1 && core.size() == hand.size();
  visible_fraction_ = 1.0;
  if (last_masked_)
    for (int r = 0; r < hand.rows; ++r) {
      const unsigned char* h = hand.ptr<unsigned char>(r);
      bool* m = mask_[r];
      for (int c = 0; c < hand.cols; ++c) m[c] = h[c] == 0;
    }
  bool reinit = false;
  if (!initialised_) {
    if (!initialiser_) return done(make(utime, tracked_pose_t::STATUS_LOST, "not initialised (no initial pose)"));
    const int64_t ti = wall_utime();
    std::optional<vpHomogeneousMatrix> init;
    try {
      init = initialiser_(I_, cam_);
    } catch (const std::exception& e) {
      init.reset();
    }
    last_init_ms_ = (wall_utime() - ti) * 1e-3;
    if (!init) return done(make(utime, tracked_pose_t::STATUS_INITIALISING, "looking for the object"));
    if (params_.init_agreement) {
      const std::optional<Last> first = candidate_;
      candidate_ = Last{*init, utime};
      bool agrees = false;
      if (first)
        agrees = translation_distance(first->cMo, *init) <= params_.agreement_m &&
                 rotation_distance(first->cMo, *init) <= params_.agreement_rad;
      if (!agrees) return done(make(utime, tracked_pose_t::STATUS_INITIALISING, "found, waiting for a second detection to agree"));
      candidate_.reset();
    }
    tracker_->initFromPose(I_, *init);
    cMo_ = *init;
    initialised_ = true;
    last_.reset();
    keypoints_ = Last{*init, utime};
    reinit = true;
  }
  // The box is static in the world: the last tracked pose carried into this
  // image's camera by the camera's own motion since (set_camera_motion) is
  // where the tracker starts on this image, and the pose held under the hand.
  // The tracker itself is only moved there (`moved`) when the box's origin
  // moves by predicted_min_px or more in the image: below that the moving
  // edges' own search follows it, from sites seeded on the box's outline.
  bool predicted = false, moved = false;
  if (!reinit && last_ && camera_motion_) {
    if (const std::optional<vpHomogeneousMatrix> cMc = camera_motion_(last_->utime, utime)) {
      cMo_ = *cMc * last_->cMo;
      predicted = true;
      const vpHomogeneousMatrix& a = last_->cMo;
      if (a[2][3] > 0 && cMo_[2][3] > 0) {
        const double du = cam_.get_px() * (cMo_[0][3] / cMo_[2][3] - a[0][3] / a[2][3]);
        const double dv = cam_.get_py() * (cMo_[1][3] / cMo_[2][3] - a[1][3] / a[2][3]);
        moved = std::hypot(du, dv) >= params_.predicted_min_px;
      }
    }
  }
  const vpHomogeneousMatrix held = predicted || !last_ ? cMo_ : last_->cMo;
  // Held under the hand: the last good pose, seen on too little of the box.
  auto occluded = [&](const std::string& why) {
    ++occluded_frames_;
    cMo_ = held;
    reseed_ = true;
    return done(make(utime, tracked_pose_t::STATUS_LOST, "occluded by the hand: " + why));
  };
  if (last_masked_ && !reinit) {
    visible_fraction_ = visible_fraction(cMo_, cam_, bbox_min_, bbox_max_, have_core ? core : hand);
    if (visible_fraction_ < params_.min_visible_fraction)
      return occluded(std::to_string(static_cast<int>(std::lround(100 * visible_fraction_))) +
                      "% of the box outside its silhouette");
  }
  if (reseed_ && !reinit) {
    // Back from under the hand: the features again from the held pose (the
    // KLT points' last image is old), outside the mask.
    tracker_->initFromPose(I_, cMo_);
    reseed_ = false;
    since_seed_ = 0;
    moved = false;  // seeded there already
  }
  if (moved) ++predicted_frames_;
  try {
    if (moved) {
      // The moving-edge sites are seeded again by setPose at the predicted
      // pose on this very image: there they confirm the prediction rather
      // than measure it (ViSP keeps a site whose contrast matches its seed's),
      // so on these frames the KLT points, carried by the same motion and
      // tracked from the previous image, weigh in alone (predicted_edge_factor).
      if (params_.features == "edge+klt")
        tracker_->setFeatureFactors({{vpMbGenericTracker::EDGE_TRACKER, params_.predicted_edge_factor},
                                     {vpMbGenericTracker::KLT_TRACKER, 1.0}});
      tracker_->setPose(I_, cMo_);
    }
    tracker_->track(I_);
    if (moved && params_.features == "edge+klt")
      tracker_->setFeatureFactors({{vpMbGenericTracker::EDGE_TRACKER, params_.edge_factor}, {vpMbGenericTracker::KLT_TRACKER, 1.0}});
    tracker_->getPose(cMo_);
  } catch (const vpException& e) {
    reset();
    return done(make(utime, tracked_pose_t::STATUS_LOST, std::string("tracking failed: ") + e.getStringMessage()));
  }
  edge_ = tracker_->getNbFeaturesEdge();
  klt_ = tracker_->getNbFeaturesKlt();
  projection_error_ = tracker_->getProjectionError();
  const int features = static_cast<int>(edge_ + klt_);
  std::string why;
  if (!std::isfinite(cMo_[0][3]) || !(cMo_[2][3] > 0)) why = "pose is not in front of the camera";
  else if (features < params_.min_features && last_masked_ && !reinit && last_)
    return occluded(std::to_string(features) + " features outside its silhouette, fewer than " +
                    std::to_string(params_.min_features));
  else if (features < params_.min_features) why = std::to_string(features) + " features, fewer than " + std::to_string(params_.min_features);
  // ViSP's projection error is measured on the moving edges: it means
  // nothing (it reads 90) for the KLT-only tracker.
  else if (params_.features != "klt" &&
           projection_error_ > (reinit ? params_.max_init_projection_error_deg : params_.max_projection_error_deg))
    why = "projection error " + std::to_string(projection_error_) + " deg above " + std::to_string(params_.max_projection_error_deg);
  else if (last_) {
    const double dt = std::max(0.0, (utime - last_->utime) * 1e-6);
    const double dtr = translation_distance(last_->cMo, cMo_), drot = rotation_distance(last_->cMo, cMo_);
    if (dtr > params_.max_speed * dt + params_.jump_margin_m || drot > params_.max_angular_speed * dt + params_.jump_margin_rad)
      why = "pose jumped " + std::to_string(dtr * 1000) + " mm, " + std::to_string(drot * 180 / M_PI) + " deg in " +
            std::to_string(dt) + " s";
  }
  if (!why.empty()) {
    reset();
    return done(make(utime, tracked_pose_t::STATUS_LOST, why));
  }
  last_ = Last{cMo_, utime};
  if (reinit) since_seed_ = 0;
  else if (params_.refresh_frames > 0 && ++since_seed_ >= params_.refresh_frames) {
    // For the next frame: the KLT points and moving-edge sites again from
    // this pose, on this image, outside this image's hand mask.
    tracker_->initFromPose(I_, cMo_);
    since_seed_ = 0;
  }
  // A fresh (re)initialisation is only believed once the next frame has
  // tracked on from it within the jump bounds: a wrong keypoint pose rarely
  // survives that, and is never published as TRACKING.
  if (reinit) return done(make(utime, tracked_pose_t::STATUS_INITIALISING, "initialised, verifying on the next frame"));
  // The drift correction (keypoint_anchor.hpp): the keypoints' pose of this
  // image, when it agrees, is where the tracker goes on from; two that agree
  // with each other and not with the tracker restart it there.
  // Early when the tracked pose left where the box would be had it stood still
  // since the keypoints last saw it (their pose carried by the camera's motion
  // since; without it, this frame's prediction): the box pushed, or the
  // moving edges and KLT points sliding along the line of sight under the hand.
  bool departed = false;
  if (!reinit && params_.anchor.early_m > 0) {
    vpHomogeneousMatrix expected = held;
    if (keypoints_ && camera_motion_)
      if (const std::optional<vpHomogeneousMatrix> cMc = camera_motion_(keypoints_->utime, utime)) expected = *cMc * keypoints_->cMo;
    departed = translation_distance(expected, cMo_) >= params_.anchor.early_m;
  }
  if (initialiser_ && anchor_.due(departed)) {
    std::optional<vpHomogeneousMatrix> found;
    try {
      const AnchorWindow w = anchor_window(I_, cam_, cMo_, bbox_min_, bbox_max_, params_.anchor.window_margin);
      found = initialiser_(w.image, w.cam);
    } catch (const std::exception&) {
    }
    const AnchorVerdict v = anchor_.decide(found, cMo_);
    if (v != AnchorVerdict::Kept) {
      tracker_->initFromPose(I_, *found);
      cMo_ = *found;
      last_ = Last{cMo_, utime};
      keypoints_ = last_;
      since_seed_ = 0;
    }
    if (v == AnchorVerdict::Moved)
      return done(make(utime, tracked_pose_t::STATUS_INITIALISING, "re-anchored (" + anchor_.last_reason() + "), verifying on the next frame"));
  }
  return done(make(utime, tracked_pose_t::STATUS_TRACKING, ""));
}

}  // namespace vsgrasp::object
