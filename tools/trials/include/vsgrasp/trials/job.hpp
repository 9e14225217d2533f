#pragma once
// One job of the campaign: its own LCM URL and its own simulator, trackers
// and servo (child processes), running trials one after the other.
//
// A trial: SERVO_CONTROL RESET; SIM_CONTROL RESET (seed, randomised
// scenario) and wait for the simulator's new episode and a few frames;
// SERVO_CONTROL RESET again and START (mode, gains); then the messages go
// to a TrialRecorder until it has the outcome; SERVO_CONTROL STOP; the
// trial_result_t is published on TRIAL_RESULT.
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/process/child_process.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/trials/fault_link.hpp"
#include "vsgrasp/trials/trial_recorder.hpp"

namespace vsgrasp::trials {

// A distinct multicast port per job and per runner (pid), ttl=0.
std::string job_lcm_url(int job, long pid);

struct ProcessCommand {
  std::string name;
  std::vector<std::string> argv;
};
// How a job's processes are connected: by default one URL and the simulator
// in lockstep; realtime, and with a link the simulator on its own robot URL
// behind vsgrasp-lcm-relay (fault_link.hpp).
struct JobNetwork {
  bool realtime = false;
  std::string robot_url;  // with link.enabled
  FaultLink link;
  // The simulator's image format (vsgrasp-sim --format) without a link:
  // "gray" by default, the very pixels both trackers make of the BGR render
  // (the same cvtColor), a third of the bytes on the bus. With a link the
  // simulator keeps its BGR default, as the network-fault figures were measured.
  std::string image_format = "gray";
  // vsgrasp-sim --lockstep-timeout: wall seconds a lockstep simulator waits
  // for the answer to a frame (0: the simulator's default). Sanitized or very
  // loaded machines need longer than a tracker's slowest image.
  double lockstep_timeout = 0;
  // vsgrasp-servo --config: the servo's settings file for every trial of the
  // campaign (empty: the servo's default servo.yaml). Table 1's sweep gives
  // the paper's slow gains a longer ARM_SERVO time-out this way.
  std::string servo_config;
  // vsgrasp-object-tracker --hand-mask on|off ("": the tracker's default).
  std::string hand_mask;
  // The scenario's hand plate (--hand-plate): "none" also starts the hand
  // tracker with --detector mbt (the hand's edges, no markers); "": the scenario's.
  std::string hand_plate;
  // vsgrasp-hand-tracker --detector (--hand-detector): roundel, mbt or fused;
  // "": hand_detector_for(hand_plate, "").
  std::string hand_detector;
};
// The hand tracker's detector of a campaign: `detector` when given, else mbt
// for the plate "none" and roundel otherwise (the tracker's default).
std::string hand_detector_for(const std::string& hand_plate, const std::string& detector);

// vsgrasp-sim --lockstep (or --realtime), both trackers and the servo on
// `url`, all on sim time; with a link the simulator on net.robot_url and the
// relay after it. Binaries are looked up with find_binary(name, bin_dir); the
// names not found are appended to *missing.
std::vector<ProcessCommand> job_process_commands(const std::string& bin_dir, const std::string& url,
                                                 std::vector<std::string>* missing, const JobNetwork& net = {},
                                                 const std::string& profile = "lab");
// lcm-logger --lcm-url=URL -f FILE (it takes --lcm-url= but not -l URL).
ProcessCommand logger_command(const std::string& lcm_logger, const std::string& url, const std::string& file);

// SIM_CONTROL reset with `seed` and a randomised scenario, every field unset,
// asking for the `disturb` (DISTURB_* bits) disturbances.
// With `start` (a profile other than `profile`), the reset sets the robot's
// and the box's start poses to those `start` draws with the seed; the rest is
// drawn from `profile`.
sim_control_t make_sim_reset(int64_t seed, int64_t utime, const std::string& profile = "", int8_t disturb = 0,
                             const std::string& start = "");
// The disturbances that reset draws (what the simulator draws from it with
// its seed; all NaN when it draws none or the reset would be refused).
TrialDisturbances drawn_disturbances(const sim_control_t& reset);
// SERVO_CONTROL: RESET / STOP carry nothing; START carries the mode and,
// with spec.override_gain, both gains.
servo_control_t make_servo_control(int8_t command, const TrialSpec& spec, int64_t utime);

struct JobConfig {
  int job = 0;
  std::string url;
  std::string bin_dir;
  std::string log_dir;        // OUT/logs/job<J>: the children's logs
  std::string trial_log_dir;  // OUT/logs: trial<K>.lcmlog with keep_logs
  bool keep_logs = false;
  JobNetwork network;         // realtime / relay with faults
  std::string profile = "lab";  // scenario profile (--profile)
  std::string start;            // --start: the profile the start poses come from ("" = profile's)
  int8_t disturb = 0;           // --disturb: DISTURB_* bits of every reset
  double startup_timeout_s = 120;
  double silence_timeout_s = 30;  // wall s without SIM_STATUS during a trial
  RecorderLimits limits;
};

class Job {
 public:
  explicit Job(JobConfig config);
  ~Job();

  // Starts the processes and waits until each has spoken on the bus.
  bool start_processes(std::string* why);
  void stop_processes();
  // Runs one trial (restarting the processes first if the last one broke).
  TrialRecord run_trial(const TrialSpec& spec);

  const JobConfig& config() const { return config_; }

 private:
  TrialRecord run_trial_untimed(const TrialSpec& spec);
  bool wait_until(const std::function<bool()>& done, double wall_s);
  std::string dead_child();

  JobConfig config_;
  std::unique_ptr<LcmNode> node_;
  std::vector<std::unique_ptr<process::ChildProcess>> children_;
  std::unique_ptr<process::ChildProcess> logger_;
  TrialRecorder* recorder_ = nullptr;
  bool need_restart_ = false;
  bool have_sim_ = false, have_servo_ = false, have_hand_ = false, have_object_ = false;
  sim_status_t sim_{};
  servo_status_t servo_{};
  uint64_t servo_count_ = 0;
  std::chrono::steady_clock::time_point last_sim_wall_{};
};

}  // namespace vsgrasp::trials
