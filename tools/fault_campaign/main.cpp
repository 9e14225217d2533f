// vsgrasp-fault-campaign: kill -9 each process of the simulated system in
// turn, mid-grasp, under procman (procman.cfg's sim commands, as ./vsgrasp
// demo runs them), and measure respawn, the robot's stop, the servo's HOLD,
// recovery and the grasp's outcome. Prints a Markdown fragment (and writes
// JSON) for docs/reliability.md.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/fault_campaign/fault_report.hpp"
#include "vsgrasp/fault_campaign/fault_trial.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/process/command_as_typed.hpp"

using namespace vsgrasp;
using namespace vsgrasp::fault_campaign;

int main(int argc, char** argv) {
  CLI::App app{"vsgrasp-fault-campaign: kill -9 each process mid-grasp under procman; Markdown and JSON figures"};
  CommonOptions common;
  add_common_options(app, common);
  std::vector<std::string> processes = simulated_processes();
  std::vector<std::string> stages = {"BASE_APPROACH", "ARM_SERVO"};
  FaultTrialConfig base;
  base.bin_dir = executable_dir();
  base.models_dir = models_dir();
  base.procman_cfg = data_file("procman.cfg");
  std::string out = "/tmp/vsgrasp-fault-campaign-" + std::to_string(getpid());
  std::string report_md, json_file;
  std::vector<std::string> realtime_processes = {"servo"};
  app.add_option("--processes", processes, "procman commands to kill")->delimiter(',')->capture_default_str();
  app.add_option("--stages", stages, "servo states to kill them in")->delimiter(',')->capture_default_str();
  app.add_option("--realtime-processes", realtime_processes,
                 "also kill these with the simulator in real time (the watchdog's case); 'none' for none")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--kill-after", base.kill_after_s, "robot seconds in the stage before the kill")->capture_default_str();
  app.add_option("--seed", base.seed, "vsgrasp-grasp --reset --seed")->capture_default_str();
  app.add_option("--bin", base.bin_dir, "vsgrasp binaries")->capture_default_str();
  app.add_option("--models", base.models_dir, "models folder")->capture_default_str();
  app.add_option("--procman-config", base.procman_cfg, "procman.cfg")->capture_default_str();
  app.add_option("--out", out, "logs of every trial (procman, client, the run's images)")->capture_default_str();
  app.add_option("--report-md", report_md, "also write the Markdown fragment here");
  app.add_option("--json", json_file, "write the figures as JSON here");
  app.add_option("--timeout", base.trial_timeout_s, "wall seconds per grasp")->capture_default_str();
  if (int rc = parse_command_line(app, argc, argv, common, "vsgrasp-fault-campaign"); rc >= 0) return rc;
  const std::string cmd = process::command_as_typed(argc, argv);
  ::mkdir(out.c_str(), 0755);

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<FaultTrialResult> results;
  int k = 0;
  struct Plan {
    std::string process, stage;
    bool realtime;
  };
  std::vector<Plan> plan;
  for (const auto& stage : stages)
    for (const auto& p : processes) plan.push_back({p, stage, false});
  for (const auto& stage : stages)
    for (const auto& p : realtime_processes)
      if (p != "none") plan.push_back({p, stage, true});
  for (const auto& [p, stage, realtime] : plan) {
    if (shutdown_requested()) break;
    {
      FaultTrialConfig c = base;
      c.process = p;
      c.stage = stage;
      c.realtime = realtime;
      c.run_dir = out + "/" + std::to_string(k) + "-" + p + "-" + stage + (realtime ? "-realtime" : "");
      c.lcm_url = "udpm://239.255.76.67:" + std::to_string(7300 + (getpid() % 100) * 4 + (k % 4)) + "?ttl=0";
      ++k;
      log_info("trial ", k, ": kill -9 ", p, " in ", stage, realtime ? " (simulator in real time)" : "");
      FaultTrialResult r = run_fault_trial(c);
      log_info("  ", r.error.empty() ? r.recovery : r.error, "; ", r.outcome);
      results.push_back(std::move(r));
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string md = to_markdown(results, cmd, wall);
  std::fputs(md.c_str(), stdout);
  std::fflush(stdout);
  if (!report_md.empty()) std::ofstream(report_md) << md;
  if (!json_file.empty()) std::ofstream(json_file) << to_json(results, cmd, wall);
  for (const auto& r : results)
    if (!r.error.empty()) return 1;
  return 0;
}
