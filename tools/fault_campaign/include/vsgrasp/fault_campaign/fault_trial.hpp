#pragma once
// One process-fault trial: the simulated system under procman (procman.cfg's
// sim commands, with their auto_respawn), one grasp by vsgrasp-grasp, and a
// `kill -9` of one process once the servo has been `kill_after_s` of robot
// time in a given stage. Everything is measured from the bus: PMD_INFO2 (the
// deputy's pids: respawn), SERVO_STATUS (HOLD, back in the stage, restarts),
// SIM_STATUS (robot time, watchdog stops), ROBOT_STATE (joint and base
// velocities: when the robot is still), ARM_/BASE_COMMAND (the last command
// the robot got), and the client's exit code and last line (the outcome).
#include <cstdint>
#include <string>
#include <vector>

namespace vsgrasp::fault_campaign {

struct FaultTrialConfig {
  std::string process;        // procman command id: sim, hand-tracker, object-tracker, servo
  std::string stage;          // servo state name to kill in: BASE_APPROACH, ARM_SERVO, ...
  double kill_after_s = 1.0;  // robot seconds in that stage before the kill
  int64_t seed = 1;           // vsgrasp-grasp --reset --seed
  std::string bin_dir;        // vsgrasp binaries
  std::string models_dir;
  std::string procman_cfg;
  // false: procman.cfg as it is (lockstep simulator: robot time waits for the
  // servo's answer, up to 1 s of wall time per frame, so a dead servo freezes
  // the robot's clock). true: the same file with the simulator in real time,
  // as a real robot runs on: what the watchdog is for.
  bool realtime = false;
  std::string run_dir;        // this trial's logs
  std::string lcm_url;        // private
  double startup_timeout_s = 120;
  double trial_timeout_s = 300;  // wall, the whole grasp
  // Still: every arm and head joint below this (rad/s), the base below
  // still_base (m/s).
  double still_joint = 0.01, still_base = 0.005;
};

struct FaultTrialResult {
  FaultTrialConfig config;
  bool killed = false;            // the process was killed in the stage
  std::string error;              // the trial could not be run (harness), else ""
  double kill_sim_s = 0;          // robot time of the kill (s since the grasp's START)
  bool respawned = false;
  double respawn_s = -1;          // wall s from the kill to a new pid on PMD_INFO2
  double back_on_bus_s = -1;      // wall s from the kill to the new process's first message
  bool moving_at_kill = false;    // some joint or the base above the still bounds
  double still_after_kill_ms = -1;      // robot ms from the kill to the first still ROBOT_STATE
  double still_after_command_ms = -1;   // robot ms from the last command received before the stop
  int64_t watchdog_stops = 0;           // SIM_STATUS.watchdog_stops added after the kill
  double watchdog_after_command_ms = -1;  // robot ms from that last command to the first stop counted
  bool servo_held = false;
  double hold_after_kill_ms = -1;      // robot ms from the kill to the servo's HOLD
  bool servo_restarted = false;        // SERVO_STATUS.boot_utime changed
  bool back_in_stage = false;          // the servo was in the stage (or beyond) again after the kill
  double recovery_s = -1;              // wall s from the kill to back in the stage, or to the client's exit
  std::string recovery;                // "resumed", "aborted", "not interrupted", "not recovered"
  int client_exit = -1;                // vsgrasp-grasp's exit code
  double client_exit_after_kill_s = -1;  // wall
  std::string outcome;                 // the client's last line
  bool success = false;                // client exit 0 (grasped, simulator SUCCESS)
};

FaultTrialResult run_fault_trial(const FaultTrialConfig& config);

// The procman command ids of procman.cfg's simulated system and where they
// speak (for "back on the bus").
const std::vector<std::string>& simulated_processes();

}  // namespace vsgrasp::fault_campaign
