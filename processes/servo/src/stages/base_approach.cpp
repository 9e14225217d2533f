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
      s.looks.push_back(wMb(robot) * c.kin.bMc(robot.head) * c.in.object.M);
      s.last_look_utime = c.in.object.source_utime;
    }
    if (static_cast<int>(s.looks.size()) < k.open_loop_object_frames) return step;
    run.wMo_look = vpHomogeneousMatrix::mean(s.looks);
    s.looks.clear();
    s.phase = Phase::OnOdometry;
  }
  const vpHomogeneousMatrix bMo =
      planar_pose(c.open_loop() ? wMb(robot).inverse() * *run.wMo_look : c.kin.bMc(robot.head) * c.in.object.M);
  // The taught pose, carried into the base frame with the head angles of the teach.
  const vpHomogeneousMatrix bMo_taught =
      planar_pose(c.kin.bMc(Eigen::Vector2d(c.offset.head_yaw, c.offset.head_pitch)) * c.offset.cMdBox);
  const vpHomogeneousMatrix bMo_des = closest_symmetric_object_pose(bMo_taught, c.offset.symmetry_order, bMo);
  const BasePbvsOutput out = pbvs.compute(BasePbvs::base_error(bMo_des, bMo));
  task.error = out.error;
  task.gain = out.gain;
  task.error_translation = k.base_single_dof ? std::abs(out.error[0]) : std::hypot(out.error[0], out.error[1]);
  task.error_rotation = k.base_single_dof ? 0.0 : std::abs(out.error[5]);
  step.motion.base =
      saturate_keep_direction(out.velocity, Eigen::Vector3d(k.base_max_linear, k.base_max_linear, k.base_max_angular));
  step.motion.head = c.open_loop() ? Eigen::Vector2d::Zero() : head_look_at_object(c);
  step.motion.arm = joint_move(c, q_carry);
  if (task.error_translation < k.base_tolerance_translation && task.error_rotation < k.base_tolerance_rotation) {
    if (++converged_cycles >= k.base_converged_cycles) {
      step.motion.base.setZero();
      step.next = Transition{servo_status_t::STATE_ARM_PREPARE, "stage 1 converged: " +
                                                                    fixed(task.error_translation * 1e3) + " mm, " +
                                                                    fixed(task.error_rotation * 180 / M_PI) + " deg"};
    }
  } else {
    converged_cycles = 0;
  }
  return step;
}

}  // namespace vsgrasp::servo::stages
