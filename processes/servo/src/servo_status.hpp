#pragma once
// SERVO_STATUS of one cycle, from the servo's state and the cycle's commands.
#include <cstdint>

#include "vsgrasp/servo/nominal_kinematics.hpp"
#include "vsgrasp/servo/servo_commands.hpp"
#include "vsgrasp/servo/servo_config.hpp"
#include "vsgrasp/servo/servo_state.hpp"
#include "vsgrasp/servo_status_t.hpp"

namespace vsgrasp::servo {

servo_status_t make_status(const ServoState& s, const ServoConfig& config, const NominalKinematics& kin,
                           const ServoCommands& c, int64_t now);

}  // namespace vsgrasp::servo
