// ARM_PREPARE: from the end of stage 1 to the pre-grasp pose, on the nominal
// model, in four phases:
//   HeadToTaught  the head to the angles of the teach;
//   Look          looks at the object averaged and latched (the open loop:
//                 its one look), the taught offset's symmetric version chosen,
//                 the pre-grasp and grasp poses checked for reach, waypoints set;
//   Rise          the hand up to the pre-grasp height, short of the object
//                 (straight up first while it is below that height);
//   Across        across to the pre-grasp pose, hand open; ARM_SERVO once the
//                 hand is TRACKING there (the open loop goes on at once).
// PBVS hands over to ARM_SERVO earlier, in Rise or Across, as soon as the
// hand is TRACKING within handover_distance of the pre-grasp pose: stage 2's
// straight path at the pre-grasp height is Across's, on the measured hand.
// The looks pair each object pose with the head angles read when its image
// was captured (the image is older than the latest reading by the latency).
// The two waypoints keep the hand and its open fingers (they point forward,
// 8-10 cm past the palm) from sweeping through the object. Their moves keep
// the joints prepare_limit_margin off their limits (rates_off_limits).
#include <algorithm>
#include <cmath>

#include "stages/motion.hpp"
#include "stages/reach.hpp"
#include "stages/stage.hpp"
#include "text.hpp"
#include "vsgrasp/servo/joint_limit_avoidance.hpp"
#include "vsgrasp/servo/stage_needs.hpp"

