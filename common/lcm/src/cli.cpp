#include "vsgrasp/lcm/cli.hpp"

#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"

namespace vsgrasp {

void add_common_options(CLI::App& app, CommonOptions& o) {
  o.lcm_url = default_lcm_url();
  app.add_option("--lcm-url", o.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or " +
                                             std::string(kDefaultLcmUrl) + ")")
      ->capture_default_str();
  app.add_flag("--sim-time", o.sim_time, "use the simulator's clock (message utimes), not the wall clock");
  app.add_option("--log-level", o.log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}))
      ->capture_default_str();
}

int parse_command_line(CLI::App& app, int argc, char** argv, const CommonOptions& o,
                       const std::string& process_name) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    app.exit(e);
    return 0;
  } catch (const CLI::CallForAllHelp& e) {
    app.exit(e);
    return 0;
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  set_log_name(process_name);
  if (o.log_level == "debug") set_log_level(LogLevel::Debug);
  else if (o.log_level == "warn") set_log_level(LogLevel::Warn);
  else if (o.log_level == "error") set_log_level(LogLevel::Error);
  else set_log_level(LogLevel::Info);
  install_shutdown_handlers();
  return -1;
}

}  // namespace vsgrasp
