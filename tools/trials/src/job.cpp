#include "vsgrasp/trials/job.hpp"

#include <signal.h>
#include <sys/stat.h>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/process/shell_quote.hpp"
#include "vsgrasp/sim_scenario/scenario.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/trial_result_t.hpp"
#include "vsgrasp/trials/binaries.hpp"

namespace vsgrasp::trials {

using Clock = std::chrono::steady_clock;

std::string job_lcm_url(int job, long pid) {
  const long port = 7700 + (pid % 2000) * 16 + job;
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

std::string hand_detector_for(const std::string& hand_plate, const std::string& detector) {
  if (!detector.empty()) return detector;
  return hand_plate == "none" ? "mbt" : "roundel";
}

std::vector<ProcessCommand> job_process_commands(const std::string& bin_dir, const std::string& url,
                                                 std::vector<std::string>* missing, const JobNetwork& net,
                                                 const std::string& profile) {
  const bool link = net.link.enabled;
  std::vector<ProcessCommand> wanted = {
      {"vsgrasp-sim",
       {"vsgrasp-sim", net.realtime || link ? "--realtime" : "--lockstep", "--lcm-url", link ? net.robot_url : url}},
      {"vsgrasp-hand-tracker", {"vsgrasp-hand-tracker", "--lcm-url", url, "--sim-time"}},
      {"vsgrasp-object-tracker", {"vsgrasp-object-tracker", "--lcm-url", url, "--sim-time"}},
      {"vsgrasp-servo", {"vsgrasp-servo", "--lcm-url", url, "--sim-time"}},
  };
  if (profile != "lab") {
    // The profile's image latency is above the servo's 0.2 s stale bound:
    // both the servo and the simulator's judge get the profile's bound.
    const std::string bound = std::to_string(sim::profile_stale_bound(profile));
    for (auto* a : {&wanted[0].argv, &wanted[3].argv}) a->insert(a->end(), {"--stale-bound", bound});
    wanted[0].argv.insert(wanted[0].argv.end(), {"--profile", profile});
  }
  if (!net.realtime && !link && net.lockstep_timeout > 0)
    wanted[0].argv.insert(wanted[0].argv.end(), {"--lockstep-timeout", std::to_string(net.lockstep_timeout)});
  if (!net.servo_config.empty()) wanted[3].argv.insert(wanted[3].argv.end(), {"--config", net.servo_config});
  if (!net.hand_mask.empty()) wanted[2].argv.insert(wanted[2].argv.end(), {"--hand-mask", net.hand_mask});
  if (const std::string d = hand_detector_for(net.hand_plate, net.hand_detector); d != "roundel")
    wanted[1].argv.insert(wanted[1].argv.end(), {"--detector", d});
  if (!link && !net.image_format.empty())
    wanted[0].argv.insert(wanted[0].argv.end(), {"--format", net.image_format});
  if (link)
    wanted.insert(wanted.begin() + 1,
                  ProcessCommand{"vsgrasp-lcm-relay", relay_argv("vsgrasp-lcm-relay", net.robot_url, url, net.link)});
  std::vector<ProcessCommand> out;
  for (auto c : wanted) {
    const std::string path = find_binary(c.name, bin_dir);
    if (path.empty()) {
      if (missing) missing->push_back(c.name);
      continue;
    }
    c.argv[0] = path;
    out.push_back(c);
  }
  return out;
}

ProcessCommand logger_command(const std::string& lcm_logger, const std::string& url, const std::string& file) {
  return {"lcm-logger", {lcm_logger, "--lcm-url=" + url, "-f", file}};
}

sim_control_t make_sim_reset(int64_t seed, int64_t utime, const std::string& profile, int8_t disturb,
                             const std::string& start) {
  sim_control_t m{};
  m.utime = utime;
  m.command = sim_control_t::COMMAND_RESET;
  m.seed = seed;
  m.scenario = sim::unset_scenario_message(true);
  m.scenario.profile = profile;
  m.scenario.disturb = disturb;
  if (!start.empty() && start != profile) {
    // The start's world of this seed gives the poses; the simulator draws
    // the rest from `profile` (set fields do not shift its other draws).
    const sim::Scenario s = sim::scenario_from_message(sim::unset_scenario_message(true), seed, start);
    m.scenario.box_xy_yaw[0] = s.box_x, m.scenario.box_xy_yaw[1] = s.box_y, m.scenario.box_xy_yaw[2] = s.box_yaw;
    m.scenario.robot_xy_yaw[0] = s.robot_x, m.scenario.robot_xy_yaw[1] = s.robot_y;
    m.scenario.robot_xy_yaw[2] = s.robot_yaw;
  }
  m.nsteps = 0;
  return m;
}

TrialDisturbances drawn_disturbances(const sim_control_t& reset) {
  TrialDisturbances d;
  sim::Scenario s;
  try {
    s = sim::scenario_from_message(reset.scenario, reset.seed);
  } catch (const std::invalid_argument&) {
    return d;
  }
  auto on = [](double v) { return v > 0 ? v : kNaN; };
  d.push_time = on(s.push_time);
  d.push_hand_distance = on(s.push_hand_distance);
  if (s.push_scheduled()) d.push_dx = s.push_xy[0], d.push_dy = s.push_xy[1];
  d.light_drop_time = on(s.light_drop_time);
  if (s.occluder != sim_scenario_t::OCCLUDER_NONE) d.occluder_time = on(s.occluder_time);
  return d;
}

servo_control_t make_servo_control(int8_t command, const TrialSpec& spec, int64_t utime) {
  servo_control_t m{};
  m.utime = utime;
  m.command = command;
  m.override_gain = false;
  m.base_single_dof = false;
  if (command == servo_control_t::COMMAND_START) {
    m.mode = spec.mode;
    if (spec.override_gain) {
      m.override_gain = true;
      m.base_gain[0] = spec.base_gain.l0;
      m.base_gain[1] = spec.base_gain.linf;
      m.base_gain[2] = spec.base_gain.l0_slope;
      m.arm_gain[0] = spec.arm_gain.l0;
      m.arm_gain[1] = spec.arm_gain.linf;
      m.arm_gain[2] = spec.arm_gain.l0_slope;
    }
  }
  return m;
}

Job::Job(JobConfig config) : config_(std::move(config)) {}

Job::~Job() { stop_processes(); }

std::string Job::dead_child() {
  for (auto& c : children_)
    if (!c->running()) return c->name() + " " + c->status_text() + " (see " + c->log_file() + ")";
  return "";
}

bool Job::wait_until(const std::function<bool()>& done, double wall_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wall_s));
  while (!done()) {
    if (shutdown_requested() || Clock::now() > deadline) return false;
    node_->handle(0.05);
  }
  return true;
}

