#include "vsgrasp/trials/options.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/sim_scenario/scenario.hpp"
#include "vsgrasp/trials/fault_link.hpp"

namespace vsgrasp::trials {

std::vector<double> parse_number_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      throw std::invalid_argument("'" + item + "' is not a number");
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument("'" + item + "' is not a number");
    out.push_back(v);
  }
  if (out.empty()) throw std::invalid_argument("empty list");
  return out;
}

Gain parse_gain(const std::string& text) {
  const std::vector<double> v = parse_number_list(text);
  if (v.size() != 3) throw std::invalid_argument("a gain is three numbers l0,linf,l0' (got '" + text + "')");
  Gain g{v[0], v[1], v[2]};
  if (!(g.l0 > 0) || !(g.linf > 0) || !(g.l0_slope > 0))  // l0 < linf: a rising schedule, the paper's Fig. 5 sweep
    throw std::invalid_argument("a gain needs l0 > 0, linf > 0 and l0' > 0 (got '" + text + "')");
  return g;
}

std::string format_gain(const Gain& g) {
  std::ostringstream os;
  os << g.l0 << "," << g.linf << "," << g.l0_slope;
  return os.str();
}

int campaign_size(const TrialsOptions& o) {
  int groups = (o.sweep_only ? 0 : 1) + (o.compare_open_loop ? 1 : 0) + static_cast<int>(o.sweep_linf.size());
  return groups * o.trials;
}

int8_t parse_disturb(const std::string& text) {
  int bits = 0;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "push") bits |= sim_scenario_t::DISTURB_PUSH;
    else if (item == "light") bits |= sim_scenario_t::DISTURB_LIGHT;
    else if (item == "occluder") bits |= sim_scenario_t::DISTURB_OCCLUDER;
    else if (!(item == "none" && text == "none"))
      throw std::invalid_argument("unknown disturbance '" + item + "' (push, light, occluder)");
  }
  return static_cast<int8_t>(bits);
}

