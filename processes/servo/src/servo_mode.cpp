#include "vsgrasp/servo/servo_mode.hpp"

namespace vsgrasp::servo {

const char* mode_name(ServoMode m) { return m == ServoMode::OpenLoop ? "open-loop" : "pbvs"; }

std::optional<ServoMode> parse_mode(const std::string& name) {
  if (name == "pbvs") return ServoMode::Pbvs;
  if (name == "open-loop") return ServoMode::OpenLoop;
  return std::nullopt;
}

}  // namespace vsgrasp::servo
