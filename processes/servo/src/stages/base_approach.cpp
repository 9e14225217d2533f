// BASE_APPROACH, stage 1 of the paper: PBVS of the base (BasePbvs,
// base_pbvs.cpp) until the object is at its taught pose, the arm carried
// meanwhile in the carry posture.
//
// The base moves in the plane: both poses are projected on the floor (x, y,
// yaw of the object's x axis), so that a tilt of the measured or the taught
// object (a few degrees of tracker error, times its 0.77 m height) does not
// turn into a position error. PBVS measures the object in every image; the
// open-loop baseline looks once (open_loop_object_frames poses averaged,
// before the base moves) and then drives on odometry alone.
//
// Fast from afar: the gain schedule (base_gain) saturates the speed at
// base_max_linear (Pepper's 0.35 m/s default) until the last decimetres,
// below base_min_linear the base still moves at that speed along the law's
// direction until it is within the tolerance, and the converged cycles are
// counted with a hysteresis (base_converged_hysteresis) so that tracker noise
// around the tolerance does not keep it creeping. Each object pose is carried
// into the base frame with the head angles read when its image was captured
// (the camera's latency), and the head turns with the base's motion
// (feed-forward of the commanded twist on the object's bearing) as well as
// towards the object, so that it stays in view while the base drives and
// turns; the head yaw ACQUIRE's search left is thereby taken along. The last
// tracked object is kept in the odometry frame (wMo_seen): HOLD turns the head
// back there when the tracker loses it (hold.cpp).
#include <algorithm>
#include <cmath>

#include "stages/motion.hpp"
#include "stages/stage.hpp"
#include "text.hpp"
#include "vsgrasp/servo/velocity_saturation.hpp"

namespace vsgrasp::servo::stages {

StageStep base_approach(const StageContext& c, BaseApproachScratch& s, GraspRun& run, BasePbvs& pbvs,
                        const Eigen::VectorXd& q_carry, TaskStatus& task, int& converged_cycles) {
  const ServoConfig& k = c.config;
  const RobotInput& robot = c.in.robot;
  StageStep step;
  if (s.phase == Phase::LookOnce) {
    if (c.in.object.source_utime != s.last_look_utime) {
      s.looks.push_back(wMb(robot) * c.kin.bMc(head_at(c, c.in.object.source_utime)) * c.in.object.M);
      s.last_look_utime = c.in.object.source_utime;
    }
    if (static_cast<int>(s.looks.size()) < k.open_loop_object_frames) return step;
    run.wMo_look = vpHomogeneousMatrix::mean(s.looks);
    s.looks.clear();
    s.phase = Phase::OnOdometry;
  }
  const vpHomogeneousMatrix bMo =
      planar_pose(c.open_loop() ? wMb(robot).inverse() * *run.wMo_look
                                : c.kin.bMc(head_at(c, c.in.object.source_utime)) * c.in.object.M);
  // The taught pose, carried into the base frame with the head angles of the teach.
  const vpHomogeneousMatrix bMo_taught =
      planar_pose(c.kin.bMc(Eigen::Vector2d(c.offset.head_yaw, c.offset.head_pitch)) * c.offset.cMdBox);
  const vpHomogeneousMatrix bMo_des = closest_symmetric_object_pose(bMo_taught, c.offset.symmetry_order, bMo);
  const BasePbvsOutput out = pbvs.compute(BasePbvs::base_error(bMo_des, bMo));
  task.error = out.error;
  task.gain = out.gain;
  task.error_translation = k.base_single_dof ? std::abs(out.error[0]) : std::hypot(out.error[0], out.error[1]);
  task.error_rotation = k.base_single_dof ? 0.0 : std::abs(out.error[5]);
  Eigen::Vector3d v = out.velocity;
  const double speed = std::hypot(v[0], v[1]);
  if (task.error_translation >= k.base_tolerance_translation && speed > 0 && speed < k.base_min_linear)
    v *= k.base_min_linear / speed;  // the rotation scaled alike: the direction is kept
  step.motion.base = saturate_keep_direction(v, Eigen::Vector3d(k.base_max_linear, k.base_max_linear, k.base_max_angular));
  if (!c.open_loop()) {
    s.wMo_seen = wMb(robot) * c.kin.bMc(head_at(c, c.in.object.source_utime)) * c.in.object.M;
    // The object's bearing in the base frame moves with the base's twist:
    // p' = -(vx, vy) - wz x p; the head yaw follows it, on top of pointing.
    const double px = bMo[0][3], py = bMo[1][3], vx = step.motion.base[0], vy = step.motion.base[1],
                 wz = step.motion.base[2];
    const double dpx = -vx + wz * py, dpy = -vy - wz * px, r2 = std::max(1e-4, px * px + py * py);
    step.motion.head = head_look_at_object(c);
    step.motion.head[0] = std::clamp(step.motion.head[0] + (px * dpy - py * dpx) / r2, -k.search_head_speed, k.search_head_speed);
  }
  step.motion.arm = joint_move(c, q_carry);
  const bool within =
      task.error_translation < k.base_tolerance_translation && task.error_rotation < k.base_tolerance_rotation;
  const bool outside = task.error_translation > k.base_converged_hysteresis * k.base_tolerance_translation ||
                       task.error_rotation > k.base_converged_hysteresis * k.base_tolerance_rotation;
  if (within) {
    if (++converged_cycles >= k.base_converged_cycles) {
      step.motion.base.setZero();
      step.next = Transition{servo_status_t::STATE_ARM_PREPARE, "stage 1 converged: " +
                                                                    fixed(task.error_translation * 1e3) + " mm, " +
                                                                    fixed(task.error_rotation * 180 / M_PI) + " deg"};
    }
  } else if (outside) {
    converged_cycles = 0;
  }
  return step;
}

}  // namespace vsgrasp::servo::stages
