// vsgrasp-trials: grasp trials against the simulator. Each job runs its own
// simulator, trackers and servo on its own LCM URL; the results go to
// OUT/trials.csv, summary.json, summary.md and the plots (README.md).
#include <unistd.h>

#include <atomic>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/process/child_process.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/trials/binaries.hpp"
#include "vsgrasp/trials/csv_writer.hpp"
#include "vsgrasp/trials/gnuplot_scripts.hpp"
#include "vsgrasp/trials/job.hpp"
#include "vsgrasp/trials/json_summary.hpp"
#include "vsgrasp/trials/latency_json.hpp"
#include "vsgrasp/trials/loop_latency_probe.hpp"
#include "vsgrasp/trials/markdown_tables.hpp"
#include "vsgrasp/trials/options.hpp"
#include "vsgrasp/trials/progress.hpp"
#include "vsgrasp/trials/summary.hpp"

using namespace vsgrasp;
using namespace vsgrasp::trials;
namespace fs = std::filesystem;

namespace {

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::tm tm{};
  localtime_r(&t, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", &tm);
  return buf;
}

bool write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  return static_cast<bool>(f);
}

int choose_plot_trial(const TrialsOptions& o, const std::vector<TrialRecord>& records) {
  if (o.plot_trial) return *o.plot_trial;
  for (const auto& r : records)
    if (r.success && !r.spec.sweep && r.spec.mode == "pbvs") return r.spec.index;
  for (const auto& r : records)
    for (const auto& c : r.cycles)
      if (c.state == servo_status_t::STATE_ARM_SERVO) return r.spec.index;
  return 0;
}

