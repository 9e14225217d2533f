#pragma once
// The object tracker without its transport: ViSP's vpMbGenericTracker on the
// box's CAD model, edges and KLT together (or either), on undistorted images.
// Its health decides TRACKING or LOST: the projection error and the number
// of features, and a pose that jumps more than the object can move between
// two frames is not published as TRACKING. After a loss, an initialiser
// (keypoints, see keypoint_initialiser.hpp) puts it back on the object.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/mbt/vpMbGenericTracker.h>

#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/object_tracker/keypoint_anchor.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::object {

struct ObjectTrackerParams {
  std::string model;                // .cao
  std::string config;               // ViSP tracker .xml
  std::string features = "edge+klt";  // "edge", "klt" or "edge+klt"
  // edge+klt: weight of the moving edges (KLT points: 1). 0.3: on replayed
  // simulator trials the median error fell from 19-24 mm to 1-3 mm.
  double edge_factor = 0.3;
  double max_projection_error_deg = 35;  // ViSP's projection error, 0..90 deg
  double max_init_projection_error_deg = 20;  // stricter on the frame of a (re)initialisation
  int min_features = 25;            // moving-edge sites + KLT points
  double max_speed = 0.8;           // m/s of the object relative to the camera
  double max_angular_speed = 2.5;   // rad/s
  double jump_margin_m = 0.02, jump_margin_rad = 0.15;
  // A keypoint pose is only tracked from once a second detection, on the
  // next image, agrees with it (within agreement_m and agreement_rad; the
  // servo holds the camera still while it searches or holds): a wrong pose
  // from chance matches rarely comes twice (the far-range search's benchmark,
  // tools/bench/object_bench.cpp --far-views). false: the first is taken.
  bool init_agreement = true;
  double agreement_m = 0.02, agreement_rad = 0.1;
  // With a hand mask (set_hand_mask): below this fraction of the box's
  // projection left outside the hand's silhouette, the frame is not tracked
  // and is reported LOST "occluded by the hand"; the last pose is held (not
  // reset) and the features are seeded again from it on the next frame the
  // box is seen. Likewise when fewer than min_features remain outside the mask.
  double min_visible_fraction = 0.3;
  // Every this many TRACKING frames the features are seeded again from the
  // pose just tracked (0: never). ViSP's KLT points are placed on the model at
  // the pose of their seeding and then only measure the motion since: a pose
  // off by a few mm there stays off by as much for as long as they last (the
  // camera and the box still in ARM_SERVO), the moving edges' pull being
  // weighed against hundreds of points that agree with it. Seeded again, the
  // points hold the pose only from frame to frame, and the edges bring it
  // back onto the box's outline.
  int refresh_frames = 0;
  // With a camera motion (set_camera_motion): the tracker is moved to the
  // predicted pose only when it moves the box's origin this many pixels or
  // more in the image (half the moving edges' search range of models/box.xml),
  // and on those frames the moving edges weigh this much against the KLT
  // points (edge+klt; see process()).
  double predicted_min_px = 8;
  double predicted_edge_factor = 0;
  // Drift correction by the initialiser's keypoints (keypoint_anchor.hpp):
  // every anchor.every_frames TRACKING frames the image is searched and the
  // tracker goes on from a detection that agrees with its pose (0: never).
  AnchorParams anchor;
};

class ObjectTracker {
 public:
  using Initialiser = std::function<std::optional<vpHomogeneousMatrix>(const vpImage<unsigned char>&, const vpCameraParameters&)>;

  // Checks and loads the model and config; throws ModelFileError (file, line).
  explicit ObjectTracker(const ObjectTrackerParams& params);
  ~ObjectTracker();
  void set_camera(const camera_info_t& info);  // throws CameraModelError
  bool has_camera() const { return have_camera_; }
  const camera_info_t& camera() const { return info_; }
  const vpCameraParameters& pinhole() const { return cam_; }
  void set_initialiser(Initialiser init) { initialiser_ = std::move(init); }
  // The camera's own motion between two capture times, c(to) M c(from), or
  // nothing when it is not known (head_motion_prediction.hpp). Set, each
  // image is tracked from the last tracked pose carried into its camera
  // (vpMbGenericTracker::setPose before track): the box is static in the
  // world while the head turns. Unset or nothing: from the last pose, as is.
  using CameraMotion = std::function<std::optional<vpHomogeneousMatrix>(int64_t from_utime, int64_t to_utime)>;
  void set_camera_motion(CameraMotion motion) { camera_motion_ = std::move(motion); }

