#pragma once
// The phases inside a stage. Three stages have them; what a stage needs (the
// table of stage_needs.hpp) can depend on its phase.
#include <cstdint>

namespace vsgrasp::servo {

enum class Phase : uint8_t {
  None,          // a stage without phases
  // BASE_APPROACH
  Measure,       // PBVS: the object measured in every image
  LookOnce,      // open loop: the one look, averaged before the base moves
  OnOdometry,    // open loop: driving on odometry to the goal of that look
  // ARM_PREPARE
  HeadToTaught,  // the head to the angles of the teach
  Look,          // looks at the object averaged and latched; the grasp planned on the nominal model
  Rise,          // the hand up to the pre-grasp height, short of the object
  Across,        // across to the pre-grasp pose, hand open
  // ARM_SERVO in PBVS (the open loop's descent has no phases)
  Approach,      // servo to approach_height above the grasp pose
  Descent,       // servo straight down to it
};

const char* phase_name(Phase p);

}  // namespace vsgrasp::servo