namespace vsgrasp::servo::stages {

namespace {

using S = servo_status_t;

// Look: one more look, and once there are enough, the plan (else nullopt and
// *reach_error stays 0; a plan out of reach sets *reach_error instead).
std::optional<GraspPlan> look_and_plan(const StageContext& c, ArmPrepareScratch& s, const GraspRun& run,
                                       double* reach_error) {
  const ServoConfig& k = c.config;
  const RobotInput& robot = c.in.robot;
  const bool one_look = c.open_loop() && run.wMo_look;
  if (one_look) {
    s.looks.assign(1, c.kin.bMt().inverse() * wMb(robot).inverse() * *run.wMo_look);
  } else if (c.in.object.source_utime != s.last_look_utime) {
    s.looks.push_back(c.kin.tMc(head_at(c, c.in.object.source_utime)) * c.in.object.M);
    s.last_look_utime = c.in.object.source_utime;
  }
  if (!one_look && static_cast<int>(s.looks.size()) < (k.latch_object ? k.open_loop_object_frames : 1))
    return std::nullopt;
  const vpHomogeneousMatrix tMo = vpHomogeneousMatrix::mean(s.looks);
  GraspPlan plan;
  // The latched object: stage 2 uses this look (the object is static; the
  // head's later motion is carried by the nominal head model), not the
  // tracker's later poses, which the approaching hand occludes and drags
  // (ViSP's edges and KLT points lock onto the hand's outline).
  plan.head_at_latch = robot.head;
  plan.cMo_latched = c.kin.tMc(robot.head).inverse() * tMo;
  const Eigen::Vector2d head_taught(c.offset.head_yaw, c.offset.head_pitch);
  const vpHomogeneousMatrix tMh_taught = c.kin.tMc(head_taught) * c.offset.cMdBox * c.offset.oMh_star;
  plan.oMh_star = closest_symmetric_offset(c.offset.oMh_star, c.offset.symmetry_order, tMo, tMh_taught);
  // Reachability on the nominal model (stages/reach.hpp): the motion itself
  // follows the Cartesian waypoints.
  plan.tMh_grasp = tMo * plan.oMh_star;
  plan.tMh_pre = plan.tMh_grasp * tz(k.approach_height);
  const double e_pre = stages::reach_error(c, plan.tMh_pre), e_grasp = stages::reach_error(c, plan.tMh_grasp);
  if (e_pre > k.reach_tolerance || e_grasp > k.reach_tolerance) {
    *reach_error = std::max(e_pre, e_grasp);
    return std::nullopt;
  }
  // The rise via point: at the pre-grasp height, pulled back towards the torso.
  plan.tMh_up = plan.tMh_pre;
  const double r = std::hypot(plan.tMh_pre[0][3], plan.tMh_pre[1][3]);
  const double back = std::min(k.approach_back, k.approach_back_max_fraction * r);
  plan.tMh_up[0][3] -= back * plan.tMh_pre[0][3] / r;
  plan.tMh_up[1][3] -= back * plan.tMh_pre[1][3] / r;
  return plan;
}

// PBVS: ARM_SERVO once the hand is TRACKING (and fresh) within
// handover_distance of the pre-grasp pose on the nominal model.
std::optional<Transition> handover(const StageContext& c, const GraspPlan& plan) {
  if (c.open_loop() || !c.in.hand.tracking()) return std::nullopt;
  if (!pose_problem(c.in.hand, "hand", c.now, c.config.stale_bound).empty()) return std::nullopt;
  const vpHomogeneousMatrix tMh = c.kin.tMh(c.in.robot.arm);
  const double d = std::sqrt(std::pow(tMh[0][3] - plan.tMh_pre[0][3], 2) + std::pow(tMh[1][3] - plan.tMh_pre[1][3], 2) +
                             std::pow(tMh[2][3] - plan.tMh_pre[2][3], 2));
  if (d > c.config.handover_distance) return std::nullopt;
  return Transition{S::STATE_ARM_SERVO,
                    "hand TRACKING " + fixed(d * 1e3, 0) + " mm from the pre-grasp pose: stage 2 takes over"};
}

// The waypoint move's rates kept off the joint limits (rates_off_limits on
// the weighted nominal Jacobian of cartesian_move): the task is the twist the
// unbounded rates would give, the clamped joints' share of it is taken by the others.
Eigen::VectorXd off_limits(const StageContext& c, const Eigen::VectorXd& qdot) {
  const ServoConfig& k = c.config;
  const Eigen::VectorXd& q = c.in.robot.arm;
  const Eigen::Matrix<double, 6, 1> w = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(k.hand_move_weights);
  const Eigen::MatrixXd J = w.asDiagonal() * c.kin.gripper().jacobian_base(q);
  return rates_off_limits(J, J * qdot, qdot, q, c.kin.arm().lower(), c.kin.arm().upper(), k.prepare_limit_margin,
                          k.prepare_limit_gain);
}

// The arm still on its way to the carry posture (a fast base stops before
// the arm is there, the hand 15 cm low beside the box): more than
// carry_tolerance from it in some joint, and the hand below the rise's via
// point by more than rise_first_tolerance (the via point itself, before a plan).
bool short_of_carry(const StageContext& c, const Eigen::VectorXd& q_carry, const GraspRun& run) {
  const ServoConfig& k = c.config;
  if ((c.in.robot.arm - q_carry).cwiseAbs().maxCoeff() < k.carry_tolerance) return false;
  if (!run.plan) return true;
  return c.kin.tMh(c.in.robot.arm)[2][3] < run.plan->tMh_up[2][3] - k.rise_first_tolerance;
}

}  // namespace

StageStep arm_prepare(const StageContext& c, ArmPrepareScratch& s, GraspRun& run, const Eigen::VectorXd& q_carry) {
  const ServoConfig& k = c.config;
  StageStep step;
  const Eigen::Vector2d head_taught(c.offset.head_yaw, c.offset.head_pitch);
  step.motion.head = head_to(c, head_taught, k.prepare_head_gain);
  // The carry posture finished while the head turns and looks, and before the
  // rise's Cartesian move starts (its first cycle sets best_distance; the rise
  // itself leaves the carry posture, which must not call the arm back).
  const bool rising = s.phase == Phase::Across || (s.phase == Phase::Rise && std::isfinite(s.best_distance));
  const bool carrying = !c.open_loop() && !rising && short_of_carry(c, q_carry, run);
  if (carrying) step.motion.arm = joint_move(c, q_carry);
  switch (s.phase) {
    case Phase::HeadToTaught:
      if ((head_taught - c.in.robot.head).cwiseAbs().maxCoeff() < k.head_tolerance) s.phase = Phase::Look;
      return step;
    case Phase::Look: {
      double reach_error = 0;
      run.plan = look_and_plan(c, s, run, &reach_error);
      const bool follows = !k.latch_object && k.mode == ServoMode::Pbvs;
      if (reach_error > 0 && follows && run.follow.reapproaches < static_cast<uint64_t>(k.follow_max_reapproaches)) {
        // Follow mode: a box pushed while stage 1 converged is approached
        // again (the arm is still in the carry posture: no retreat).
        ++run.follow.reapproaches;
        step.next = Transition{S::STATE_BASE_APPROACH, "grasp pose out of reach of the nominal model (IK " +
                                                           fixed(reach_error * 1e3) + " mm): re-approach " +
                                                           std::to_string(run.follow.reapproaches)};
      } else if (reach_error > 0) {
        step.next = Transition{S::STATE_FAILED, "grasp pose out of reach of the nominal model (IK " +
                                                    fixed(reach_error * 1e3) + " mm)"};
      } else if (run.plan) {
        s.best_distance = INFINITY;
        s.progress_utime = c.now;
        s.phase = Phase::Rise;
      }
      return step;
    }
    case Phase::Rise: {
      if (carrying) {
        step.motion.head = stage2_head(c, *run.plan);
        s.progress_utime = c.now;  // the via point's stall time starts after
        return step;
      }
      // A hand below the pre-grasp height (the arm still on its way to the
      // carry posture when a fast base stops: 15 cm low) rises straight up
      // first: the diagonal to the via point swept the fingers into the box.
      const vpHomogeneousMatrix tMh = c.kin.tMh(c.in.robot.arm);
      vpHomogeneousMatrix target = run.plan->tMh_up;
      if (tMh[2][3] < target[2][3] - k.rise_first_tolerance) {
        target[0][3] = tMh[0][3];
        target[1][3] = tMh[1][3];
      }
      double ignored = 0;
      step.motion.arm = off_limits(c, cartesian_move(c, target, &ignored));
      const double dist = std::sqrt(std::pow(tMh[0][3] - run.plan->tMh_up[0][3], 2) +
                                    std::pow(tMh[1][3] - run.plan->tMh_up[1][3], 2) +
                                    std::pow(tMh[2][3] - run.plan->tMh_up[2][3], 2));
      step.motion.head = stage2_head(c, *run.plan);
      // A via point: near enough, or no longer getting nearer (the arm's reach).
      if (dist < s.best_distance - k.via_point_progress) {
        s.best_distance = dist;
        s.progress_utime = c.now;
      }
      if (dist < k.via_point_tolerance || static_cast<double>(c.now - s.progress_utime) * 1e-6 > k.via_point_stall_time)
        s.phase = Phase::Across;
      if ((step.next = handover(c, *run.plan))) step.motion.arm.setZero();
      return step;
    }
    case Phase::Across:
    default: break;
  }
  double dist = 0;
  step.motion.arm = off_limits(c, cartesian_move(c, run.plan->tMh_pre, &dist));
  step.motion.head = stage2_head(c, *run.plan);
  if ((step.next = handover(c, *run.plan))) {
    step.motion.arm.setZero();
    return step;
  }
  if (dist >= k.cartesian_tolerance) return step;
  step.motion.arm.setZero();
  if (c.open_loop()) {
    step.next = Transition{S::STATE_ARM_SERVO, "pre-grasp pose reached (open loop: down to the grasp pose of the one look)"};
    return step;
  }
  const std::string hand = pose_problem(c.in.hand, "hand", c.now, k.stale_bound);
  if (c.in.hand.tracking() && hand.empty()) {
    step.next = Transition{S::STATE_ARM_SERVO, "pre-grasp pose reached, hand TRACKING"};
    return step;
  }
  if (s.hand_wait_since == 0) s.hand_wait_since = c.now;
  if (static_cast<double>(c.now - s.hand_wait_since) * 1e-6 > k.hand_wait_timeout)
    step.next = Transition{S::STATE_FAILED, "hand not visible at the pre-grasp pose (" + hand + ")"};
  return step;
}

}  // namespace vsgrasp::servo::stages
