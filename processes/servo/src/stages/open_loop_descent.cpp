// ARM_SERVO of the open-loop baseline (the paper's MoveIt-only comparison):
// down to the grasp pose computed from the one look, on the nominal model
// alone; the hand is not tracked. As a planner's trajectory would, once the
// motion has ended (reached, or no progress for stall_time: resting on the
// object or the table) the hand closes wherever it is. The baseline has no
// way to know better.
#include "stages/motion.hpp"
#include "stages/stage.hpp"

namespace vsgrasp::servo::stages {

StageStep open_loop_descent(const StageContext& c, ArmServoScratch& s, const GraspPlan& plan, TaskStatus& task) {
  const ServoConfig& k = c.config;
  StageStep step;
  step.motion.head = head_to(c, Eigen::Vector2d(c.offset.head_yaw, c.offset.head_pitch));
  double dist = 0;
  step.motion.arm = cartesian_move(c, plan.tMh_grasp, &dist);
  task.error_translation = dist;
  task.error_rotation = 0;
  if (dist < s.best_error - k.descent_progress) {
    s.best_error = dist;
    s.progress_utime = c.now;
  }
  const bool blocked = static_cast<double>(c.now - s.progress_utime) * 1e-6 > k.stall_time;
  if (dist < k.open_loop_grasp_tolerance || blocked) {
    step.motion.arm.setZero();
    step.next = Transition{servo_status_t::STATE_GRASP, "open loop: at the grasp pose of the nominal model"};
  }
  return step;
}

}  // namespace vsgrasp::servo::stages
