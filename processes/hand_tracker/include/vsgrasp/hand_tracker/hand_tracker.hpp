#pragma once
// The hand tracker without its transport: image in, HAND_POSE out.
// Detect the plate's markers (tracking from the last ones when there are
// some), identify them against the layout (nearest to the last ones, or by
// trying the convex-hull orderings of the candidates, affine fit first, then
// the pose's reprojection error), estimate the plate pose cMm with vpPose and
// publish the hand frame cMh = cMm * mMh. Anything short of a good pose is
// LOST with a reason: never a guessed pose.
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "vsgrasp/files/hand_plate_layout.hpp"
#include "vsgrasp/hand_tracker/plate_detector.hpp"
#include "vsgrasp/hand_tracker/plate_layout_fit.hpp"
#include "vsgrasp/hand_tracker/plate_pose.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::hand {

struct HandTrackerParams {
  std::string detector = "roundel";
  double max_reprojection_px = 2.0;  // above: LOST
  int max_candidates = 12;           // best candidates tried in identification
  // Planar pose ambiguity: both solutions of the 4-point plane pose, chosen
  // by reprojection margin and by continuity with the last pose; false: one
  // vpPose solution, the smaller residual (the tracker before issue 11).
  bool resolve_ambiguity = true;
  // Without a trusted last pose, the better branch's residual must be this
  // many times below the other's to be published.
  double ambiguity_ratio = 3.0;
  // Residuals are compared from this floor up (the centres' own noise, px:
  // on the robustness benchmark's renders the right pose's residual is
  // 0.006 px at the median and under 0.015 px in 9 frames in 10; at 0.03
  // one working-range frame in 100 was refused as ambiguous at low tilt).
  double residual_floor_px = 0.015;
  // Two branches closer than this are the same pose for the servo.
  double harmless_separation_deg = 4.0;
  // The best marker ordering's residual must be this many times below the
  // next candidate's (one giving another pose); 0: no margin.
  double min_order_margin = 3.0;
  // A new identification (no last pose) needs a residual this small.
  double max_identification_px = 1.0;
  // Each roundel's ellipse must have the size the pose predicts for it:
  // |measured - predicted| semi-axis within this fraction + 1.5 px.
  double ellipse_tolerance = 0.3;
};

class HandTracker {
 public:
  HandTracker(const HandPlateLayout& layout, const HandTrackerParams& params = {});
  // Throws CameraModelError for an unusable calibration.
  void set_camera(const camera_info_t& info);
  bool has_camera() const { return have_camera_; }
  const camera_info_t& camera() const { return camera_; }

  // A frame from the bus: checks size and format against the calibration.
  tracked_pose_t process(const image_t& image);
  // A grey frame (offline mode, tests).
  tracked_pose_t process(const cv::Mat& gray, int64_t source_utime);
  // Forget the frames before: no last pose, and the detector searches the
  // next frame as it would a first one.
  void reset();
  bool tracking() const { return last_pose_.has_value(); }
  const char* detector_name() const { return detector_->name(); }
  const PlateDetector& detector() const { return *detector_; }
  // The plate pose of the last TRACKING frame.
  const std::optional<vpHomogeneousMatrix>& plate_pose() const { return last_pose_; }

 private:
  tracked_pose_t lost(int64_t source_utime, const std::string& reason, const PlateObservation* obs = nullptr);
  void drop_track();  // no last pose (a frame was LOST)
  bool identify_from_last(const PlateObservation& obs, std::vector<cv::Point2d>& ordered, PoseResult& pose);
  std::vector<cv::Point2d> ring_bias(const vpHomogeneousMatrix& cMm) const;
  bool identify_full(const PlateObservation& obs, std::vector<cv::Point2d>& ordered, PoseResult& pose);
  // The pose of identified points: both planar branches and the choice
  // between them (or the single vpPose solution without resolve_ambiguity).
  bool solve(const std::vector<cv::Point2d>& ordered, PoseResult& pose, bool use_last);
  bool choose(const PlanarSolutions& both, PoseResult& pose);
  // Whether the markers' ellipses (roundel detector) have the sizes cMm predicts.
  bool ellipses_agree(const PlateObservation& obs, const std::vector<cv::Point2d>& ordered, const vpHomogeneousMatrix& cMm);

  HandPlateLayout layout_;
  HandTrackerParams params_;
  std::unique_ptr<PlateDetector> detector_;
  PlatePoseEstimator estimator_;
  std::vector<Eigen::Vector3d> object_;
  LayoutFit fit_;
  camera_info_t camera_;
  bool have_camera_ = false;
  std::optional<vpHomogeneousMatrix> last_pose_;
  std::vector<cv::Point2d> last_centres_;
  vpHomogeneousMatrix mMh_;
  std::string why_;  // why the last solve or identification failed
};

}  // namespace vsgrasp::hand
