// Follow mode's cycle (follow.hpp). The base stands still from ARM_PREPARE
// on, so the torso frame is the world's: the followed object is kept there,
// and a push moves the grasp pose, the pre-grasp pose and the rise via point
// by the same displacement. A box pushed beyond the arm's reach from where
// the base stands sends the servo back to BASE_APPROACH: stage 1 drives to
// the box where it is now (and the arm to the carry posture), then
// ARM_PREPARE plans afresh.
#include "stages/follow.hpp"

#include "stages/motion.hpp"
#include "text.hpp"
#include "vsgrasp/robot_model/inverse_kinematics.hpp"
#include "vsgrasp/servo/stage_needs.hpp"

namespace vsgrasp::servo::stages {

using S = servo_status_t;

bool follows_object(const ServoConfig& config, State state, Phase phase) {
  if (config.latch_object || config.mode != ServoMode::Pbvs) return false;
  return state == S::STATE_ARM_SERVO ||
         (state == S::STATE_ARM_PREPARE && (phase == Phase::Rise || phase == Phase::Across));
}

double reach_error(const StageContext& c, const vpHomogeneousMatrix& tMh) {
  const ServoConfig& k = c.config;
  Eigen::VectorXd seed = Eigen::Map<const Eigen::VectorXd>(k.arm_ik_seed, 5);
  if (c.offset.arm_taught.size() == 5)
    for (Eigen::Index i = 0; i < 5; ++i) seed[i] = c.offset.arm_taught[static_cast<std::size_t>(i)];
  IkOptions o;
  o.weights = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(k.grasp_ik_weights);
  const IkResult holding_yaw = solve_ik(c.kin.gripper(), to_eigen(tMh), seed, o);
  o.weights[5] = k.control_rotation_z ? k.grasp_ik_weights[3] : k.grasp_ik_free_yaw_weight;
  return solve_ik(c.kin.gripper(), to_eigen(tMh), holding_yaw.q, o).position_error;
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
    const vpHomogeneousMatrix tMo = c.kin.tMc(head_at(c, o.source_utime)) * o.M;
    switch (f.update(tMo, o.source_utime)) {
      case ObjectFollow::Verdict::Contradicted: ++counts.contradicted; break;
      case ObjectFollow::Verdict::Reanchored:
        ++counts.contradicted;
        ++counts.reanchors;
        break;
      default: break;
    }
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

std::string follow_contradiction(const ServoState& s, const ServoConfig& config, State state) {
  if (config.latch_object || config.mode != ServoMode::Pbvs || state != S::STATE_ARM_SERVO || !s.run.plan ||
      !s.run.plan->follow.contradicted())
    return "";
  return s.run.plan->follow.contradiction() + "; " + std::to_string(s.run.follow.contradicted) +
         " contradicted so far";
}

}  // namespace vsgrasp::servo::stages
