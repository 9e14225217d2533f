#include "vsgrasp/sim_physics/box_pusher.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace vsgrasp::sim {

void BoxPusher::start(const Eigen::Vector2d& from, const Eigen::Vector2d& d, double speed, double t0) {
  active_ = true;
  from_ = from;
  d_ = d;
  speed_ = speed;
  t0_ = t0;
  const double length = d.norm();
  // Full speed needs speed^2 / a of the length to speed up and slow down.
  peak_ = std::min(speed, std::sqrt(kAcceleration * length));
  ramp_ = peak_ / kAcceleration;
  duration_ = ramp_ + length / peak_;
}

namespace {
// Distance along the push and speed at time tau of a trapezoid: `ramp` s at
// `a` up to `peak`, cruise, `ramp` s down, `duration` s in all.
std::pair<double, double> trapezoid(double tau, double a, double ramp, double peak, double duration) {
  if (tau <= 0) return {0.0, 0.0};
  const double length = peak * (duration - ramp);
  if (tau >= duration) return {length, 0.0};
  if (tau < ramp) return {0.5 * a * tau * tau, a * tau};
  const double left = duration - tau;
  if (left < ramp) return {length - 0.5 * a * left * left, a * left};
  return {0.5 * a * ramp * ramp + peak * (tau - ramp), peak};
}
}  // namespace

Eigen::Vector2d BoxPusher::reference(double t) const {
  const double length = d_.norm();
  if (length <= 0) return from_;
  const double s = trapezoid(t - t0_, kAcceleration, ramp_, peak_, duration_).first;
  return from_ + (s / length) * d_;
}

Eigen::Vector2d BoxPusher::reference_velocity(double t) const {
  const double length = d_.norm();
  if (length <= 0) return Eigen::Vector2d::Zero();
  return (trapezoid(t - t0_, kAcceleration, ramp_, peak_, duration_).second / length) * d_;
}

Eigen::Vector2d BoxPusher::force(double t, const Eigen::Vector2d& p, const Eigen::Vector2d& v, double mass,
                                 double friction_accel) {
  if (!active_) return Eigen::Vector2d::Zero();
  const Eigen::Vector2d e = reference(t) - p, vr = reference_velocity(t);
  const double after = t - t0_ - duration_;
  if (after >= 0 && ((e.norm() < 1e-3 && v.norm() < 5e-3) || after > kSettleTime)) {
    active_ = false;
    return Eigen::Vector2d::Zero();
  }
  // The sliding friction is fed forward while the reference moves; the
  // tracking takes the rest (and the static friction once it stops).
  Eigen::Vector2d a = kStiffness * e + kDamping * (vr - v);
  if (vr.norm() > 0) a += friction_accel * vr.normalized();
  // At most three times what gravity would give: a hand that holds the box
  // is not torn open.
  const double cap = friction_accel + 2 * 9.81;
  if (a.norm() > cap) a *= cap / a.norm();
  return mass * a;
}

}  // namespace vsgrasp::sim
