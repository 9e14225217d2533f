// Follow mode's cycle (follow.hpp). The base stands still from ARM_PREPARE
// on, so the torso frame is the world's: the followed object is kept there,
// and a push moves the grasp pose, the pre-grasp pose and the rise via point
// by the same displacement. A box pushed beyond the arm's reach from where
// the base stands sends the servo back to BASE_APPROACH: stage 1 drives to
// the box where it is now (and the arm to the carry posture), then
// ARM_PREPARE plans afresh.
#include "stages/follow.hpp"

#include <algorithm>
#include <cmath>
#include <visp3/core/vpRxyzVector.h>

#include "stages/motion.hpp"
#include "stages/reach.hpp"
#include "text.hpp"
#include "vsgrasp/servo/stage_needs.hpp"

namespace vsgrasp::servo::stages {

using S = servo_status_t;

namespace {

// The tracked object put back on the table (torso frame): a box slides and
// turns about the vertical, it does not rise, sink or tilt. Its origin moved
// along the camera's ray through it to the height of the plan's look (the
// model-based tracker's error after a push or under the hand is mostly along
// that ray, its depth: 2-3 cm while the image position is right), and its
// rotation the look's, turned about the vertical by the tracked change of yaw.
vpHomogeneousMatrix on_table(const vpHomogeneousMatrix& tMc, const vpHomogeneousMatrix& tMo,
                             const vpHomogeneousMatrix& tMo_look) {
  const vpTranslationVector C = tMc.getTranslationVector(), P = tMo.getTranslationVector();
  const vpTranslationVector d = P - C;
  double s = 1;
  if (std::abs(d[2]) > 0.1 * d.frobeniusNorm()) s = std::clamp((tMo_look[2][3] - C[2]) / d[2], 0.5, 2.0);
  const vpTranslationVector t = C + d * s;
  const double yaw = std::atan2(tMo[1][0], tMo[0][0]) - std::atan2(tMo_look[1][0], tMo_look[0][0]);
  const vpRotationMatrix R = vpRotationMatrix(vpRxyzVector(0, 0, yaw)) * tMo_look.getRotationMatrix();
  return vpHomogeneousMatrix(t, R);
}

// What one gated pose did to the counts (stage 1's gate and stage 2's follow alike).
void count_verdict(ObjectFollow::Verdict v, FollowCounts& counts) {
  if (v == ObjectFollow::Verdict::Contradicted || v == ObjectFollow::Verdict::Reanchored) ++counts.contradicted;
  if (v == ObjectFollow::Verdict::Reanchored) ++counts.reanchors;
}
}  // namespace

bool follows_object(const ServoConfig& config, State state, Phase phase) {
  if (config.latch_object || config.mode != ServoMode::Pbvs) return false;
  return state == S::STATE_ARM_SERVO ||
         (state == S::STATE_ARM_PREPARE && (phase == Phase::Rise || phase == Phase::Across));
}

std::optional<Transition> follow_object(const StageContext& c, GraspPlan& plan, FollowCounts& counts) {
  const ServoConfig& k = c.config;
  ObjectFollow& f = plan.follow;
  const PoseInput& o = c.in.object;
  if (!f.anchored()) {
    // The plan's look: tMo = tMc(head at the latch) cMo_latched (arm_prepare.cpp).
    const vpHomogeneousMatrix tMo = c.kin.tMc(plan.head_at_latch) * plan.cMo_latched;
    f = ObjectFollow(k.follow_options());
    f.anchor(tMo, o.source_utime);
    plan.tMo_reach_checked = tMo;
    return std::nullopt;
  }
  if (o.tracking() && o.source_utime > f.last_utime() && pose_problem(o, "object", c.now, k.stale_bound).empty()) {
    const vpHomogeneousMatrix tMc = c.kin.tMc(head_at(c, o.source_utime));
    const vpHomogeneousMatrix tMo = on_table(tMc, tMc * o.M, c.kin.tMc(plan.head_at_latch) * plan.cMo_latched);
    count_verdict(f.update(tMo, o.source_utime), counts);
  }
  if (f.contradicted()) return std::nullopt;
  const double moved = ObjectFollow::distance(f.tMo(), plan.tMo_reach_checked);
  if (moved < k.follow_reach_check_distance) return std::nullopt;
  // The grasp pose and the pre-grasp pose moved with the followed object on
  // the table: a box slides and turns about the vertical, it does not tilt (a
  // tilt in the tracked pose is the tracker's error; the IK of a tilted
  // pre-grasp pose can fail where the box is in reach).
  const vpHomogeneousMatrix shift = planar_pose(f.tMo()) * planar_pose(plan.tMo_reach_checked).inverse();
  const vpHomogeneousMatrix tMh_grasp = shift * plan.tMh_grasp;
  const vpHomogeneousMatrix tMh_pre = shift * plan.tMh_pre;
  const double e = std::max(reach_error(c, tMh_pre), reach_error(c, tMh_grasp));
  const vpHomogeneousMatrix tMo_look = c.kin.tMc(plan.head_at_latch) * plan.cMo_latched;
  const std::string far = fixed(ObjectFollow::distance(f.tMo(), tMo_look) * 1e3, 0) + " mm";
  if (e > k.reach_tolerance) {
    if (counts.reapproaches >= static_cast<uint64_t>(k.follow_max_reapproaches))
      return Transition{S::STATE_FAILED, "the object moved " + far + " out of the arm's reach (IK " + fixed(e * 1e3) +
                                             " mm) after " + std::to_string(counts.reapproaches) + " re-approaches"};
    ++counts.reapproaches;
    return Transition{S::STATE_BASE_APPROACH, "the object moved " + far + " out of the arm's reach (IK " +
                                                  fixed(e * 1e3) + " mm): re-approach " +
                                                  std::to_string(counts.reapproaches)};
  }
  // Within reach: the waypoints move with the object.
  plan.tMh_grasp = tMh_grasp;
  plan.tMh_pre = tMh_pre;
  plan.tMh_up = shift * plan.tMh_up;
  plan.tMo_reach_checked = f.tMo();
  return std::nullopt;
}

Transition approach_stalled(const StageContext& c, const GraspPlan& plan, FollowCounts& counts, const std::string& stall) {
  const ServoConfig& k = c.config;
  const std::string same = ": a re-approach would stand the base where it stands";
  if (!follows_object(k, S::STATE_ARM_SERVO, Phase::Approach))
    return Transition{S::STATE_FAILED, stall + "; the object is latched" + same};
  const vpHomogeneousMatrix tMo_look = c.kin.tMc(plan.head_at_latch) * plan.cMo_latched;
  const double moved = plan.follow.anchored() ? ObjectFollow::distance(plan.follow.tMo(), tMo_look) : 0.0;
  const std::string far = fixed(moved * 1e3, 0) + " mm";
  if (moved <= k.base_tolerance_translation)
    return Transition{S::STATE_FAILED, stall + "; the object moved " + far + " since the look" + same};
  if (counts.reapproaches >= static_cast<uint64_t>(k.follow_max_reapproaches))
    return Transition{S::STATE_FAILED, stall + "; the object moved " + far + ", after " +
                                           std::to_string(counts.reapproaches) + " re-approaches"};
  ++counts.reapproaches;
  return Transition{S::STATE_BASE_APPROACH,
                    stall + "; the object moved " + far + ": re-approach " + std::to_string(counts.reapproaches)};
}

bool retreat(const StageContext& c, FollowRetreat& r, const Eigen::VectorXd& q_carry, Motion* m) {
  const ServoConfig& k = c.config;
  *m = Motion{};
  const double t = static_cast<double>(c.now - r.since) * 1e-6;
  if (!r.up) {
    double dist = 0;
    m->arm = cartesian_move(c, r.tMh_up, &dist);
    if (dist < k.cartesian_tolerance || t > k.follow_retreat_time) {
      r.up = true;
      r.since = c.now;
    }
    return false;
  }
  m->arm = joint_move(c, q_carry);
  if ((q_carry - c.in.robot.arm).cwiseAbs().maxCoeff() < k.follow_retreat_carry_tolerance || t > k.follow_retreat_time) {
    m->arm.setZero();
    return true;
  }
  return false;
}

bool gates_base_approach(const ServoConfig& config, State state) {
  return !config.latch_object && config.mode == ServoMode::Pbvs && state == S::STATE_BASE_APPROACH;
}

void gate_base_object(const StageContext& c, BaseApproachScratch& s, FollowCounts& counts) {
  const ServoConfig& k = c.config;
  const RobotInput& robot = c.in.robot;
  // The odometry of the last second, for the images' capture times.
  if (robot.received && (s.odometry.empty() || robot.utime > s.odometry.back().first))
    s.odometry.emplace_back(robot.utime, robot.odometry);
  while (s.odometry.size() > 2 && s.odometry.front().first < robot.utime - 1'000'000)
    s.odometry.erase(s.odometry.begin());
  const PoseInput& o = c.in.object;
  if (!o.tracking() || o.source_utime <= s.follow.last_utime() || !pose_problem(o, "object", c.now, k.stale_bound).empty())
    return;
  // The latest reading at or before the capture (else the oldest kept).
  Eigen::Vector3d odometry = s.odometry.empty() ? robot.odometry : s.odometry.front().second;
  for (const auto& [utime, xyz] : s.odometry)
    if (utime <= o.source_utime) odometry = xyz;
  const vpHomogeneousMatrix wMb_then(odometry[0], odometry[1], 0, 0, 0, odometry[2]);
  const vpHomogeneousMatrix wMo = wMb_then * c.kin.bMc(head_at(c, o.source_utime)) * o.M;
  if (!s.follow.anchored()) {
    // The base's own motion widens the bound: in the odometry frame the
    // tracker lags the ego-motion of an accelerating, turning base by
    // centimetres (false contradictions at follow_max_speed alone); a jump of
    // the tracked pose beyond that (a wrong minimum, a flip) still holds it.
    ObjectFollowOptions options = k.follow_options();
    options.max_speed += k.base_max_linear;
    options.max_angular_speed += k.base_max_angular;
    s.follow = ObjectFollow(options);
    s.follow.anchor(wMo, o.source_utime);
    return;
  }
  count_verdict(s.follow.update(wMo, o.source_utime), counts);
}

std::string follow_contradiction(const ServoState& s, const ServoConfig& config, State state) {
  if (config.latch_object || config.mode != ServoMode::Pbvs) return "";
  const ObjectFollow* f = nullptr;
  if (state == S::STATE_ARM_SERVO && s.run.plan) f = &s.run.plan->follow;
  if (state == S::STATE_BASE_APPROACH)
    if (const auto* b = std::get_if<BaseApproachScratch>(&s.scratch)) f = &b->follow;
  if (!f || !f->contradicted()) return "";
  return f->contradiction() + "; " + std::to_string(s.run.follow.contradicted) + " contradicted so far";
}

}  // namespace vsgrasp::servo::stages