bool Job::start_processes(std::string* why) {
  stop_processes();
  ::mkdir(config_.log_dir.c_str(), 0755);
  std::vector<std::string> missing;
  const auto cmds = job_process_commands(config_.bin_dir, config_.url, &missing, config_.network, config_.profile);
  if (!missing.empty()) {
    *why = "not found: " + missing.front();
    return false;
  }
  if (!node_) {
    try {
      node_ = std::make_unique<LcmNode>(config_.url);
    } catch (const std::exception& e) {
      *why = std::string("LCM: ") + e.what();
      return false;
    }
    node_->subscribe<sim_status_t>("SIM_STATUS", [this](const sim_status_t& m, const MessageInfo&) {
      sim_ = m;
      have_sim_ = true;
      last_sim_wall_ = Clock::now();
      if (recorder_) recorder_->on_sim_status(m);
    });
    node_->subscribe<servo_status_t>("SERVO_STATUS", [this](const servo_status_t& m, const MessageInfo&) {
      servo_ = m;
      have_servo_ = true;
      ++servo_count_;
      if (recorder_) recorder_->on_servo_status(m);
    });
    node_->subscribe<tracked_pose_t>("HAND_POSE", [this](const tracked_pose_t&, const MessageInfo&) { have_hand_ = true; });
    node_->subscribe<tracked_pose_t>("OBJECT_POSE", [this](const tracked_pose_t& m, const MessageInfo&) {
      have_object_ = true;
      if (recorder_) recorder_->on_object_pose(m);
    });
    node_->subscribe<sim_truth_t>("SIM_TRUTH", [this](const sim_truth_t& m, const MessageInfo&) {
      if (recorder_) recorder_->on_sim_truth(m);
    });
  }
  have_sim_ = have_servo_ = have_hand_ = have_object_ = false;
  for (const auto& c : cmds) {
    auto p = std::make_unique<process::ChildProcess>(
        c.argv, process::ChildOptions::logged_to(config_.log_dir + "/" + c.name + ".log"), c.name);
    if (!p->start(why)) return false;
    log_debug("job ", config_.job, ": ", process::join_command(c.argv));
    children_.push_back(std::move(p));
  }
  std::string dead;
  const bool up = wait_until(
      [&] {
        dead = dead_child();
        return !dead.empty() || (have_sim_ && have_servo_ && have_hand_ && have_object_);
      },
      config_.startup_timeout_s);
  if (!dead.empty()) {
    *why = dead;
    return false;
  }
  if (!up) {
    std::string silent;
    if (!have_sim_) silent += " vsgrasp-sim (SIM_STATUS)";
    if (!have_hand_) silent += " vsgrasp-hand-tracker (HAND_POSE)";
    if (!have_object_) silent += " vsgrasp-object-tracker (OBJECT_POSE)";
    if (!have_servo_) silent += " vsgrasp-servo (SERVO_STATUS)";
    *why = shutdown_requested() ? "interrupted"
                                : "no message after " + std::to_string(static_cast<int>(config_.startup_timeout_s)) +
                                      " s from:" + silent;
    return false;
  }
  need_restart_ = false;
  return true;
}

