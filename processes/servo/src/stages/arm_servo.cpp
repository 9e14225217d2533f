// ARM_SERVO, stage 2 of the paper: eye-to-hand PBVS of the hand on the five
// arm joints. Each image gives the error of the tracked hand in the desired
// hand frame,
//   h*Mh = (cMo oMh*)^-1 cMh,
// cMo the object latched in ARM_PREPARE (carried into the moved camera by the
// nominal head model), cMh the hand tracker's pose carried to the command's
// time by the joint readings since its image (predict_hand), oMh* the taught
// grasp.
// The control law is ViSP's, in ArmPbvs (arm_pbvs.cpp):
//   qdot = -lambda (L hVe eJe)^+ e,   e = (h*t_h, theta u),
// with the adaptive gain and the joint-limit avoidance, then saturated with
// its direction kept. First to approach_height above the grasp pose
// (Approach: until the error across the approach axis and the tilt are
// small), then straight down (Descent); GRASP when converged, settled, or
// resting on the object's top and aligned across the approach axis (the
// contact holds the height). An Approach that makes no progress asks for a
// re-approach (BASE_APPROACH), which the machine grants or turns into FAILED
// (stages/follow.hpp, approach_stalled).
//
// Both stall rules compare what the law commands with what it gets: no
// progress for a window of at least stall_margin times the time the law's
// exponential decay needs to make the progress that counts. A slow law (the
// paper's lambda of 0.02-0.1) that descends steadily is not resting on the
// box; a law that commands progress and gets none is stalled.
#include <algorithm>
#include <cmath>

#include "stages/motion.hpp"
#include "stages/stage.hpp"
#include "text.hpp"
#include "vsgrasp/servo/joint_limit_avoidance.hpp"
#include "vsgrasp/servo/velocity_saturation.hpp"

namespace vsgrasp::servo::stages {

namespace {
std::string mm_deg(double t, double r) { return fixed(t * 1e3, 2) + " mm, " + fixed(r * 180 / M_PI, 2) + " deg"; }

// The time (s) the law's exponential decay at `rate` (1/s) takes from the
// best error (or from the error, if a moved target raised it above the best)
// to best - progress, the next value that counts as progress; infinite when
// it cannot get there (best within progress of zero, or the law commands
// nothing).
double time_to_progress(double error, double best, double progress, double rate) {
  const double goal = best - progress;
  if (!std::isfinite(best)) return 0;  // the phase's first cycle
  if (!(goal > 0) || !(rate > 0)) return INFINITY;
  return std::log(std::max(error, best) / goal) / rate;
}

// The decay rate the law commands this cycle: its gain, scaled by the
// saturation (which keeps the direction and shortens the step).
double commanded_rate(const ArmPbvsOutput& out, const Eigen::VectorXd& saturated) {
  const double raw = out.qdot.norm();
  return raw > 0 ? out.gain * saturated.norm() / raw : 0.0;
}

// The arm joint nearest a limit, for the stall's reason.
std::string nearest_limit(const Eigen::VectorXd& q, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  Eigen::Index j = 0;
  double margin = INFINITY;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double m = std::min(q[i] - lower[i], upper[i] - q[i]);
    if (m < margin) {
      margin = m;
      j = i;
    }
  }
  return std::string(kArmJoints[static_cast<std::size_t>(j)]) + " " + fixed(margin * 180 / M_PI, 1) + " deg from its limit";
}
}  // namespace

