#pragma once
// The hand pose the joints predict: cMh = tMc(head)^-1 tMh(arm) through the
// nominal model of the URDF (torso -> camera optical frame over HeadYaw and
// HeadPitch, torso -> r_gripper over the arm). It is off by the calibration
// error (encoder offsets, link lengths): the model-based hand tracker starts
// from it, never publishes it. ROBOT_STATE readings are kept for a short time
// so that an image is matched with the reading nearest its capture time.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"

namespace vsgrasp::hand {

struct HandPrediction {
  vpHomogeneousMatrix tMc, tMh;  // torso -> camera, torso -> hand, nominal model
  int64_t utime = 0;             // of the joint reading
  vpHomogeneousMatrix cMh() const { return tMc.inverse() * tMh; }
};

class HandPosePrediction {
 public:
  explicit HandPosePrediction(std::shared_ptr<const RobotModel> model, const std::string& camera_link = "CameraBottom_optical_frame",
                              const std::string& hand_link = "r_gripper", const std::string& torso_link = "torso");
  // A joint reading; false (and *why) when it lacks a head or arm joint or
  // holds a non-finite angle: it is not kept.
  bool add(const joint_state_t& js, std::string* why = nullptr);
  // The kept reading nearest utime, if one is within max_gap_us of it.
  std::optional<HandPrediction> at(int64_t utime, int64_t max_gap_us) const;
  // From joint angles (head: the camera chain's joints, arm: the hand chain's).
  HandPrediction from_joints(const Eigen::VectorXd& head_q, const Eigen::VectorXd& arm_q, int64_t utime = 0) const;
  const KinematicChain& head() const { return head_; }
  const KinematicChain& arm() const { return arm_; }
  std::size_t kept() const { return history_.size(); }

 private:
  std::shared_ptr<const RobotModel> model_;
  KinematicChain head_, arm_;
  std::deque<HandPrediction> history_;  // by utime, the last 2 s
};

}  // namespace vsgrasp::hand