ParseResult parse_trials_arguments(const std::vector<std::string>& args) {
  ParseResult r;
  TrialsOptions& o = r.options;
  o.lcm_url = default_lcm_url();
  std::string gain_text, base_gain_text, sweep_text;
  int plot_trial = -1;

  CLI::App app{"vsgrasp-trials: grasp trials against the simulator (success by the simulator's criterion), "
               "the paper's Table 1 and 2 and the error / joint velocity plots of one trial"};
  app.add_option("--trials", o.trials, "trials per method (and per swept linf value)")->required()
      ->check(CLI::Range(1, 100000));
  app.add_option("--seed", o.seed, "seed of trial 0; trial i uses seed + i (same seeds for every method)")->required();
  app.add_option("--mode", o.mode, "pbvs | open-loop")->required()->check(CLI::IsMember({"pbvs", "open-loop"}));
  app.add_option("--jobs", o.jobs, "parallel jobs, each with its own LCM URL and processes")
      ->check(CLI::Range(1, 16))->capture_default_str();
  app.add_option("--gain", gain_text, "arm gain override l0,linf,l0' (default: the servo's configuration)");
  app.add_option("--base-gain", base_gain_text, "base gain sent with a gain override (default 0.6,0.07,3)");
  app.add_option("--out", o.out, "output folder (trials.csv, summary.json, summary.md, plots, logs)")->required();
  app.add_option("--sweep-linf", sweep_text,
                 "also run N trials per linf value (Table 1), l0 and l0' from --gain or 0.6 and 3");
  app.add_option("--plot-trial", plot_trial, "campaign index of the trial to plot (default: first pbvs success, else 0)");
  app.add_option("--timeout-per-trial", o.timeout_per_trial, "sim seconds from START before a trial times out")
      ->capture_default_str();
  app.add_option("--verdict-grace", o.verdict_grace, "sim seconds after DONE to wait for the simulator's SUCCESS")
      ->capture_default_str();
  app.add_option("--startup-timeout", o.startup_timeout, "wall seconds for a job's processes to come up")
      ->capture_default_str();
  app.add_flag("--keep-logs", o.keep_logs, "record every trial with lcm-logger into OUT/logs/trial<K>.lcmlog");
  app.add_flag("--compare-open-loop", o.compare_open_loop, "after the pbvs trials run the same seeds open loop");
  app.add_flag("--no-plots", o.no_plots, "do not run gnuplot");
  app.add_option("--bin-dir", o.bin_dir, "folder of vsgrasp-sim, -servo, -hand-tracker, -object-tracker "
                                         "(default: next to this executable, then $PATH)");
  app.add_option("--lcm-url", o.lcm_url, "LCM URL where TRIAL_RESULT is also published (default: $LCM_DEFAULT_URL or " +
                                             std::string(kDefaultLcmUrl) + ")")
      ->capture_default_str();
  app.add_option("--log-level", o.log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}))
      ->capture_default_str();

  app.add_option("--fault", o.faults,
                 "network fault between the simulator (robot side) and the trackers + servo (computer side), "
                 "as vsgrasp-lcm-relay takes it: PATTERN:drop=P,delay=S,jitter=S,duplicate=P,reorder=P,gap=S "
                 "(repeatable; implies --relay)");
  app.add_flag("--relay", o.relay, "put vsgrasp-lcm-relay between the simulator and the rest, even without faults");
  app.add_option("--fault-seed", o.fault_seed, "seed of the relay's fault decisions (job J uses it + J; default --seed)");
  app.add_flag("--realtime", o.realtime, "the simulator in real time instead of lockstep (implied by --relay and --fault)");
  app.add_option("--profile", o.profile,
                 "scenario profile of every reset: lab (today's world) | paper (the paper's Pepper: latency, joint "
                 "errors, far start, distractor; sim/README.md)")
      ->check(CLI::IsMember(sim::scenario_profiles()))
      ->capture_default_str();
  app.add_option("--start", o.start,
                 "profile whose start every reset takes: the robot's and the box's poses that profile draws with "
                 "the trial's seed, the rest from --profile (default: --profile's own). --profile paper --start lab "
                 "is the stage-2 calibration campaign: the paper's robot from the lab's near start")
      ->check(CLI::IsMember(sim::scenario_profiles()));
  app.add_option("--disturb", o.disturb,
                 "disturbances the simulator draws with each trial's seed, comma separated: push (the box, 2-5 cm, "
                 "in stage 1 by time or stage 2 by the hand's distance), light (a drop to 30% for 1 s), occluder "
                 "(a panel or a cylinder crossing between the camera and the box); recorded in trials.csv");
  app.add_option("--image-format", o.image_format,
                 "the simulator's image format without a relay: gray (the trackers' own conversion, a third of the "
                 "bytes) or bgr")
      ->check(CLI::IsMember({"gray", "bgr"}))
      ->capture_default_str();
  app.add_option("--lockstep-timeout", o.lockstep_timeout,
                 "wall seconds the lockstep simulator waits for the answer to a frame (default: vsgrasp-sim's, 1 s)");
  app.add_option("--servo-config", o.servo_config,
                 "servo settings (YAML) for every trial, passed to vsgrasp-servo --config (default: its servo.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--hand-mask", o.hand_mask,
                 "the object tracker's hand mask (vsgrasp-object-tracker --hand-mask): on or off (default: its own, off)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--hand-plate", o.hand_plate,
                 "the hand's marker plate in every trial: roundel, qr or none (none: no markers, the hand tracker runs "
                 "--detector mbt; default: the scenario's, roundel)")
      ->check(CLI::IsMember({"roundel", "qr", "none"}));
  app.add_option("--hand-detector", o.hand_detector,
                 "the hand tracker's detector (vsgrasp-hand-tracker --detector): roundel (the plate), mbt (the hand's "
                 "edges, with --hand-plate none) or fused (the roundels when all four are seen, mbt otherwise; the "
                 "roundel plate on); default: mbt with --hand-plate none, else roundel; recorded in summary.md and "
                 "summary.json")
      ->check(CLI::IsMember({"roundel", "mbt", "fused"}));
  app.add_flag("--sweep-only", o.sweep_only, "run only the --sweep-linf groups, not the main group");
  app.add_flag("--latency", o.latency,
               "record the loop's latency in wall time per stage (capture, trackers, servo) into OUT/latency.json");

  std::vector<std::string> store = {"vsgrasp-trials"};
  store.insert(store.end(), args.begin(), args.end());
  std::vector<const char*> argv;
  for (const auto& s : store) argv.push_back(s.c_str());
  std::ostringstream out, err;
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    r.output = out.str() + err.str();
    r.exit_code = code == 0 ? 0 : 2;
    return r;
  }
  auto usage = [&](const std::string& why) {
    r.exit_code = 2;
    r.output = "vsgrasp-trials: " + why + "\nRun with --help for more information.\n";
    return r;
  };
  try {
    if (!gain_text.empty()) o.gain = parse_gain(gain_text);
  } catch (const std::invalid_argument& e) {
    return usage(std::string("--gain: ") + e.what());
  }
  try {
    if (!base_gain_text.empty()) o.base_gain = parse_gain(base_gain_text);
  } catch (const std::invalid_argument& e) {
    return usage(std::string("--base-gain: ") + e.what());
  }
  if (!sweep_text.empty()) {
    try {
      o.sweep_linf = parse_number_list(sweep_text);
    } catch (const std::invalid_argument& e) {
      return usage(std::string("--sweep-linf: ") + e.what());
    }
    for (double v : o.sweep_linf)  // above l0 too: a rising schedule (the paper's l0 = 0.06 with linf 0.07, 0.1)
      if (!(v > 0)) return usage("--sweep-linf: every linf needs linf > 0");
  }
  try {
    o.disturb_bits = parse_disturb(o.disturb);
  } catch (const std::invalid_argument& e) {
    return usage(std::string("--disturb: ") + e.what());
  }
  if (const std::string bad = check_fault_specs(o.faults); !bad.empty()) return usage(bad);
  if (!o.faults.empty()) o.relay = true;
  if (o.relay) o.realtime = true;
  if (!app.count("--fault-seed")) o.fault_seed = o.seed;
  if (!(o.timeout_per_trial > 0)) return usage("--timeout-per-trial must be positive");
  if (!(o.verdict_grace >= 0)) return usage("--verdict-grace must not be negative");
  if (!(o.startup_timeout > 0)) return usage("--startup-timeout must be positive");
  if (!(o.lockstep_timeout >= 0)) return usage("--lockstep-timeout must be 0 (the default) or positive");
  if (o.compare_open_loop && o.mode != "pbvs") return usage("--compare-open-loop needs --mode pbvs");
  if (o.hand_plate == "none" && (o.hand_detector == "roundel" || o.hand_detector == "fused"))
    return usage("--hand-detector " + o.hand_detector + " needs the roundel plate (not --hand-plate none)");
  if (o.hand_plate == "qr" && (o.hand_detector == "roundel" || o.hand_detector == "fused"))
    return usage("--hand-detector " + o.hand_detector + " needs the roundel plate (not --hand-plate qr)");
  if (o.hand_detector == "mbt" && o.hand_plate != "none")
    return usage("--hand-detector mbt needs --hand-plate none (it checks that the back of the hand is plain; fused "
                 "uses the plate)");
  if (o.sweep_only && (o.sweep_linf.empty() || o.compare_open_loop))
    return usage("--sweep-only needs --sweep-linf and no --compare-open-loop");
  if (plot_trial >= 0) {
    if (plot_trial >= campaign_size(o))
      return usage("--plot-trial " + std::to_string(plot_trial) + " is not a trial of this campaign (0.." +
                   std::to_string(campaign_size(o) - 1) + ")");
    o.plot_trial = plot_trial;
  } else if (app.count("--plot-trial")) {
    return usage("--plot-trial must not be negative");
  }
  return r;
}

}  // namespace vsgrasp::trials