StageStep arm_servo(const StageContext& c, ArmServoScratch& s, const GraspPlan& plan, ArmPbvs& pbvs,
                    TaskStatus& task, int& converged_cycles) {
  using S = servo_status_t;
  const ServoConfig& k = c.config;
  const Eigen::VectorXd& q = c.in.robot.arm;
  StageStep step;
  step.motion.head = stage2_head(c, plan);

  // The desired hand pose cMh* = cMo oMh*, raised by approach_height until the descent.
  const double height = s.phase == Phase::Approach ? k.approach_height : 0.0;
  const vpHomogeneousMatrix hsMh = ArmPbvs::hand_error(stage2_cMo(c, plan), plan.oMh_star * tz(height), stage2_cMh(c));
  const ArmPbvsOutput out = pbvs.compute(hsMh, q);
  step.motion.arm = saturate_keep_direction(out.qdot, Eigen::VectorXd::Constant(5, k.arm_max_speed));

  task.error = out.error;
  task.gain = out.gain;
  const double et = out.error.head<3>().norm();
  const double er = k.control_rotation_z ? out.error.tail<3>().norm() : out.error.segment<2>(3).norm();
  task.error_translation = et;
  task.error_rotation = er;

  const double margin = min_joint_limit_margin(q, c.kin.arm().lower(), c.kin.arm().upper());
  if (margin < k.joint_danger_margin) {
    step.motion.arm.setZero();
    step.next = Transition{S::STATE_FAILED, "joint-limit danger: an arm joint is " + fixed(margin * 180 / M_PI, 2) +
                                                " deg from its limit"};
    return step;
  }
  const double rate = commanded_rate(out, step.motion.arm);
  if (s.phase == Phase::Approach) {
    // Above the grasp pose across the approach axis (h* x, y) and not tilted:
    // the rest of the height error is taken on the way down.
    const double across = out.error.head<2>().norm();
    if (across < k.approach_tolerance && er < k.settle_rotation) {
      s.phase = Phase::Descent;
      s.descent_since = c.now;
      s.best_error = INFINITY;
      s.progress_utime = c.now;
      return step;
    }
    // No progress across the approach axis: the law commands motion that the
    // arm does not make (a joint held off its limit by the avoidance, the arm
    // at its reach). A target that moved (follow mode) raises the error: the
    // window grows with the time the law needs to come back below its best.
    if (across < s.best_error - k.approach_progress) {
      s.best_error = across;
      s.progress_utime = c.now;
    }
    const double stalled = static_cast<double>(c.now - s.progress_utime) * 1e-6;
    const double window =
        std::max(k.approach_stall_time, k.stall_margin * time_to_progress(across, s.best_error, k.approach_progress, rate));
    if (stalled > window) {
      step.motion.arm.setZero();
      step.next = Transition{S::STATE_BASE_APPROACH,
                             "stage 2 made no progress in Approach for " + fixed(stalled, 1) + " s: across " +
                                 fixed(across * 1e3, 1) + " mm (best " + fixed(s.best_error * 1e3, 1) + " mm), " +
                                 nearest_limit(q, c.kin.arm().lower(), c.kin.arm().upper())};
    }
    return step;
  }

  // Contact: the palm resting on the object's top stops the descent short of
  // a target that the trackers place a few mm low. The hand is then at the
  // grasp height: no progress for contact_time (or stall_margin times the
  // time the law needs for descent_progress, if longer), above the target
  // (h* z > 0), within stall_translation. From then on the height is the
  // contact's: the law runs on the error without its h* z (no pushing down,
  // which drags and tilts the hand) and aligns the hand across the approach
  // axis and in tilt.
  if (s.contact_since == 0) {
    if (et < s.best_error - k.descent_progress) {
      s.best_error = et;
      s.progress_utime = c.now;
    }
    const double window =
        std::max(k.contact_time, k.stall_margin * time_to_progress(et, s.best_error, k.descent_progress, rate));
    const bool resting = static_cast<double>(c.now - s.progress_utime) * 1e-6 > window && et < k.stall_translation &&
                         out.error[2] > 0 && er < k.settle_rotation;
    if (resting) {
      s.contact_since = c.now;
      converged_cycles = 0;
    }
  }
  if (s.contact_since != 0) {
    vpHomogeneousMatrix hsMh_across = hsMh;
    if (hsMh_across[2][3] > 0) hsMh_across[2][3] = 0;
    step.motion.arm =
        saturate_keep_direction(pbvs.compute(hsMh_across, q).qdot, Eigen::VectorXd::Constant(5, k.arm_max_speed));
    const double across = out.error.head<2>().norm();
    const std::string how = "across " + fixed(across * 1e3, 2) + " mm, height " + fixed(out.error[2] * 1e3, 2) +
                            " mm, " + fixed(er * 180 / M_PI, 2) + " deg";
    const bool aligned = across < k.arm_tolerance_translation && er < k.arm_tolerance_rotation;
    converged_cycles = aligned ? converged_cycles + 1 : 0;
    if (converged_cycles >= k.arm_converged_cycles) {
      step.motion.arm.setZero();
      step.next = Transition{S::STATE_GRASP, "stage 2 aligned resting on the object's top: " + how};
    } else if (static_cast<double>(c.now - s.contact_since) * 1e-6 > k.contact_settle_time) {
      step.motion.arm.setZero();
      step.next = Transition{S::STATE_GRASP, "stage 2 resting on the object's top: " + how};
    }
    return step;
  }
  const bool tight = et < k.arm_tolerance_translation && er < k.arm_tolerance_rotation;
  const bool settled = static_cast<double>(c.now - s.descent_since) * 1e-6 > k.settle_time &&
                       et < k.settle_translation && er < k.settle_rotation;
  if (!tight && !settled) {
    converged_cycles = 0;
    return step;
  }
  if (++converged_cycles >= k.arm_converged_cycles) {
    step.motion.arm.setZero();
    step.next = Transition{S::STATE_GRASP, std::string(tight ? "stage 2 converged: " : "stage 2 settled: ") + mm_deg(et, er)};
  }
  return step;
}

}  // namespace vsgrasp::servo::stages
