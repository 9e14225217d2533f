// HOLD and the time-outs, checked in every running cycle before the state's
// body. A state whose needs (stage_needs.hpp) are not met goes to HOLD: zero
// velocity in that very cycle; so does, in follow mode's ARM_SERVO, an object
// pose that contradicts the followed one (stages/follow.hpp). HOLD resumes the held state, with its progress,
// as soon as they are met again, and fails after hold_timeout. The time spent
// in HOLD does not count against the held state's own time-out. The one
// motion in HOLD is the head's, held from PBVS's BASE_APPROACH: back towards
// where the object was last tracked (hold_head).
#include "stages/hold.hpp"

#include <cmath>

#include "stages/follow.hpp"
#include "stages/motion.hpp"
#include "text.hpp"
#include "vsgrasp/servo/stage_needs.hpp"

namespace vsgrasp::servo::stages {

using S = servo_status_t;

double state_timeout(State s, const ServoConfig& c) {
  switch (s) {
    case S::STATE_ACQUIRE: return c.acquire_timeout;
    case S::STATE_BASE_APPROACH: return c.base_timeout;
    case S::STATE_ARM_PREPARE: return c.prepare_timeout;
    case S::STATE_ARM_SERVO: return c.arm_timeout;
    case S::STATE_GRASP: return c.grasp_timeout;
    case S::STATE_LIFT: return c.lift_timeout;
    default: return INFINITY;
  }
}

Guard guard(const ServoState& s, const ServoConfig& config, int64_t now) {
  using A = Guard::Action;
  if (s.state == S::STATE_HOLD) {
    // The scratch is still the held stage's, and so is its phase.
    std::string why = unmet_need(stage_needs(s.hold.resume, config.mode, s.phase()), s.inputs, config, now);
    if (why.empty()) why = follow_contradiction(s, config, s.hold.resume);
    const double held = static_cast<double>(now - s.hold.since) * 1e-6;
    if (why.empty()) return {A::Resume, "inputs back after " + fixed(held, 2) + " s in HOLD"};
    if (held > config.hold_timeout) return {A::Fail, "gave up after " + fixed(held, 1) + " s in HOLD: " + why};
    if (why != s.hold.reason) return {A::UpdateReason, why};
    return {};
  }
  std::string why = unmet_need(stage_needs(s.state, config.mode, s.phase()), s.inputs, config, now);
  if (why.empty()) why = follow_contradiction(s, config, s.state);
  if (!why.empty()) return {A::EnterHold, why};
  const double t = s.time_in_state(now);
  if (t > state_timeout(s.state, config))
    return {A::Fail, std::string("time-out in ") + state_name(s.state) + " after " + fixed(t, 1) + " s"};
  return {};
}

namespace {
// HOLD's first half second is still (the tracker re-detects the box where it
// lost it, if it can); the head turns back only after it.
constexpr double kLookBackAfter = 0.5;  // s in HOLD
}  // namespace

Eigen::Vector2d hold_head(const StageContext& c, const ServoState& s) {
  if (s.state != S::STATE_HOLD || s.hold.resume != S::STATE_BASE_APPROACH || c.open_loop()) return Eigen::Vector2d::Zero();
  const auto* b = std::get_if<BaseApproachScratch>(&s.scratch);
  // Only for an object that is not TRACKING (lost, initialising), on fresh joint readings.
  if (!b || !b->wMo_seen || !c.in.robot.received || c.in.object.tracking() ||
      (c.now - s.hold.since) * 1e-6 < kLookBackAfter || (c.now - c.in.robot.utime) * 1e-6 > c.config.stale_bound)
    return Eigen::Vector2d::Zero();
  // The object in the torso frame at the latest head and odometry readings.
  const vpHomogeneousMatrix tMo = c.kin.bMt().inverse() * wMb(c.in.robot).inverse() * *b->wMo_seen;
  return head_look_at(c, Eigen::Vector3d(tMo[0][3], tMo[1][3], tMo[2][3]));
}

}  // namespace vsgrasp::servo::stages
