#pragma once
// What stands between a command message and the actuators, as on the robot:
// validation (known joints, matching arrays, finite values: otherwise the
// whole message is rejected and counted, and the robot holds), the velocity
// and acceleration limits, the tracking lag of the joint controllers, and
// the watchdog (a command older than its bound in sim time means zero).
//
// Two checks on the stamps of every valid velocity command, on the sim clock:
//  - late: a command whose own stamp (utime) is already older than the
//    watchdog when it arrives is refused (counted in `late`): the watchdog
//    would have stopped it, so it must not start the robot again;
//  - stale: an accepted command that moves something (a velocity not 0)
//    although it was computed (utime) more than `stale_bound` after the image
//    it came from (source_utime) is counted in `stale`: the controller acted on
//    stale data. Counted here, by the robot side, independently of the servo's
//    own checks. Commands stamped more than 1 s ahead of the simulator are on
//    another clock and not judged.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vsgrasp/base_command_t.hpp"
#include "vsgrasp/hand_command_t.hpp"
#include "vsgrasp/joint_command_t.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"

namespace vsgrasp::sim {

struct GateCounters {
  uint64_t accepted = 0;
  uint64_t rejected = 0;
  uint64_t watchdog_stops = 0;  // times a stale command was replaced by zero
  uint64_t late = 0;            // refused: older than the watchdog on arrival
  uint64_t stale = 0;           // accepted, moving, computed from an image older than the stale bound
};

// The servo's stale bound (processes/servo/servo.yaml), seconds.
constexpr double kDefaultStaleBound = 0.2;

// Stamp checks shared by the velocity gates: true if the command arrived
// older than the watchdog (count it as late and refuse it).
bool command_is_late(int64_t utime, int64_t now_utime, double watchdog_s);
// True if a moving command was computed from an image older than stale_bound.
bool command_is_stale(int64_t utime, int64_t source_utime, int64_t now_utime, double stale_bound_s);

// Joint velocity commands for a group of joints (the arm, the head).
class JointVelocityGate {
 public:
  JointVelocityGate(const RobotModel& model, std::vector<std::string> joints, double max_acceleration,
                    double watchdog_s = 0.2);
  const std::vector<std::string>& joints() const { return joints_; }
  // Returns false (and the reason) for a message it refuses; the previous
  // command then stays in force until the watchdog expires.
  bool accept(const joint_command_t& cmd, int64_t now_utime, std::string* why);
  // Advances the limited, lagged velocities by dt at sim time now.
  void update(int64_t now_utime, double dt, double lag_s);
  double velocity(const std::string& joint) const { return output_.at(joint); }
  const std::map<std::string, double>& velocities() const { return output_; }
  int64_t last_source_utime() const { return last_source_; }
  void reset();
  const GateCounters& counters() const { return counters_; }
  void set_stale_bound(double s) { stale_bound_s_ = s; }

 private:
  std::vector<std::string> joints_;
  std::map<std::string, double> max_velocity_, target_, limited_, output_;
  double max_acceleration_, watchdog_s_, stale_bound_s_ = kDefaultStaleBound;
  int64_t last_utime_ = -1, last_source_ = -1;
  bool expired_ = true;
  GateCounters counters_;
};

// Base velocity (vx, vy, wz) with Pepper's limits.
class BaseGate {
 public:
  explicit BaseGate(double max_linear = 0.55, double max_angular = 2.0, double max_linear_acc = 0.5,
                    double max_angular_acc = 1.5, double watchdog_s = 0.2);
  bool accept(const base_command_t& cmd, int64_t now_utime, std::string* why);
  void update(int64_t now_utime, double dt, double lag_s);
  const double* velocity() const { return output_; }
  int64_t last_source_utime() const { return last_source_; }
  void reset();
  const GateCounters& counters() const { return counters_; }
  void set_stale_bound(double s) { stale_bound_s_ = s; }

 private:
  double max_lin_, max_ang_, max_lin_acc_, max_ang_acc_, watchdog_s_, stale_bound_s_ = kDefaultStaleBound;
  double target_[3] = {0, 0, 0}, limited_[3] = {0, 0, 0}, output_[3] = {0, 0, 0};
  int64_t last_utime_ = -1, last_source_ = -1;
  bool expired_ = true;
  GateCounters counters_;
};

// Hand closure target: open, close, or a position in [0, 1].
class HandGate {
 public:
  bool accept(const hand_command_t& cmd, int64_t now_utime, std::string* why);
  double target() const { return target_; }
  int64_t last_source_utime() const { return last_source_; }
  void reset(double target) {
    target_ = target;
    last_source_ = -1;
  }
  const GateCounters& counters() const { return counters_; }

 private:
  double target_ = 1.0;
  int64_t last_source_ = -1;
  GateCounters counters_;
};

}  // namespace vsgrasp::sim
