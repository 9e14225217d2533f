#pragma once
// --detector fused: the roundels when all four are seen (HandTracker), the
// model-based tracker otherwise (MbtHandDetector), on the same frames.
// While the roundels give the pose, the model-based tracker is seeded with it
// every frame and, from the second such frame on, tracks on from the seed
// too: the two poses of a frame both gave are compared, and a frame where they
// differ by more than agree_m or agree_deg is counted as a disagreement (the
// plate's calibration mMh, or the model, or one of the two trackers is off).
// When the roundels are lost (the wrist hides one, the plate is seen edge-on),
// the model-based tracker carries on from the last roundel pose; from the
// joints' prediction (coarse search) when it has lost the hand as well.
// The published pose's detector field says which one gave it:
// "fused:roundel" or "fused:mbt".
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "vsgrasp/files/hand_plate_layout.hpp"
#include "vsgrasp/hand_tracker/hand_tracker.hpp"
#include "vsgrasp/hand_tracker/mbt_hand_detector.hpp"

namespace vsgrasp::hand {

struct FusedHandParams {
  double agree_m = 0.010;   // both poses of a frame within these of each other agree
  double agree_deg = 5.0;
};

class FusedHandDetector {
 public:
  // The model-based tracker's back-of-hand check is turned off: the back carries the plate.
  FusedHandDetector(const HandPlateLayout& layout, const HandTrackerParams& roundel, MbtHandParams mbt, const FusedHandParams& fused = {});
  void set_camera(const camera_info_t& info);
  void set_prediction(const HandPrediction& p) { prediction_ = p; }
  void clear_prediction() { prediction_.reset(); }
  tracked_pose_t process(const image_t& image);
  tracked_pose_t process(const cv::Mat& gray, int64_t source_utime);
  void reset();

  struct Counts {
    uint64_t frames = 0, by_roundel = 0, by_mbt = 0, lost = 0;
    uint64_t compared = 0, disagreed = 0;  // frames both gave a pose; of them, disagreeing
    double worst_m = 0, worst_deg = 0;     // the largest difference seen on a compared frame
  };
  const Counts& counts() const { return counts_; }
  // The last compared frame's difference (m, deg); none before one was compared.
  const std::optional<std::pair<double, double>>& last_difference() const { return last_difference_; }
  const char* name() const { return "fused"; }

 private:
  tracked_pose_t fuse(tracked_pose_t roundel, const std::function<tracked_pose_t()>& run_mbt);
  HandTracker roundel_;
  MbtHandDetector mbt_;
  FusedHandParams params_;
  std::optional<HandPrediction> prediction_;
  Counts counts_;
  std::optional<std::pair<double, double>> last_difference_;
};

}  // namespace vsgrasp::hand
