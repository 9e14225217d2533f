#pragma once
// The servo's view of its inputs: the latest valid object pose, hand pose and
// robot state, each checked on arrival. A message that is malformed (NaN or
// non-rotation pose, arrays that disagree, unknown joints, wrong frames), out
// of order or from the future is refused whole, counted, and never replaces
// the last good input.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/servo/joint_history.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::servo {

struct PoseInput {
  bool received = false;
  int8_t status = tracked_pose_t::STATUS_LOST;
  int64_t source_utime = 0;
  vpHomogeneousMatrix M;  // cMo or cMh; identity unless TRACKING
  std::string reason;
  // INITIALISING with the object tracker's far fix (detector "far-keypoints",
  // object_tracker/far_fix.hpp): a coarse cMo that says where the box is seen,
  // for ACQUIRE to drive towards; never a pose to servo on.
  std::optional<vpHomogeneousMatrix> far;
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

struct InputRefusals {
  uint64_t object = 0, hand = 0, robot = 0, control = 0;
  std::string last;  // "<CHANNEL> refused: <why>" of the last one
};

// The latest accepted inputs.
struct ServoInputs {
  PoseInput object;  // cMo (OBJECT_POSE)
  PoseInput hand;    // cMh (HAND_POSE)
  RobotInput robot;  // ROBOT_STATE
  JointHistory joints;  // the accepted ROBOT_STATEs' arm and head joints of the last seconds
  InputRefusals refusals;
};

// "" if the message is acceptable, else why not. `child` is "o" or "h".
std::string check_tracked_pose(const tracked_pose_t& m, const std::string& child);
// Reads the arm, head and hand joints; "" or why the message is refused
// (arrays disagree, a non-finite value, a joint the model does not know, a
// required joint missing).
std::string read_joint_state(const joint_state_t& m, const RobotModel& model, RobotInput* out);

// The arrival checks of the servo (now: its clock, us, 0 while unknown):
// "" and *p (or *r) replaced, else why the message is refused. A pose must be
// well formed for its `child` frame ("o" or "h", named `what` in the reason),
// from an image newer than *p's, and not more than future_bound (us) after
// now; a robot state well formed, not older than *r's, and not from the future.
std::string accept_tracked_pose(const tracked_pose_t& m, const char* child, const char* what, int64_t now,
                                int64_t future_bound, PoseInput* p);
std::string accept_robot_state(const joint_state_t& m, const RobotModel& model, int64_t now, int64_t future_bound,
                               RobotInput* r);

}  // namespace vsgrasp::servo
