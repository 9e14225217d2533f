#include "vsgrasp/hand_tracker/fused_hand_detector.hpp"

#include <algorithm>
#include <cmath>

#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::hand {

namespace {
MbtHandParams without_back_check(MbtHandParams p) {
  p.back_check = false;
  return p;
}
}  // namespace

FusedHandDetector::FusedHandDetector(const HandPlateLayout& layout, const HandTrackerParams& roundel, MbtHandParams mbt,
                                     const FusedHandParams& fused)
    : roundel_(layout, roundel), mbt_(without_back_check(std::move(mbt))), params_(fused) {}

void FusedHandDetector::set_camera(const camera_info_t& info) {
  roundel_.set_camera(info);
  mbt_.set_camera(info);
}

void FusedHandDetector::reset() {
  roundel_.reset();
  mbt_.reset();
  prediction_.reset();
}

tracked_pose_t FusedHandDetector::process(const image_t& image) {
  return fuse(roundel_.process(image), [&] { return mbt_.process(image); });
}

tracked_pose_t FusedHandDetector::process(const cv::Mat& gray, int64_t source_utime) {
  return fuse(roundel_.process(gray, source_utime), [&] { return mbt_.process(gray, source_utime); });
}

tracked_pose_t FusedHandDetector::fuse(tracked_pose_t roundel, const std::function<tracked_pose_t()>& run_mbt) {
  const std::optional<HandPrediction> pred = prediction_;
  prediction_.reset();  // one frame's
  ++counts_.frames;
  if (roundel.status == tracked_pose_t::STATUS_TRACKING) {
    // The check: the model-based tracker on from the last roundel pose, this frame.
    if (mbt_.tracking()) {
      if (pred) mbt_.set_prediction(*pred);
      const tracked_pose_t m = run_mbt();
      if (m.status == tracked_pose_t::STATUS_TRACKING) {
        const vpHomogeneousMatrix a = to_vp(roundel.pose), b = to_vp(m.pose);
        const double dt = translation_distance(a, b), dr = rotation_distance(a, b) * 180 / M_PI;
        ++counts_.compared;
        if (dt > params_.agree_m || dr > params_.agree_deg) ++counts_.disagreed;
        counts_.worst_m = std::max(counts_.worst_m, dt);
        counts_.worst_deg = std::max(counts_.worst_deg, dr);
        last_difference_ = std::make_pair(dt, dr);
      }
    }
    mbt_.seed(to_vp(roundel.pose), pred);
    ++counts_.by_roundel;
    roundel.detector = "fused:roundel";
    return roundel;
  }
  if (pred) mbt_.set_prediction(*pred);
  tracked_pose_t m = run_mbt();
  if (m.status == tracked_pose_t::STATUS_TRACKING) {
    ++counts_.by_mbt;
  } else {
    ++counts_.lost;
    m.reason = "roundels: " + roundel.reason + "; model-based: " + m.reason;
  }
  m.detector = "fused:mbt";
  // The roundels seen (fewer than four): nmarkers counts the array LCM encodes.
  m.markers = roundel.markers;
  m.nmarkers = static_cast<int32_t>(m.markers.size());
  return m;
}

}  // namespace vsgrasp::hand
