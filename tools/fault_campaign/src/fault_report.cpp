#include "vsgrasp/fault_campaign/fault_report.hpp"

#include <cmath>
#include <sstream>

#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"

namespace vsgrasp::fault_campaign {

namespace {

// The trial writes -1 for a time it did not measure.
double measured(double v) { return v < 0 ? std::nan("") : v; }

std::string num(double v, int precision, const std::string& unit = "", const std::string& unset = "-") {
  return report::figure_text(measured(v), precision, unit, unset);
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
  std::string s = num(r.still_after_kill_ms, 0, "ms", "never");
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
              : num(r.still_after_command_ms, 0, "ms", "never") + " to still, " + std::to_string(r.watchdog_stops) +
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
  auto figure = [](double v, int precision) { return report::rounded(measured(v), precision); };
  report::Json j;
  j["command"] = command_line;
  j["wall_s"] = report::rounded(wall_s, 1);
  j["trials"] = report::Json::array();
  for (const auto& r : results)
    j["trials"].push_back({{"process", r.config.process},
                           {"stage", r.config.stage},
                           {"simulator", r.config.realtime ? "realtime" : "lockstep"},
                           {"seed", r.config.seed},
                           {"killed", r.killed},
                           {"kill_robot_s", figure(r.kill_sim_s, 2)},
                           {"respawned", r.respawned},
                           {"respawn_s", figure(r.respawn_s, 3)},
                           {"back_on_bus_s", figure(r.back_on_bus_s, 3)},
                           {"moving_at_kill", r.moving_at_kill},
                           {"still_after_kill_ms", figure(r.still_after_kill_ms, 1)},
                           {"still_after_last_command_ms", figure(r.still_after_command_ms, 1)},
                           {"watchdog_stops", r.watchdog_stops},
                           {"watchdog_after_last_command_ms", figure(r.watchdog_after_command_ms, 1)},
                           {"servo_held", r.servo_held},
                           {"hold_after_kill_ms", figure(r.hold_after_kill_ms, 1)},
                           {"servo_restarted", r.servo_restarted},
                           {"back_in_stage", r.back_in_stage},
                           {"recovery", r.recovery},
                           {"recovery_s", figure(r.recovery_s, 2)},
                           {"client_exit", r.client_exit},
                           {"client_exit_after_kill_s", figure(r.client_exit_after_kill_s, 2)},
                           {"success", r.success},
                           {"outcome", r.outcome},
                           {"error", r.error}});
  std::ostringstream o;
  report::write_json(o, j);
  return o.str();
}

}  // namespace vsgrasp::fault_campaign
