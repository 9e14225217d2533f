// GRASP: the hand closes; after grasp_close_time an RHand below
// hand_closed_empty means it closed on nothing.
#include "stages/stage.hpp"
#include "text.hpp"
#include "vsgrasp/hand_command_t.hpp"

namespace vsgrasp::servo::stages {

StageStep grasp(const StageContext& c) {
  using S = servo_status_t;
  StageStep step;
  step.hand_mode = hand_command_t::MODE_CLOSE;
  if (c.time_in_state < c.config.grasp_close_time) return step;
  const std::string rhand = "RHand " + fixed(c.in.robot.hand, 3);
  if (c.in.robot.hand < c.config.hand_closed_empty)
    step.next = Transition{S::STATE_FAILED, "hand closed on nothing (" + rhand + ")"};
  else
    step.next = Transition{S::STATE_LIFT, "hand closed on the object (" + rhand + ")"};
  return step;
}

}  // namespace vsgrasp::servo::stages
