#pragma once
// The servo's view of its inputs: the latest valid object pose, hand pose and
// robot state, each checked on arrival. A message that is malformed (NaN or
// non-rotation pose, arrays that disagree, unknown joints, wrong frames) is
// refused whole, counted, and never replaces the last good input.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::servo {

struct PoseInput {
  bool received = false;
  int8_t status = tracked_pose_t::STATUS_LOST;
  int64_t source_utime = 0;
  vpHomogeneousMatrix M;  // cMo or cMh; identity unless TRACKING
  std::string reason;
  bool tracking() const { return received && status == tracked_pose_t::STATUS_TRACKING; }
};

struct RobotInput {
  bool received = false;
  int64_t utime = 0;
  Eigen::VectorXd arm = Eigen::VectorXd::Zero(5);  // kArmJoints order
  Eigen::Vector2d head = Eigen::Vector2d::Zero();   // HeadYaw, HeadPitch
  double hand = 1.0;                                // RHand, 0 closed .. 1 open
  Eigen::Vector3d odometry = Eigen::Vector3d::Zero();  // base x, y (m), yaw (rad) in the odometry frame
};

// "" if the message is acceptable, else why not. `child` is "o" or "h".
std::string check_tracked_pose(const tracked_pose_t& m, const std::string& child);
// Reads the arm, head and hand joints; "" or why the message is refused
// (arrays disagree, a non-finite value, a joint the model does not know, a
// required joint missing).
std::string read_joint_state(const joint_state_t& m, const RobotModel& model, RobotInput* out);

}  // namespace vsgrasp::servo
