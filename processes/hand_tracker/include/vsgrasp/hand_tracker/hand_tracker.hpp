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

#include "vsgrasp/common/hand_plate_layout.hpp"
#include "vsgrasp/hand_tracker/plate_detector.hpp"
#include "vsgrasp/hand_tracker/plate_pose.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::hand {

struct HandTrackerParams {
  std::string detector = "roundel";
  double max_reprojection_px = 2.0;  // above: LOST
  int max_candidates = 7;            // best candidates tried in identification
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
  void reset();
  bool tracking() const { return last_pose_.has_value(); }
  const char* detector_name() const { return detector_->name(); }
  const PlateDetector& detector() const { return *detector_; }
  // The plate pose of the last TRACKING frame.
  const std::optional<vpHomogeneousMatrix>& plate_pose() const { return last_pose_; }

 private:
  tracked_pose_t lost(int64_t source_utime, const std::string& reason, const PlateObservation* obs = nullptr);
  bool identify_from_last(const PlateObservation& obs, std::vector<cv::Point2d>& ordered, PoseResult& pose);
  std::vector<cv::Point2d> ring_bias(const vpHomogeneousMatrix& cMm) const;
  bool identify_full(const PlateObservation& obs, std::vector<cv::Point2d>& ordered, PoseResult& pose);

  HandPlateLayout layout_;
  HandTrackerParams params_;
  std::unique_ptr<PlateDetector> detector_;
  PlatePoseEstimator estimator_;
  std::vector<Eigen::Vector3d> object_;
  camera_info_t camera_;
  bool have_camera_ = false;
  std::optional<vpHomogeneousMatrix> last_pose_;
  std::vector<cv::Point2d> last_centres_;
  vpHomogeneousMatrix mMh_;
};

}  // namespace vsgrasp::hand
