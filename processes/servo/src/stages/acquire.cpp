// ACQUIRE: the object must be TRACKING for acquire_frames images in a row.
// Meanwhile the head sweeps in yaw at the search pitch, and after
// search_sweeps_before_base ends of the sweep the base turns as well.
#include <algorithm>
#include <string>

#include "stages/motion.hpp"
#include "stages/stage.hpp"
#include "vsgrasp/servo/stage_needs.hpp"

namespace vsgrasp::servo::stages {

StageStep acquire(const StageContext& c, AcquireScratch& s) {
  const ServoConfig& k = c.config;
  StageStep step;
  const PoseInput& object = c.in.object;
  if (object.tracking() && pose_problem(object, "object", c.now, k.stale_bound).empty()) {
    if (object.source_utime != s.last_counted_utime) {
      ++s.frames;
      s.last_counted_utime = object.source_utime;
    }
    step.motion.head = head_look_at_object(c);
    if (s.frames >= k.acquire_frames) {
      step.next = Transition{servo_status_t::STATE_BASE_APPROACH,
                             "object TRACKING for " + std::to_string(s.frames) + " frames"};
      step.motion.head.setZero();
    }
    return step;
  }
  s.frames = 0;
  const double yaw = c.in.robot.head[0], pitch = c.in.robot.head[1];
  if (yaw >= k.search_yaw_max && s.sweep_dir > 0) {
    s.sweep_dir = -1;
    ++s.sweeps;
  } else if (yaw <= k.search_yaw_min && s.sweep_dir < 0) {
    s.sweep_dir = 1;
    ++s.sweeps;
  }
  step.motion.head[0] = s.sweep_dir * k.search_head_speed;
  step.motion.head[1] = std::clamp(k.head_track_gain * (k.search_pitch - pitch), -k.head_max_speed, k.head_max_speed);
  if (s.sweeps >= k.search_sweeps_before_base) step.motion.base[2] = -k.search_base_wz;
  return step;
}

}  // namespace vsgrasp::servo::stages