// Plots of one trial; returns the PNG names relative to out.
std::vector<std::string> make_plots(const fs::path& out, const TrialRecord& r) {
  const std::string terminal = detect_png_terminal();
  if (terminal.empty()) {
    log_warn("gnuplot with a PNG terminal not found: no plots");
    return {};
  }
  const fs::path dir = out / "plots";
  const std::string k = "trial" + std::to_string(r.spec.index);
  const fs::path data = dir / (k + ".dat");
  bool arm_only = false;
  {
    std::ofstream f(data);
    if (write_plot_data(f, r, &arm_only) == 0) {
      log_warn("trial ", r.spec.index, " has no servo cycle: no plots");
      return {};
    }
  }
  PlotRequest p;
  p.data_file = data.string();
  p.terminal = terminal;
  p.title = "trial " + std::to_string(r.spec.index) + " (" + r.spec.group + ", seed " + std::to_string(r.spec.seed) +
            (r.success ? ", success" : ", failed") + (arm_only ? ", ARM_SERVO" : ", whole trial") + ")";
  std::vector<std::string> pngs;
  const std::pair<std::string, std::string> plots[] = {{"error", "error_decay"}, {"velocity", "joint_velocities"}};
  for (const auto& [kind, name] : plots) {
    const std::string png = "plots/" + k + "_" + name + ".png";
    p.png_file = (out / png).string();
    const fs::path script = dir / (k + "_" + name + ".gp");
    write_file(script, kind == "error" ? error_plot_script(p) : velocity_plot_script(p));
    if (run_gnuplot(script.string(), (dir / (k + "_" + name + ".log")).string()) && fs::exists(out / png))
      pngs.push_back(png);
    else
      log_warn("gnuplot failed on ", script.string(), " (see its .log)");
  }
  return pngs;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  ParseResult parsed = parse_trials_arguments(args);
  if (parsed.exit_code >= 0) {
    (parsed.exit_code == 0 ? std::cout : std::cerr) << parsed.output;
    return parsed.exit_code;
  }
  const TrialsOptions o = parsed.options;
  set_log_name("vsgrasp-trials");
  set_log_level(o.log_level == "debug" ? LogLevel::Debug
                : o.log_level == "warn" ? LogLevel::Warn
                : o.log_level == "error" ? LogLevel::Error
                                         : LogLevel::Info);
  install_shutdown_handlers();

  const fs::path out = o.out;
  std::error_code ec;
  fs::create_directories(out / "logs", ec);
  fs::create_directories(out / "plots", ec);
  fs::create_directories(out / "cycles", ec);
  fs::create_directories(out / "objects", ec);
  if (ec) {
    log_error("cannot create ", out.string(), ": ", ec.message());
    return 2;
  }
  const std::string bin_dir = o.bin_dir.empty() ? self_dir() : o.bin_dir;
  std::vector<std::string> missing;
  job_process_commands(bin_dir, "udpm://239.255.76.67:7667?ttl=0", &missing);
  if (o.keep_logs && find_binary("lcm-logger", bin_dir).empty()) missing.push_back("lcm-logger");
  if (o.relay && find_binary("vsgrasp-lcm-relay", bin_dir).empty()) missing.push_back("vsgrasp-lcm-relay");
  if (!missing.empty()) {
    std::string m;
    for (const auto& s : missing) m += " " + s;
    log_error("not found next to vsgrasp-trials (", bin_dir, ") nor on $PATH:", m);
    return 2;
  }

  const std::vector<TrialSpec> plan = make_plan(o);
  const int njobs = std::min<int>(o.jobs, static_cast<int>(plan.size()));
  std::unique_ptr<LcmNode> results_node;
  try {
    results_node = std::make_unique<LcmNode>(o.lcm_url);
  } catch (const std::exception& e) {
    log_warn("TRIAL_RESULT not published on ", o.lcm_url, ": ", e.what());
  }

  const std::string started = now_iso();
  const auto t0 = std::chrono::steady_clock::now();
  log_info(plan.size(), " trials, ", njobs, " job(s), output in ", out.string());
  std::vector<TrialRecord> records(plan.size());
  std::vector<bool> done(plan.size(), false);
  std::atomic<int> next{0};
  std::mutex mutex;
  LoopLatency latency;  // --latency: every job's probe merged
  Progress progress(static_cast<int>(plan.size()), ::isatty(STDERR_FILENO) != 0);

  auto worker = [&](int j) {
    JobConfig c;
    c.job = j;
    c.url = job_lcm_url(j, static_cast<long>(::getpid()));
    c.bin_dir = bin_dir;
    c.log_dir = (out / "logs" / ("job" + std::to_string(j))).string();
    c.trial_log_dir = (out / "logs").string();
    c.keep_logs = o.keep_logs;
    c.network.realtime = o.realtime;
    c.network.image_format = o.image_format;
    c.network.lockstep_timeout = o.lockstep_timeout;
    c.network.servo_config = o.servo_config.empty() ? "" : fs::absolute(o.servo_config).string();
    c.network.hand_mask = o.hand_mask;
    c.network.hand_plate = o.hand_plate;
    c.network.hand_detector = o.hand_detector;
    c.profile = o.profile;
    c.start = o.start;
    c.disturb = o.disturb_bits;
    if (o.relay) {
      c.network.robot_url = robot_lcm_url(j, static_cast<long>(::getpid()));
      c.network.link.enabled = true;
      c.network.link.faults = o.faults;
      c.network.link.seed = static_cast<uint64_t>(o.fault_seed + j);
      c.network.link.stats_json = c.log_dir + "/relay_stats.json";
    }
    c.startup_timeout_s = o.startup_timeout;
    c.limits.timeout_s = o.timeout_per_trial;
    c.limits.verdict_grace_s = o.verdict_grace;
    Job job(c);
    log_info("job ", j, " on ", c.url, ", logs in ", c.log_dir);
    std::unique_ptr<LoopLatencyProbe> probe;
    if (o.latency) {
      try {
        probe = std::make_unique<LoopLatencyProbe>(c.url);
      } catch (const std::exception& e) {
        log_warn("job ", j, ": no latency probe: ", e.what());
      }
    }
    std::string why;
    if (!job.start_processes(&why)) log_warn("job ", j, ": ", why, " (retried at its first trial)");
    int failures_in_a_row = 0;
    while (!shutdown_requested()) {
      const int i = next++;
      if (i >= static_cast<int>(plan.size())) break;
      TrialRecord r = job.run_trial(plan[static_cast<std::size_t>(i)]);
      failures_in_a_row = r.harness_error ? failures_in_a_row + 1 : 0;
      std::lock_guard<std::mutex> lock(mutex);
      if (shutdown_requested() && r.harness_error) break;  // interrupted: not a result
      records[static_cast<std::size_t>(i)] = r;
      done[static_cast<std::size_t>(i)] = true;
      if (results_node) results_node->publish("TRIAL_RESULT", to_trial_result(r, wall_utime()));
      progress.trial_done(r);
      if (failures_in_a_row >= 3) {
        log_error("job ", j, ": 3 trials in a row could not be run, giving up this job");
        break;
      }
    }
    job.stop_processes();
    if (probe) {
      probe->stop();
      std::lock_guard<std::mutex> lock(mutex);
      latency.merge(probe->snapshot());
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < njobs; ++j) threads.emplace_back(worker, j);
  for (auto& t : threads) t.join();
  process::kill_all_children();
  progress.finish();

  std::vector<TrialRecord> finished;
  for (std::size_t i = 0; i < plan.size(); ++i)
    if (done[i]) finished.push_back(records[i]);
  CampaignInfo info;
  info.planned = static_cast<int>(plan.size());
  info.completed = static_cast<int>(finished.size());
  info.interrupted = shutdown_requested();
  info.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  info.started = started;

  const std::vector<GroupSummary> groups = summarise(finished);
  {
    std::ofstream f(out / "trials.csv");
    write_trials_csv(f, finished);
  }
  for (const auto& r : finished) {
    std::ofstream f(out / "cycles" / ("trial" + std::to_string(r.spec.index) + ".csv"));
    write_cycles_csv(f, r);
    std::ofstream objects(out / "objects" / ("trial" + std::to_string(r.spec.index) + ".csv"));
    write_objects_csv(objects, r);
  }
  {
    std::ofstream f(out / "summary.json");
    write_summary_json(f, o, groups, info);
  }
  if (o.latency) {
    std::ofstream f(out / "latency.json");
    write_latency_json(f, latency, o.realtime ? "realtime" : "lockstep");
  }
  std::vector<std::string> plots;
  if (!o.no_plots && !finished.empty()) {
    const int k = choose_plot_trial(o, finished);
    for (const auto& r : finished)
      if (r.spec.index == k) plots = make_plots(out, r);
  }
  {
    std::ofstream f(out / "summary.md");
    write_summary_markdown(f, o, groups, info, plots);
  }
  int harness = 0;
  for (const auto& r : finished) harness += r.harness_error ? 1 : 0;
  for (const auto& g : groups)
    log_info(g.group, ": ", format_rate(g.successes, g.n), " successes, time to grasp ",
             format_mean_median(g.time_to_grasp), " s");
  for (const auto& g : groups)
    if (const std::string line = object_error_line(g); !line.empty()) log_info(g.group, ": ", line);
  for (const auto& g : groups) log_info(g.group, ": ", pose_safety_line(g));
  log_info("wrote ", (out / "summary.md").string());
  if (info.interrupted) return 130;
  return (info.completed < info.planned || harness > 0) ? 1 : 0;
}
