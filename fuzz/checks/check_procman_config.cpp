// procman.cfg: tools/procman's parser and script check, as vsgrasp-procman
// runs them on --config. Documented error: procman::ConfigError.
#include <cmath>

#include "contract.hpp"
#include "vsgrasp/procman/config.hpp"

namespace vsgrasp::fuzz {

void check_procman_config(const std::uint8_t* data, std::size_t size) {
  using namespace vsgrasp::procman;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The variables procman.cfg uses are set, any other is not.
  const EnvLookup env = [](const std::string& name) -> std::optional<std::string> {
    if (name == "VSGRASP_BIN" || name == "VSGRASP_MODELS" || name == "VSGRASP_RUN") return "/nonexistent/" + name;
    if (name == "VSGRASP_LOG_URL") return std::string("udpm://239.255.76.67:7667?ttl=0");
    return std::nullopt;
  };
  const char* s = "procman_config";
  Config config;
  if (!value_or_documented_error<ConfigError>(s, [&] { config = parse_config(text, "fuzz.cfg", env); })) return;
  for (const CommandSpec& c : config.commands) {
    require(!c.id.empty() && c.id.find('/') == std::string::npos, s, "command id '" + c.id + "' accepted");
    require(c.exec.find_first_not_of(" \t\n") != std::string::npos, s, "empty exec accepted for " + c.id);
    require(c.stop_signal >= 1 && c.stop_signal <= 64, s, "stop_signal " + std::to_string(c.stop_signal) + " accepted");
    require(std::isfinite(c.stop_time_allowed) && c.stop_time_allowed > 0, s,
            "stop_time_allowed " + std::to_string(c.stop_time_allowed) + " accepted");
    require(c.where.line >= 1, s, "command without a source line");
  }
  for (const Script& script : config.scripts)
    for (const ScriptAction& a : script.actions) {
      require(a.type != ActionType::WaitMs || a.delay_ms >= 0, s, "negative wait accepted: " + a.str());
      require(!a.str().empty(), s, "action without a text form");
    }
  value_or_documented_error<ConfigError>(s, [&] { check_scripts(config); });
}

}  // namespace vsgrasp::fuzz
