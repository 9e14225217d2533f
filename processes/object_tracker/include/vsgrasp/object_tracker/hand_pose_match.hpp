#pragma once
// The hand pose of an image, for the object tracker's hand mask: matched by
// capture time, never a stale one.
//  1. HAND_POSE whose source_utime is the image's utime, TRACKING: the hand
//     tracker's cMh, with its small margin.
//  2. else ROBOT_STATE within state_bound of the image's utime: the measured
//     joints through the nominal model (torso -> camera optical frame, torso
//     -> r_gripper), cMh = tMc^-1 tMh, with the larger margin the model's and
//     the joints' calibration errors need (a few cm).
//  3. else nothing, counted: the image is tracked without a mask.
// Plain bookkeeping, no LCM: the main feeds it the messages as they arrive.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::object {

struct HandPoseMatchParams {
  double hand_margin_m = 0.012;   // around the shapes placed by the hand tracker's cMh
  double model_margin_m = 0.04;   // around the shapes placed by the joints and the nominal model
  int64_t state_bound_us = 50000; // ROBOT_STATE at most this far from the image's capture
  std::size_t keep = 64;          // messages kept of each kind
};

struct MatchedHand {
  vpHomogeneousMatrix cMh;
  double margin_m = 0;
  enum class Source { HandTracker, Model } source = Source::HandTracker;
};

struct HandMatchCounts {
  uint64_t hand = 0;        // images masked with the hand tracker's cMh of that image
  uint64_t model = 0;       // images masked from ROBOT_STATE (the hand tracker LOST or silent)
  uint64_t none = 0;        // images without a matching pose (tracked unmasked)
  uint64_t hand_lost = 0;   // of model + none: the hand tracker's pose of the image was not TRACKING
  uint64_t mismatched = 0;  // of model + none: no HAND_POSE of the image at all (only others' times)
};

class HandPoseMatch {
 public:
  // model: the URDF model for the joints' path (null: HAND_POSE only).
  HandPoseMatch(std::shared_ptr<const RobotModel> model, HandPoseMatchParams params = {});

  void on_hand_pose(const tracked_pose_t& m);
  void on_robot_state(const joint_state_t& m);
  // True once a HAND_POSE (any status) of that image has been seen.
  bool has_hand_pose_for(int64_t image_utime) const;
  // The hand's pose in the image of that capture time, or nothing; counts.
  std::optional<MatchedHand> match(int64_t image_utime);
  // The nominal cMh of a joint state (throws RobotModelError without a model,
  // or std::invalid_argument when a joint of the chains is missing).
  vpHomogeneousMatrix nominal_cMh(const joint_state_t& s) const;

  const HandMatchCounts& counts() const { return counts_; }
  const HandPoseMatchParams& params() const { return params_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  HandPoseMatchParams params_;
  std::optional<KinematicChain> head_, grip_;
  std::deque<tracked_pose_t> hands_;
  std::deque<joint_state_t> states_;
  HandMatchCounts counts_;
};

}  // namespace vsgrasp::object