void Job::stop_processes() {
  if (logger_) {
    logger_->stop(3.0, SIGINT);
    logger_.reset();
  }
  // The servo first, so that the robot is left still; then the rest.
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) (*it)->stop();
  children_.clear();
}

TrialRecord Job::run_trial(const TrialSpec& spec) {
  const auto wall0 = Clock::now();
  TrialRecord timed = run_trial_untimed(spec);
  timed.wall_seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  return timed;
}

TrialRecord Job::run_trial_untimed(const TrialSpec& spec) {
  TrialRecorder rec(spec, config_.limits);
  auto harness_fail = [&](const std::string& why) {
    rec.abort(why);
    recorder_ = nullptr;
    need_restart_ = true;
    log_warn("job ", config_.job, ", trial ", spec.index, ": ", why);
    return rec.record();
  };
  if (need_restart_ || children_.empty()) {
    std::string why;
    if (!start_processes(&why)) return harness_fail("processes did not start: " + why);
  }
  if (config_.keep_logs) {
    const std::string logger = find_binary("lcm-logger", config_.bin_dir);
    const std::string file = config_.trial_log_dir + "/trial" + std::to_string(spec.index) + ".lcmlog";
    const ProcessCommand c = logger_command(logger.empty() ? "lcm-logger" : logger, config_.url, file);
    logger_ = std::make_unique<process::ChildProcess>(
        c.argv, process::ChildOptions::logged_to(config_.log_dir + "/lcm-logger.log"), c.name);
    std::string why;
    if (!logger_->start(&why)) log_warn("lcm-logger: ", why);
  }
  auto finish = [&](TrialRecord r) {
    if (logger_) {
      logger_->stop(3.0, SIGINT);
      logger_.reset();
    }
    return r;
  };

  // Reset the servo (stop acting), then the simulator.
  const auto reset_wall0 = Clock::now();
  const TrialSpec none = spec;
  node_->publish("SERVO_CONTROL", make_servo_control(servo_control_t::COMMAND_RESET, none, sim_.utime));
  const int64_t episode_before = have_sim_ ? sim_.episode : -1;
  sim_control_t reset = make_sim_reset(spec.seed, sim_.utime, config_.profile, config_.disturb, config_.start);
  if (!config_.network.hand_plate.empty()) reset.scenario.hand_plate = config_.network.hand_plate;
  rec.set_disturbances(drawn_disturbances(reset));
  node_->publish("SIM_CONTROL", reset);
  std::string dead;
  auto alive = [&] {
    dead = dead_child();
    return dead.empty();
  };
  if (!wait_until([&] { return !alive() || (sim_.episode > episode_before && sim_.seed == spec.seed); }, 30.0) ||
      !dead.empty())
    return finish(harness_fail(!dead.empty() ? dead : "the simulator did not reset within 30 s"));
  // A few frames of the new scene for the trackers.
  if (!wait_until([&] { return !alive() || sim_.frame >= 3; }, 30.0) || !dead.empty())
    return finish(harness_fail(!dead.empty() ? dead : "the simulator made no frame within 30 s of the reset"));
  const uint64_t before = servo_count_;
  node_->publish("SERVO_CONTROL", make_servo_control(servo_control_t::COMMAND_RESET, none, sim_.utime));
  if (!wait_until([&] { return !alive() || (servo_count_ > before && servo_.state == servo_status_t::STATE_IDLE); },
                  10.0) ||
      !dead.empty())
    return finish(harness_fail(!dead.empty() ? dead : "the servo did not answer RESET within 10 s"));

  recorder_ = &rec;
  rec.set_reset_wall_seconds(std::chrono::duration<double>(Clock::now() - reset_wall0).count());
  rec.start(sim_.utime);
  rec.set_sim_baseline(sim_);
  node_->publish("SERVO_CONTROL", make_servo_control(servo_control_t::COMMAND_START, spec, sim_.utime));
  last_sim_wall_ = Clock::now();
  auto last_check = Clock::now();
  while (!rec.finished()) {
    if (shutdown_requested()) {
      recorder_ = nullptr;
      rec.abort("interrupted");
      break;
    }
    node_->handle(0.05);
    const auto now = Clock::now();
    if (now - last_check > std::chrono::milliseconds(500)) {
      last_check = now;
      if (!alive()) return finish(harness_fail(dead));
      if (std::chrono::duration<double>(now - last_sim_wall_).count() > config_.silence_timeout_s)
        return finish(harness_fail("no SIM_STATUS for " + std::to_string(static_cast<int>(config_.silence_timeout_s)) +
                                   " s wall"));
    }
  }
  recorder_ = nullptr;
  node_->publish("SERVO_CONTROL", make_servo_control(servo_control_t::COMMAND_STOP, none, sim_.utime));
  node_->publish("TRIAL_RESULT", to_trial_result(rec.record(), sim_.utime));
  // Let the logger see the result before it stops.
  if (logger_) wait_until([] { return false; }, 0.2);
  return finish(rec.record());
}

}  // namespace vsgrasp::trials
