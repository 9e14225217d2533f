#include "servo_status.hpp"

#include "vsgrasp/servo/joint_limit_avoidance.hpp"

namespace vsgrasp::servo {

servo_status_t make_status(const ServoState& s, const ServoConfig& config, const NominalKinematics& kin,
                           const ServoCommands& c, int64_t now) {
  servo_status_t m;
  m.utime = now;
  m.source_utime = c.source_utime;
  m.iteration = s.iteration;
  m.state = s.state;
  m.state_name = state_name(s.state);
  m.previous_state = s.previous;
  m.transition_reason = s.transition_reason;
  m.stage = s.stage();
  m.mode = mode_name(config.mode);
  for (int i = 0; i < 6; ++i) m.error[i] = s.task.error[i];
  m.error_translation = s.task.error_translation;
  m.error_rotation = s.task.error_rotation;
  m.gain = s.task.gain;
  m.time_in_state = s.time_in_state(now);
  for (std::size_t i = 0; i < kArmJoints.size(); ++i) {
    m.command_name.push_back(kArmJoints[i]);
    m.command_velocity.push_back(c.arm[static_cast<Eigen::Index>(i)]);
  }
  for (std::size_t i = 0; i < kHeadJoints.size(); ++i) {
    m.command_name.push_back(kHeadJoints[i]);
    m.command_velocity.push_back(c.head[static_cast<Eigen::Index>(i)]);
  }
  const char* base_names[3] = {"base_vx", "base_vy", "base_wz"};
  for (int i = 0; i < 3; ++i) {
    m.command_name.push_back(base_names[i]);
    m.command_velocity.push_back(c.base[i]);
  }
  m.ncommand = static_cast<int32_t>(m.command_name.size());
  const RobotInput& robot = s.inputs.robot;
  m.min_joint_limit_margin =
      robot.received ? min_joint_limit_margin(robot.arm, kin.arm().lower(), kin.arm().upper()) : 0.0;
  m.failure_reason = s.failure_reason;
  return m;
}

}  // namespace vsgrasp::servo
