// vsgrasp-grasp: runs one grasp on a running system and reports it.
// Optionally resets the simulator (a seed, randomised or the nominal lab),
// sends SERVO_CONTROL START, follows SERVO_STATUS to DONE / FAILED / STOPPED
// and, with a simulator, waits for its verdict (SIM_STATUS.grasp_outcome).
//
// Faults: a servo that restarts during the grasp (SERVO_STATUS.boot_utime
// changes; procman respawns it in IDLE) is started again once if it died
// before the arm moved (IDLE, ACQUIRE, BASE_APPROACH, or HOLD in those): the
// grasp restarts from ACQUIRE with the robot where the simulator's watchdog
// stopped it. Later (ARM_PREPARE onwards: the arm is raised near the object,
// the hand may hold it) the grasp fails at once with "servo restarted".
// No SERVO_STATUS (or SIM_STATUS) for --silence wall seconds, or a simulator
// whose world restarted, fail it too.
// Exit 0: grasped (DONE and, in simulation, the simulator's SUCCESS);
// 1: the grasp failed (the reason is printed); 2: usage or LCM error;
// 3: nothing answered in time.
#include <chrono>
#include <cstdio>
#include <map>

#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_scenario/scenario.hpp"
#include "vsgrasp/sim_status_t.hpp"

using namespace vsgrasp;
using S = servo_status_t;

