#pragma once
// Pushes the box along the table through the physics, as a finger pushing
// it low on its side would: a horizontal force near the box's bottom drives
// it along a reference that moves from where the box was at `speed` to the
// displacement asked for, then holds it there until it settles. The box keeps
// its mass, its friction on the table and its contacts (a hand that holds it
// resists), so its position over time is continuous and its velocity finite:
// nothing is teleported. The reference speeds up and slows down at
// kAcceleration, as a finger does: a reference that starts at full speed asks
// the tracking for 120 m/s^2 x speed at once (12 m/s^2 at 0.1 m/s), and a
// 43 mm box 141 mm tall tips backwards from about 3 m/s^2.
#include <Eigen/Core>
#include <string>

#include "vsgrasp/sim_scenario/push_limits.hpp"

namespace vsgrasp::sim {

class BoxPusher {
 public:
  // Gains of the reference's tracking: 60 rad/s, critically damped.
  static constexpr double kStiffness = 3600.0;  // 1/s^2
  static constexpr double kDamping = 120.0;     // 1/s
  static constexpr double kSettleTime = 1.0;    // s after the reference stops, at most
  // The reference's acceleration and deceleration (m/s^2): a third of what
  // tips the box over its narrowest base (g * 21.5 mm / 65.5 mm: the push 5 mm
  // above the bottom, the centre of mass 70.5 mm). At 1.5 a push at 0.5 m/s
  // still tilted it 2.8 deg; at 1.0 none tilts it 0.5 deg
  // (SimDisturbances.APushSquareOnAFaceSlidesTheBoxUpright).
  static constexpr double kAcceleration = 1.0;

  // Starts a push of the box at `from` (world xy) by `d` at `speed` at time t0
  // (replaces one under way). The arguments must pass push_refusal().
  void start(const Eigen::Vector2d& from, const Eigen::Vector2d& d, double speed, double t0);
  void stop() { active_ = false; }
  bool active() const { return active_; }
  // The reference at time t (world xy) and its velocity: a trapezoid in speed
  // (kAcceleration up to `speed`, then down), a triangle for a short push.
  Eigen::Vector2d reference(double t) const;
  Eigen::Vector2d reference_velocity(double t) const;
  Eigen::Vector2d end() const { return from_ + d_; }
  // The horizontal force (N, world) on the box at time t from its position
  // and velocity (world xy), `mass` (kg) and the deceleration its sliding
  // friction gives (m/s^2: mu g). Ends the push once the reference has
  // stopped and the box has settled on it (1 mm, 5 mm/s) or kSettleTime later.
  Eigen::Vector2d force(double t, const Eigen::Vector2d& p, const Eigen::Vector2d& v, double mass, double friction_accel);

 private:
  bool active_ = false;
  Eigen::Vector2d from_ = Eigen::Vector2d::Zero(), d_ = Eigen::Vector2d::Zero();
  double speed_ = 0, t0_ = 0, duration_ = 0;
  double ramp_ = 0;  // s of speeding up (and of slowing down)
  double peak_ = 0;  // m/s: speed_, or less when the push is too short to reach it
};

}  // namespace vsgrasp::sim
