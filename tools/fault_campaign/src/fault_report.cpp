#include "vsgrasp/fault_campaign/fault_report.hpp"

#include <cstdio>
#include <sstream>

namespace vsgrasp::fault_campaign {

namespace {

std::string num(double v, int precision, const char* unset = "-") {
  if (v < 0) return unset;
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", precision, v);
  return b;
}

std::string json_num(double v, int precision) { return v < 0 ? "null" : num(v, precision); }

std::string json_str(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
      continue;
    }
    o += c;
  }
  return o + "\"";
}

std::string md_cell(std::string s) {
  for (auto& c : s)
    if (c == '|') c = '/';
  return s;
}

std::string stopped_by(const FaultTrialResult& r) {
  if (r.config.process == "sim") return "n/a (the simulated robot went with it)";
  if (r.recovery == "not interrupted") return "not needed (the servo went on)";
  if (!r.moving_at_kill) return "was still";
  if (r.still_after_kill_ms < 0 && r.recovery == "resumed") return "resumed before it was still";
  std::string s = num(r.still_after_kill_ms, 0, "never") + " ms";
  if (r.watchdog_stops > 0) s += " (watchdog)";
  else if (r.servo_held) s += " (servo HOLD)";
  return s;
}

}  // namespace

std::string to_markdown(const std::vector<FaultTrialResult>& results, const std::string& command_line, double wall_s) {
  std::ostringstream o;
  o << "| killed | in | simulator | respawn (s) | back on the bus (s) | robot still after the kill (ms robot time) | "
       "servo killed: its last command to the robot still (ms robot time) | servo HOLD after (ms robot time) | recovery | "
       "time to recovery (s) | grasp |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    o << "| " << r.config.process << " | " << r.config.stage << " | " << (r.config.realtime ? "real time" : "lockstep")
      << " | ";
    if (!r.error.empty() && !r.killed) {
      o << "| | | | | | | " << md_cell(r.error) << " |\n";  // the last column
      continue;
    }
    o << (r.respawned ? num(r.respawn_s, 2) : std::string(r.config.process == "sim" ? "not respawned" : "no")) << " | "
      << num(r.back_on_bus_s, 2) << " | " << stopped_by(r) << " | "
      << (r.config.process != "servo"
              ? std::string("servo still commanding")
              : num(r.still_after_command_ms, 0, "never") + " ms to still, " + std::to_string(r.watchdog_stops) +
                    " watchdog stops")
      << " | " << (r.servo_held ? num(r.hold_after_kill_ms, 0) : std::string(r.config.process == "servo" ? "n/a" : "no"))
      << " | " << r.recovery << " | " << num(r.recovery_s, 1) << " | " << (r.success ? "succeeded" : "failed") << ": "
      << md_cell(r.outcome) << " |\n";
  }
  o << "\nRespawn: wall seconds from the `kill -9` to the new pid reported by the procman deputy (PMD_INFO2); "
       "back on the bus: to the new process's first message. Robot time is the simulator's clock (lockstep: it "
       "advances one frame per servo answer, or per second of wall time without one). The simulator is not "
       "respawned (procman.cfg has no auto_respawn for it: a new simulator is a new world, the box and the robot "
       "back at their start), so killing it ends the trial: the client fails fast when SIM_STATUS stops (the servo, on "
       "the simulator's clock, sees that clock stop and nothing go stale: it keeps its state; on the wall clock, "
       "with a robot, ROBOT_STATE goes stale and it holds). In lockstep a "
       "dead servo also freezes the robot's clock (a frame per second of wall time), so the respawned servo's own "
       "zero commands stop the robot before the 200 ms watchdog can: the real-time rows (procman.cfg with the "
       "simulator's --lockstep taken out, as a real robot runs) show whether the watchdog had to act: a servo "
       "respawned and on the bus within 200 ms stops the robot with its own zero commands first (the watchdog "
       "column counts SIM_STATUS.watchdog_stops after the kill; the watchdog alone is measured by "
       "tests/test_process_faults). \"Not interrupted\": "
       "the servo did not need that process in that stage (stage 1 ignores the hand; stage 2 uses the object pose "
       "latched before it) and went on.\n";
  o << "\nProduced by (" << num(wall_s / 60.0, 1) << " min):\n\n```sh\n" << command_line << "\n```\n";
  return o.str();
}

std::string to_json(const std::vector<FaultTrialResult>& results, const std::string& command_line, double wall_s) {
  std::ostringstream o;
  o << "{\n  \"command\": " << json_str(command_line) << ",\n  \"wall_s\": " << num(wall_s, 1) << ",\n  \"trials\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    o << "    {\"process\": " << json_str(r.config.process) << ", \"stage\": " << json_str(r.config.stage)
      << ", \"simulator\": " << json_str(r.config.realtime ? "realtime" : "lockstep") << ", \"seed\": " << r.config.seed << ", \"killed\": " << (r.killed ? "true" : "false")
      << ", \"kill_robot_s\": " << json_num(r.kill_sim_s, 2) << ", \"respawned\": " << (r.respawned ? "true" : "false")
      << ", \"respawn_s\": " << json_num(r.respawn_s, 3) << ", \"back_on_bus_s\": " << json_num(r.back_on_bus_s, 3)
      << ", \"moving_at_kill\": " << (r.moving_at_kill ? "true" : "false")
      << ", \"still_after_kill_ms\": " << json_num(r.still_after_kill_ms, 1)
      << ", \"still_after_last_command_ms\": " << json_num(r.still_after_command_ms, 1)
      << ", \"watchdog_stops\": " << r.watchdog_stops
      << ", \"watchdog_after_last_command_ms\": " << json_num(r.watchdog_after_command_ms, 1)
      << ", \"servo_held\": " << (r.servo_held ? "true" : "false")
      << ", \"hold_after_kill_ms\": " << json_num(r.hold_after_kill_ms, 1)
      << ", \"servo_restarted\": " << (r.servo_restarted ? "true" : "false")
      << ", \"back_in_stage\": " << (r.back_in_stage ? "true" : "false") << ", \"recovery\": " << json_str(r.recovery)
      << ", \"recovery_s\": " << json_num(r.recovery_s, 2) << ", \"client_exit\": " << r.client_exit
      << ", \"client_exit_after_kill_s\": " << json_num(r.client_exit_after_kill_s, 2)
      << ", \"success\": " << (r.success ? "true" : "false") << ", \"outcome\": " << json_str(r.outcome)
      << ", \"error\": " << json_str(r.error) << "}" << (i + 1 < results.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
  return o.str();
}

}  // namespace vsgrasp::fault_campaign
