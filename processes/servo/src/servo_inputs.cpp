#include "vsgrasp/servo/servo_inputs.hpp"

#include <cmath>

#include "vsgrasp/servo/nominal_kinematics.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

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

std::string accept_tracked_pose(const tracked_pose_t& m, const char* child, const char* what, int64_t now,
                                int64_t future_bound, PoseInput* p) {
  std::string why = check_tracked_pose(m, child);
  if (why.empty() && p->received && m.source_utime <= p->source_utime)
    why = std::string("not newer than the last ") + what + " pose";
  if (why.empty() && now > 0 && m.source_utime > now + future_bound) why = "from the future";
  if (!why.empty()) return why;
  p->received = true;
  p->status = m.status;
  p->source_utime = m.source_utime;
  p->reason = m.reason;
  p->M = m.status == tracked_pose_t::STATUS_TRACKING ? to_vp(m.pose) : vpHomogeneousMatrix();
  p->far.reset();
  if (m.status == tracked_pose_t::STATUS_INITIALISING && (m.detector == "far-keypoints" || m.detector == "far-texture") && is_valid_pose(m.pose) &&
      m.pose.translation[2] > 0.05 && m.pose.translation[2] < 5.0)
    p->far = to_vp(m.pose);
  return "";
}

std::string accept_robot_state(const joint_state_t& m, const RobotModel& model, int64_t now, int64_t future_bound,
                               RobotInput* r) {
  RobotInput parsed;
  std::string why = read_joint_state(m, model, &parsed);
  if (why.empty() && now > 0 && m.utime > now + future_bound) why = "from the future";
  if (why.empty() && r->received && m.utime < r->utime) why = "older than the last robot state";
  if (!why.empty()) return why;
  *r = parsed;
  return "";
}

}  // namespace vsgrasp::servo
