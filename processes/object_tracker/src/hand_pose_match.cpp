#include "vsgrasp/object_tracker/hand_pose_match.hpp"

#include <cstdlib>
#include <stdexcept>

#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::object {

HandPoseMatch::HandPoseMatch(std::shared_ptr<const RobotModel> model, HandPoseMatchParams params)
    : model_(std::move(model)), params_(params) {
  if (model_) {
    head_ = model_->chain("torso", "CameraBottom_optical_frame");
    grip_ = model_->chain("torso", "r_gripper");
  }
}

void HandPoseMatch::on_hand_pose(const tracked_pose_t& m) {
  hands_.push_back(m);
  while (hands_.size() > params_.keep) hands_.pop_front();
}

void HandPoseMatch::on_robot_state(const joint_state_t& m) {
  states_.push_back(m);
  while (states_.size() > params_.keep) states_.pop_front();
}

bool HandPoseMatch::has_hand_pose_for(int64_t image_utime) const {
  for (auto it = hands_.rbegin(); it != hands_.rend(); ++it)
    if (it->source_utime == image_utime) return true;
  return false;
}

vpHomogeneousMatrix HandPoseMatch::nominal_cMh(const joint_state_t& s) const {
  if (!head_ || !grip_) throw RobotModelError("no robot model for the joints' hand pose");
  auto values = [&](const KinematicChain& c) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(c.dof()));
    for (std::size_t i = 0; i < c.dof(); ++i) {
      bool found = false;
      for (std::size_t k = 0; k < s.name.size() && k < s.position.size(); ++k)
        if (s.name[k] == c.joint_names()[i]) {
          q[static_cast<Eigen::Index>(i)] = s.position[k];
          found = true;
          break;
        }
      if (!found) throw std::invalid_argument("ROBOT_STATE has no joint " + c.joint_names()[i]);
    }
    return q;
  };
  const Eigen::Isometry3d tMc = head_->fk(values(*head_)), tMh = grip_->fk(values(*grip_));
  return to_vp(to_pose(Eigen::Isometry3d(tMc.inverse() * tMh)));
}

std::optional<MatchedHand> HandPoseMatch::match(int64_t image_utime) {
  bool seen = false;
  for (auto it = hands_.rbegin(); it != hands_.rend(); ++it) {
    if (it->source_utime != image_utime) continue;
    seen = true;
    if (it->status == tracked_pose_t::STATUS_TRACKING && is_valid_pose(it->pose)) {
      ++counts_.hand;
      return MatchedHand{to_vp(it->pose), params_.hand_margin_m, MatchedHand::Source::HandTracker};
    }
    break;
  }
  if (seen) ++counts_.hand_lost;
  else ++counts_.mismatched;
  if (head_ && grip_) {
    const joint_state_t* best = nullptr;
    int64_t best_dt = 0;
    for (const auto& s : states_) {
      const int64_t dt = std::llabs(s.utime - image_utime);
      if (dt <= params_.state_bound_us && (!best || dt < best_dt)) best = &s, best_dt = dt;
    }
    if (best) {
      try {
        const vpHomogeneousMatrix cMh = nominal_cMh(*best);
        ++counts_.model;
        return MatchedHand{cMh, params_.model_margin_m, MatchedHand::Source::Model};
      } catch (const std::exception&) {
        // a state without the arm's or the head's joints: no mask from it
      }
    }
  }
  ++counts_.none;
  return std::nullopt;
}

}  // namespace vsgrasp::object
