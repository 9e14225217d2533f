#pragma once
// The servo's two modes. PBVS: the paper's two stages, the object measured in
// every image and the hand tracked in stage 2. Open loop: the paper's
// MoveIt-only baseline, with the same states and safety rules, but the object
// seen once and the hand moved on the nominal model alone.
#include <optional>
#include <string>

namespace vsgrasp::servo {

enum class ServoMode { Pbvs, OpenLoop };

// "pbvs" and "open-loop": the names of the settings file, the command line,
// SERVO_CONTROL and SERVO_STATUS.
const char* mode_name(ServoMode m);
std::optional<ServoMode> parse_mode(const std::string& name);

}  // namespace vsgrasp::servo