  // Starts tracking from a known pose (the .pos file, a click, a test).
  void init_from_pose(const cv::Mat& gray, const vpHomogeneousMatrix& cMo);
  // Manual initialisation (ViSP initClick) with the .init file, in an X11
  // window; throws std::runtime_error without a display or with a bad file.
  void init_click(const cv::Mat& gray, const std::string& init_file);
  // The hand's silhouette in the next image processed (8-bit, the image's
  // size, 255 on the hand; hand_silhouette.hpp), for that image only: no
  // moving-edge site or KLT point is kept inside it. Empty: no mask.
  void set_hand_mask(const cv::Mat& hand) { hand_ = hand, hand_core_ = cv::Mat(); }
  // The same with what the hand itself hides (its shapes without the margin
  // for the error of its pose, 255 on the hand): the box's visible fraction
  // (min_visible_fraction) is measured against it, since the margin only
  // says where the hand may be, not that the box is hidden there; features
  // are still kept out of the whole of `hand`.
  void set_hand_mask(const cv::Mat& hand, const cv::Mat& hand_core) { hand_ = hand, hand_core_ = hand_core; }
  tracked_pose_t process(const image_t& image);
  tracked_pose_t process(const cv::Mat& gray, int64_t source_utime);
  bool initialised() const { return initialised_; }
  void reset() {
    initialised_ = false;
    last_.reset();
    candidate_.reset();
    keypoints_.reset();
    reseed_ = false;
    anchor_.reset();
  }
  const vpHomogeneousMatrix& pose() const { return cMo_; }
  // Time of the last (re)initialisation, ms.
  double last_init_ms() const { return last_init_ms_; }
  const char* features_name() const { return params_.features.c_str(); }
  // The undistorted image of the last frame (what the tracker saw).
  const vpImage<unsigned char>& last_image() const { return I_; }
  // The last frame: a hand mask was used, and the fraction of the box's
  // projection (at the pose before tracking) outside it (1 without a mask).
  bool last_masked() const { return last_masked_; }
  double last_visible_fraction() const { return visible_fraction_; }
  // Frames reported occluded by the hand so far.
  uint64_t occluded_frames() const { return occluded_frames_; }
  // The keypoint anchor's searches and verdicts so far.
  const AnchorCounts& anchor_counts() const { return anchor_.counts(); }
  // Frames the tracker was moved to the pose carried by the camera's motion.
  uint64_t predicted_frames() const { return predicted_frames_; }

 private:
  tracked_pose_t make(int64_t source_utime, int8_t status, const std::string& reason) const;
  void undistort(const cv::Mat& gray);

  ObjectTrackerParams params_;
  std::unique_ptr<vpMbGenericTracker> tracker_;
  vpCameraParameters cam_;
  camera_info_t info_;
  bool have_camera_ = false;
  cv::Mat map1_, map2_;
  vpImage<unsigned char> I_;
  Initialiser initialiser_;
  CameraMotion camera_motion_;
  uint64_t predicted_frames_ = 0;
  bool initialised_ = false;
  vpHomogeneousMatrix cMo_;
  struct Last {
    vpHomogeneousMatrix cMo;
    int64_t utime;
  };
  std::optional<Last> last_;
  std::optional<Last> candidate_;  // a first keypoint pose waiting for a second to agree
  std::optional<Last> keypoints_;  // the last pose the keypoints gave (initialisation, anchor)
  double projection_error_ = 0, last_init_ms_ = 0;
  unsigned edge_ = 0, klt_ = 0;
  // The hand mask: hand_ as given, mask_ what ViSP keeps a pointer to (true:
  // features allowed), reseed_ after frames held under the hand.
  cv::Mat hand_, hand_core_;
  vpImage<bool> mask_;
  bool last_masked_ = false, reseed_ = false;
  double visible_fraction_ = 1.0;
  uint64_t occluded_frames_ = 0;
  int since_seed_ = 0;  // TRACKING frames since the features were seeded
  KeypointAnchor anchor_;
  Eigen::Vector3d bbox_min_ = Eigen::Vector3d::Zero(), bbox_max_ = Eigen::Vector3d::Zero();
};

}  // namespace vsgrasp::object
