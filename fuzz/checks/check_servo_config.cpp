// The servo's settings (processes/servo/servo.yaml): load_servo_config as
// vsgrasp-servo --config calls it. Documented error: ConfigError.
#include "contract.hpp"
#include "vsgrasp/files/config.hpp"
#include "vsgrasp/servo/servo_config.hpp"

namespace vsgrasp::fuzz {

void check_servo_config(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_file(data, size, "servo", ".yaml");
  const char* s = "servo_config";
  servo::ServoConfig c;
  if (!value_or_documented_error<ConfigError>(s, [&] { c = servo::load_servo_config(path); })) return;
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw ContractViolation(std::string(s) + ": accepted settings that do not validate: " + e.what());
  }
}

}  // namespace vsgrasp::fuzz
