#include "vsgrasp/sim_app/command_gate.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace vsgrasp::sim {

namespace {
double approach(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}
// First-order lag with time constant tau.
double lag_filter(double y, double u, double dt, double tau) { return tau <= 0 ? u : y + (u - y) * (dt / (tau + dt)); }
bool refuse(GateCounters& c, std::string* why, const std::string& w) {
  ++c.rejected;
  if (why) *why = w;
  return false;
}
}  // namespace

bool command_is_late(int64_t utime, int64_t now, double watchdog_s) {
  return static_cast<double>(now - utime) * 1e-6 > watchdog_s;
}

bool command_is_stale(int64_t utime, int64_t source_utime, int64_t now, double stale_bound_s) {
  if (utime > now + 1000000) return false;  // another clock: not judged
  return static_cast<double>(utime - source_utime) * 1e-6 > stale_bound_s;
}

JointVelocityGate::JointVelocityGate(const RobotModel& model, std::vector<std::string> joints, double max_acceleration,
                                     double watchdog_s)
    : joints_(std::move(joints)), max_acceleration_(max_acceleration), watchdog_s_(watchdog_s) {
  for (const auto& j : joints_) max_velocity_[j] = model.joint(j).max_velocity;
  reset();
}

void JointVelocityGate::reset() {
  for (const auto& j : joints_) target_[j] = limited_[j] = output_[j] = 0;
  last_utime_ = last_source_ = -1;
  expired_ = true;
}

bool JointVelocityGate::accept(const joint_command_t& cmd, int64_t now, std::string* why) {
  if (cmd.num_joints < 0 || cmd.name.size() != static_cast<std::size_t>(cmd.num_joints) ||
      cmd.velocity.size() != cmd.name.size())
    return refuse(counters_, why, "num_joints, names and velocities disagree");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < cmd.name.size(); ++i) {
    if (!max_velocity_.count(cmd.name[i])) return refuse(counters_, why, "unknown joint '" + cmd.name[i] + "'");
    if (!seen.insert(cmd.name[i]).second) return refuse(counters_, why, "joint '" + cmd.name[i] + "' given twice");
    if (!std::isfinite(cmd.velocity[i])) return refuse(counters_, why, "non-finite velocity for '" + cmd.name[i] + "'");
  }
  if (command_is_late(cmd.utime, now, watchdog_s_)) {
    ++counters_.late;
    if (why) *why = "older than the watchdog on arrival (" + std::to_string((now - cmd.utime) / 1000) + " ms)";
    return false;
  }
  bool moving = false;
  for (double v : cmd.velocity) moving = moving || v != 0.0;
  if (moving && command_is_stale(cmd.utime, cmd.source_utime, now, stale_bound_s_)) ++counters_.stale;
  // A command is the whole group's: joints it does not name stop.
  for (const auto& j : joints_) target_[j] = 0;
  for (std::size_t i = 0; i < cmd.name.size(); ++i) {
    const double vmax = max_velocity_[cmd.name[i]];
    target_[cmd.name[i]] = std::clamp(cmd.velocity[i], -vmax, vmax);
  }
  last_utime_ = now;
  last_source_ = cmd.source_utime;
  expired_ = false;
  ++counters_.accepted;
  return true;
}

void JointVelocityGate::update(int64_t now, double dt, double lag_s) {
  if (!expired_ && static_cast<double>(now - last_utime_) * 1e-6 > watchdog_s_) {
    expired_ = true;
    ++counters_.watchdog_stops;
  }
  for (const auto& j : joints_) {
    limited_[j] = approach(limited_[j], expired_ ? 0.0 : target_[j], max_acceleration_ * dt);
    output_[j] = lag_filter(output_[j], limited_[j], dt, lag_s);
  }
}

BaseGate::BaseGate(double max_linear, double max_angular, double max_linear_acc, double max_angular_acc, double watchdog_s)
    : max_lin_(max_linear), max_ang_(max_angular), max_lin_acc_(max_linear_acc), max_ang_acc_(max_angular_acc),
      watchdog_s_(watchdog_s) {}

void BaseGate::reset() {
  for (int i = 0; i < 3; ++i) target_[i] = limited_[i] = output_[i] = 0;
  last_utime_ = last_source_ = -1;
  expired_ = true;
}

bool BaseGate::accept(const base_command_t& cmd, int64_t now, std::string* why) {
  if (!std::isfinite(cmd.vx) || !std::isfinite(cmd.vy) || !std::isfinite(cmd.wz))
    return refuse(counters_, why, "non-finite base velocity");
  if (command_is_late(cmd.utime, now, watchdog_s_)) {
    ++counters_.late;
    if (why) *why = "older than the watchdog on arrival (" + std::to_string((now - cmd.utime) / 1000) + " ms)";
    return false;
  }
  const bool moving = cmd.vx != 0.0 || cmd.vy != 0.0 || cmd.wz != 0.0;
  if (moving && command_is_stale(cmd.utime, cmd.source_utime, now, stale_bound_s_)) ++counters_.stale;
  // Linear speed limited as a vector, keeping its direction.
  const double v = std::hypot(cmd.vx, cmd.vy), s = v > max_lin_ ? max_lin_ / v : 1.0;
  target_[0] = cmd.vx * s;
  target_[1] = cmd.vy * s;
  target_[2] = std::clamp(cmd.wz, -max_ang_, max_ang_);
  last_utime_ = now;
  last_source_ = cmd.source_utime;
  expired_ = false;
  ++counters_.accepted;
  return true;
}

void BaseGate::update(int64_t now, double dt, double lag_s) {
  if (!expired_ && static_cast<double>(now - last_utime_) * 1e-6 > watchdog_s_) {
    expired_ = true;
    ++counters_.watchdog_stops;
  }
  for (int i = 0; i < 3; ++i) {
    const double acc = i < 2 ? max_lin_acc_ : max_ang_acc_;
    limited_[i] = approach(limited_[i], expired_ ? 0.0 : target_[i], acc * dt);
    output_[i] = lag_filter(output_[i], limited_[i], dt, lag_s);
  }
}

bool HandGate::accept(const hand_command_t& cmd, int64_t now, std::string* why) {
  (void)now;
  switch (cmd.mode) {
    case hand_command_t::MODE_OPEN: target_ = 1.0; break;
    case hand_command_t::MODE_CLOSE: target_ = 0.0; break;
    case hand_command_t::MODE_POSITION:
      if (!std::isfinite(cmd.position) || cmd.position < 0 || cmd.position > 1)
        return refuse(counters_, why, "hand position must be in [0, 1]");
      target_ = cmd.position;
      break;
    default: return refuse(counters_, why, "unknown hand mode " + std::to_string(cmd.mode));
  }
  last_source_ = cmd.source_utime;
  ++counters_.accepted;
  return true;
}

}  // namespace vsgrasp::sim
