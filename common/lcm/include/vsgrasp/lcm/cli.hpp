#pragma once
// Command-line options shared by every vsgrasp process (CLI11).
#include <CLI/CLI.hpp>
#include <string>

#include "vsgrasp/base/clock.hpp"

namespace vsgrasp {

struct CommonOptions {
  std::string lcm_url;          // --lcm-url, default $LCM_DEFAULT_URL or the project's default
  bool sim_time = false;        // --sim-time: the clock follows the simulator's utime
  std::string log_level = "info";  // --log-level debug|info|warn|error
};

// Adds --lcm-url, --sim-time and --log-level to the app.
void add_common_options(CLI::App& app, CommonOptions& options);

// Parses argv. Returns -1 to go on, else the exit code to return from main
// (0 for --help, 2 for a usage error, printed with the reason). Also sets up
// logging under `process_name` and the SIGINT / SIGTERM handlers.
int parse_command_line(CLI::App& app, int argc, char** argv, const CommonOptions& options,
                       const std::string& process_name);

inline Clock make_clock(const CommonOptions& o) {
  return Clock(o.sim_time ? Clock::Source::Sim : Clock::Source::Wall);
}

}  // namespace vsgrasp
