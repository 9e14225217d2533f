#include "vsgrasp/servo/servo_inputs.hpp"

#include <cmath>

#include "vsgrasp/common/pose_convert.hpp"
#include "vsgrasp/servo/nominal_kinematics.hpp"

namespace vsgrasp::servo {

std::string check_tracked_pose(const tracked_pose_t& m, const std::string& child) {
  if (m.status != tracked_pose_t::STATUS_LOST && m.status != tracked_pose_t::STATUS_TRACKING &&
      m.status != tracked_pose_t::STATUS_INITIALISING)
    return "unknown status " + std::to_string(m.status);
  if (m.source_utime <= 0) return "no source image utime";
  if (m.parent_frame != "c" || m.child_frame != child)
    return "frames '" + m.parent_frame + "' -> '" + m.child_frame + "', expected 'c' -> '" + child + "'";
  if (m.status == tracked_pose_t::STATUS_TRACKING) {
    if (!is_valid_pose(m.pose)) return "pose is not finite or not a rotation";
    const double z = m.pose.translation[2];
    if (!(z > 0.05 && z < 5.0)) return "pose is not in front of the camera (z " + std::to_string(z) + " m)";
  }
  return "";
}

std::string read_joint_state(const joint_state_t& m, const RobotModel& model, RobotInput* out) {
  const std::size_t n = m.name.size();
  if (m.num_joints < 0 || static_cast<std::size_t>(m.num_joints) != n || m.position.size() != n)
    return "joint arrays disagree";
  if (m.utime <= 0) return "no utime";
  RobotInput r;
  int found_arm = 0, found_head = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!model.has_joint(m.name[i])) return "unknown joint '" + m.name[i] + "'";
    if (!std::isfinite(m.position[i])) return "joint '" + m.name[i] + "' position is not finite";
    for (std::size_t k = 0; k < kArmJoints.size(); ++k)
      if (m.name[i] == kArmJoints[k]) {
        r.arm[static_cast<Eigen::Index>(k)] = m.position[i];
        ++found_arm;
      }
    for (std::size_t k = 0; k < kHeadJoints.size(); ++k)
      if (m.name[i] == kHeadJoints[k]) {
        r.head[static_cast<Eigen::Index>(k)] = m.position[i];
        ++found_head;
      }
    if (m.name[i] == "RHand") r.hand = m.position[i];
  }
  if (found_arm != 5 || found_head != 2) return "arm or head joints missing";
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(m.base_odometry[i])) return "base odometry is not finite";
    r.odometry[i] = m.base_odometry[i];
  }
  r.received = true;
  r.utime = m.utime;
  *out = r;
  return "";
}

}  // namespace vsgrasp::servo
