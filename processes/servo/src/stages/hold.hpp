#pragma once
// HOLD and the time-outs: what the machine checks in a running state before
// the state's body runs (hold.cpp).
#include <cstdint>
#include <string>

#include "stages/stage.hpp"
#include "vsgrasp/servo/servo_config.hpp"
#include "vsgrasp/servo/servo_state.hpp"

namespace vsgrasp::servo::stages {

struct Guard {
  enum class Action {
    Run,           // nothing to do: the state's body runs
    EnterHold,     // a need is unmet: HOLD now, zero velocity, `reason` the need
    Resume,        // in HOLD, the needs are met again: back to the held state
    UpdateReason,  // in HOLD, another need is now the unmet one
    Fail,          // time-out of the state, or of HOLD: FAILED
  };
  Action action = Action::Run;
  std::string reason;
};

Guard guard(const ServoState& s, const ServoConfig& config, int64_t now);

// The time-out of each running state (s); no time-out for the others.
double state_timeout(State s, const ServoConfig& config);

// The head's velocity in HOLD (s.state HOLD): zero, but for a PBVS
// BASE_APPROACH held without its object (not TRACKING, the joint readings
// fresh, after HOLD's first 0.5 s), where the head turns back towards
// the last tracked object (BaseApproachScratch::wMo_seen; the base stands
// still and the box with it), so that the tracker can find it again where a
// knock of the head (or the base's last turn) took it out of view.
Eigen::Vector2d hold_head(const StageContext& c, const ServoState& s);

}  // namespace vsgrasp::servo::stages