namespace {
const char* outcome_name(int8_t o) {
  switch (o) {
    case sim_status_t::OUTCOME_NONE: return "NONE (box on the table)";
    case sim_status_t::OUTCOME_LIFTING: return "LIFTING";
    case sim_status_t::OUTCOME_SUCCESS: return "SUCCESS";
    case sim_status_t::OUTCOME_DROPPED: return "DROPPED";
    case sim_status_t::OUTCOME_KNOCKED: return "KNOCKED";
    default: return "?";
  }
}

// A restart in these states left the arm at rest and the hand open: starting
// again from ACQUIRE is safe. `stage` tells where a HOLD would have resumed.
bool resumable(int8_t state, int8_t stage) {
  switch (state) {
    case S::STATE_IDLE:
    case S::STATE_ACQUIRE:
    case S::STATE_BASE_APPROACH: return true;
    case S::STATE_HOLD: return stage == S::STAGE_NONE || stage == S::STAGE_BASE;
    default: return false;
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vsgrasp-grasp: start one grasp and wait for its outcome"};
  CommonOptions common;
  add_common_options(app, common);
  std::string mode = "pbvs";
  bool reset = false, randomise = false, no_sim = false;
  int64_t seed = 1;
  double timeout = 240, silence = 3.0;
  std::string on_restart = "resume";
  app.add_option("--mode", mode, "pbvs | open-loop")->check(CLI::IsMember({"pbvs", "open-loop"}))->capture_default_str();
  app.add_flag("--reset", reset, "reset the simulator first");
  app.add_flag("--randomise", randomise, "with --reset: a randomised scenario drawn from --seed");
  app.add_option("--seed", seed, "seed of the reset")->capture_default_str();
  app.add_flag("--no-sim", no_sim, "real robot: do not wait for a simulator's verdict");
  app.add_option("--timeout", timeout, "wall seconds before giving up")->capture_default_str();
  app.add_option("--silence", silence, "wall seconds without SERVO_STATUS (or SIM_STATUS) that fail the grasp")
      ->capture_default_str();
  app.add_option("--on-servo-restart", on_restart,
                 "resume: START again once if the servo restarted before the arm moved; fail: fail at once")
      ->check(CLI::IsMember({"resume", "fail"}))
      ->capture_default_str();
  if (int rc = parse_command_line(app, argc, argv, common, "vsgrasp-grasp"); rc >= 0) return rc;
  auto node = open_lcm_node(common.lcm_url);
  if (!node) return 2;

  servo_status_t last{};
  bool have_status = false;
  int64_t start_utime = 0, done_utime = 0;
  std::map<std::string, double> stage_time;
  std::string last_state;
  int8_t outcome = -1;
  int64_t sim_utime = 0, sim_episode = -1;
  using clk = std::chrono::steady_clock;
  auto last_servo_wall = clk::now(), last_sim_wall = clk::now();
  // The servo run the grasp talks to (SERVO_STATUS.boot_utime; 0 until START
  // is sent), and what it was doing when another run showed up.
  int64_t run_boot = 0, new_boot = 0;
  bool restarted = false;
  int8_t state_before_restart = S::STATE_IDLE, stage_before_restart = S::STAGE_NONE;
  std::string name_before_restart;
  std::string sim_restart;
  node->subscribe<servo_status_t>("SERVO_STATUS", [&](const servo_status_t& m, const MessageInfo&) {
    last_servo_wall = clk::now();
    if (run_boot != 0 && m.boot_utime != run_boot && !restarted) {
      restarted = true;
      new_boot = m.boot_utime;
      state_before_restart = last.state;
      stage_before_restart = last.stage;
      name_before_restart = last.state_name;
      log_warn("the servo restarted (boot utime ", m.boot_utime, ", was ", run_boot, ") during ", last.state_name);
    }
    if (have_status && m.state_name != last_state)
      log_info(last_state, " -> ", m.state_name, ": ", m.transition_reason);
    last = m;
    last_state = m.state_name;
    have_status = true;
  });
  node->subscribe<sim_status_t>("SIM_STATUS", [&](const sim_status_t& m, const MessageInfo&) {
    last_sim_wall = clk::now();
    if (sim_utime > 0 && (m.episode < sim_episode || m.utime < sim_utime) && sim_restart.empty())
      sim_restart = "the simulator restarted (its clock went from " + std::to_string(sim_utime) + " back to " +
                    std::to_string(m.utime) + " us: a new world)";
    outcome = m.grasp_outcome;
    sim_utime = m.utime;
    sim_episode = m.episode;
  });
  const auto deadline = clk::now() + std::chrono::duration<double>(timeout);
  auto spin_until = [&](const std::function<bool()>& done) {
    while (!done() && !shutdown_requested() && clk::now() < deadline) node->handle(0.05);
    return done();
  };
  auto fail_now = [&](const std::string& why) {
    std::printf("GRASP FAILED: mode %s, %s\n", mode.c_str(), why.c_str());
    std::fflush(stdout);
    return 1;
  };
  if (!spin_until([&] { return have_status && (no_sim || sim_utime > 0); })) {
    log_error("no SERVO_STATUS", no_sim ? "" : " or SIM_STATUS", " on ", node->url(), ": is the system up?");
    return 3;
  }
  servo_control_t ctl{};
  ctl.command = servo_control_t::COMMAND_RESET;
  node->publish("SERVO_CONTROL", ctl);
  if (reset && !no_sim) {
    sim_control_t r{};
    r.command = sim_control_t::COMMAND_RESET;
    r.seed = seed;
    r.scenario = sim::unset_scenario_message(randomise);
    const int64_t episode = sim_episode;
    node->publish("SIM_CONTROL", r);
    if (!spin_until([&] { return sim_episode > episode; })) {
      log_error("the simulator did not reset");
      return 3;
    }
  }
  ctl.command = servo_control_t::COMMAND_START;
  ctl.mode = mode;
  run_boot = last.boot_utime;
  node->publish("SERVO_CONTROL", ctl);
  const auto t0 = clk::now();
  last_servo_wall = last_sim_wall = clk::now();
  int resumes_left = on_restart == "resume" ? 1 : 0;
  std::string fault;  // set: the grasp fails at once with this reason
  auto ours = [&] { return last.boot_utime == run_boot; };
  auto watch = [&](const std::function<bool()>& done) {
    return spin_until([&] {
      if (done()) return true;
      const auto now = clk::now();
      if (restarted) {
        restarted = false;
        if (resumes_left > 0 && resumable(state_before_restart, stage_before_restart)) {
          --resumes_left;
          log_warn("resuming: START again (from ACQUIRE, the robot where it stopped)");
          run_boot = new_boot;
          node->publish("SERVO_CONTROL", ctl);
        } else {
          fault = "servo restarted in " + name_before_restart +
                  (resumable(state_before_restart, stage_before_restart)
                       ? " (already resumed once)"
                       : " (not resumed: the arm had left its rest posture)");
          return true;
        }
      }
      if (std::chrono::duration<double>(now - last_servo_wall).count() > silence) {
        fault = "no SERVO_STATUS for " + std::to_string(silence).substr(0, 4) + " s (servo down?) in " + last.state_name;
        return true;
      }
      if (!no_sim && std::chrono::duration<double>(now - last_sim_wall).count() > silence) {
        fault = "no SIM_STATUS for " + std::to_string(silence).substr(0, 4) + " s (simulator down?) in " + last.state_name;
        return true;
      }
      if (!sim_restart.empty()) {
        fault = sim_restart;
        return true;
      }
      return false;
    });
  };
  watch([&] { return ours() && (last.state == S::STATE_ACQUIRE || last.state == S::STATE_FAILED); });
  if (!fault.empty()) return fail_now(fault);
  start_utime = last.utime;
  const bool ended = watch([&] {
    return ours() && (last.state == S::STATE_DONE || last.state == S::STATE_FAILED || last.state == S::STATE_STOPPED);
  });
  if (!fault.empty()) return fail_now(fault);
  if (!ended) {
    log_error("no outcome within ", timeout, " s (state ", last.state_name, ")");
    return 3;
  }
  done_utime = last.utime;
  bool success = last.state == S::STATE_DONE;
  if (!no_sim && success) {
    // The simulator's criterion: lifted 5 cm and held 2 s.
    const int64_t until = sim_utime + 4000000;
    spin_until([&] { return outcome == sim_status_t::OUTCOME_SUCCESS || outcome == sim_status_t::OUTCOME_DROPPED ||
                            outcome == sim_status_t::OUTCOME_KNOCKED || sim_utime > until; });
    success = outcome == sim_status_t::OUTCOME_SUCCESS;
  }
  const double wall = std::chrono::duration<double>(clk::now() - t0).count();
  std::printf("GRASP %s: mode %s, servo %s (%s), %s%.1f s robot time (%.1f s wall)\n", success ? "SUCCEEDED" : "FAILED",
              mode.c_str(), last.state_name.c_str(),
              last.failure_reason.empty() ? last.transition_reason.c_str() : last.failure_reason.c_str(),
              no_sim ? "" : (std::string("simulator outcome ") + outcome_name(outcome) + ", ").c_str(),
              static_cast<double>(done_utime - start_utime) * 1e-6, wall);
  std::fflush(stdout);
  return success ? 0 : 1;
}
