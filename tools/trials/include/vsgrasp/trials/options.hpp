#pragma once
// The command line of vsgrasp-trials, parsed into plain options. Parsing is
// separate from main so that it can be tested: a usage error is exit code 2.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vsgrasp::trials {

// vpAdaptiveGain(l0, linf, l0'): lambda(|e|) = (l0 - linf) exp(-l0' |e| / (l0 - linf)) + linf.
struct Gain {
  double l0 = 0.6, linf = 0.1, l0_slope = 3.0;
};
// "l0,linf,l0'" -> Gain; throws std::invalid_argument unless 0 < linf <= l0, l0' > 0.
Gain parse_gain(const std::string& text);
// "0.02,0.07,0.1" -> numbers; throws std::invalid_argument on an empty list or a bad number.
std::vector<double> parse_number_list(const std::string& text);
std::string format_gain(const Gain& g);
// --disturb "push,light,occluder" (any of them, comma separated) ->
// sim_scenario_t::DISTURB_* bits; "" or "none" -> 0. Throws
// std::invalid_argument naming an unknown one.
int8_t parse_disturb(const std::string& text);

// Arm gain of a sweep when --gain is not given (Lagadic's Pepper demo arm task).
constexpr Gain kDefaultSweepArmGain{0.6, 0.1, 3.0};
// Base gain sent with every gain override (the servo validates both).
constexpr Gain kDefaultBaseGain{0.6, 0.07, 3.0};

struct TrialsOptions {
  int trials = 0;
  long long seed = 0;
  std::string mode = "pbvs";                 // "pbvs" | "open-loop"
  int jobs = 1;
  std::optional<Gain> gain;                  // --gain: arm gain override
  Gain base_gain = kDefaultBaseGain;         // --base-gain
  std::string out;                           // output folder
  std::vector<double> sweep_linf;            // --sweep-linf
  std::optional<int> plot_trial;             // --plot-trial K (campaign index)
  double timeout_per_trial = 120.0;          // s of sim time
  double verdict_grace = 4.0;                // s of sim time after DONE
  double startup_timeout = 120.0;            // wall s for the job's processes to come up
  bool keep_logs = false;
  bool compare_open_loop = false;
  bool no_plots = false;
  std::string bin_dir;                       // "" = next to this executable, then $PATH
  std::string lcm_url;                       // TRIAL_RESULT is also published here
  std::string log_level = "info";
  // Network faults (fault_link.hpp): the relay between the simulator and the
  // rest, the simulator in real time.
  std::vector<std::string> faults;           // --fault SPEC (repeatable)
  bool relay = false;                        // --relay (also implied by --fault)
  long long fault_seed = 0;                  // --fault-seed (default: --seed)
  bool realtime = false;                     // --realtime (implied by --relay / --fault)
  std::string profile = "lab";               // --profile: the simulator's scenario profile (lab | paper)
  // --start: the profile whose start (robot pose, box pose) every reset takes
  // ("" = --profile's own). `--profile paper --start lab` is the stage-2
  // calibration campaign: the paper's robot (latency, joint errors, light,
  // distractor) from the lab's near start (sim/README.md).
  std::string start;
  // --latency: a listener per job records the loop's wall-time latency per
  // stage (loop_latency.hpp) into OUT/latency.json.
  bool latency = false;
  // --sweep-only: only the --sweep-linf groups (Table 1 without a main group).
  bool sweep_only = false;
  // --image-format: the simulator's images in the jobs without a relay (JobNetwork::image_format).
  std::string image_format = "gray";
  // --lockstep-timeout: JobNetwork::lockstep_timeout.
  double lockstep_timeout = 0;
  // --servo-config: JobNetwork::servo_config (checked to be a readable file).
  std::string servo_config;
  // --hand-mask on|off: JobNetwork::hand_mask ("" leaves the object tracker's default).
  std::string hand_mask;
  // --hand-plate roundel|qr|none: JobNetwork::hand_plate ("": the scenario's).
  std::string hand_plate;
  // --hand-detector roundel|mbt|fused: JobNetwork::hand_detector ("": mbt
  // with --hand-plate none, else roundel).
  std::string hand_detector;
  // --disturb: the disturbances every reset asks the simulator to draw with
  // the trial's seed (parse_disturb; sim/README.md, "Disturbances").
  std::string disturb;
  int8_t disturb_bits = 0;
};

// Trials in the whole campaign (main mode, compared open loop, sweep).
int campaign_size(const TrialsOptions& o);

struct ParseResult {
  int exit_code = -1;   // -1: go on; 0: --help printed; 2: usage error
  std::string output;   // help text or the error message
  TrialsOptions options;
};

// args without the program name.
ParseResult parse_trials_arguments(const std::vector<std::string>& args);

}  // namespace vsgrasp::trials
