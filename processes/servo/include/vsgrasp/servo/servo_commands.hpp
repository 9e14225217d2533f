#pragma once
// What one cycle of the servo commands: joint and base velocities, and the
// hand order. Every command carries the utime of the image it answers.
#include <Eigen/Core>
#include <cstdint>

namespace vsgrasp::servo {

struct Motion {
  Eigen::VectorXd arm = Eigen::VectorXd::Zero(5);  // kArmJoints, rad/s
  Eigen::Vector2d head = Eigen::Vector2d::Zero();  // HeadYaw, HeadPitch, rad/s
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // vx, vy (m/s), wz (rad/s), base frame
  void stop() {
    arm.setZero();
    head.setZero();
    base.setZero();
  }
  bool finite() const { return arm.allFinite() && head.allFinite() && base.allFinite(); }
};

struct ServoCommands : Motion {
  int64_t source_utime = 0;
  bool send_hand = false;  // a hand order exists
  int8_t hand_mode = 0;    // hand_command_t::MODE_OPEN / MODE_CLOSE
};

}  // namespace vsgrasp::servo
