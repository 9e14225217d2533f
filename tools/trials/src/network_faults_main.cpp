// vsgrasp-network-faults: the network-fault table of docs/reliability.md.
// Runs vsgrasp-trials once per condition (same seeds, the relay in the loop,
// the simulator in real time) into OUT/<condition>, then prints the table as
// Markdown (stdout and OUT/faults.md) and writes OUT/faults.json.
#include <unistd.h>

#include <csignal>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>

#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/process/child_process.hpp"
#include "vsgrasp/process/command_as_typed.hpp"
#include "vsgrasp/process/shell_quote.hpp"
#include "vsgrasp/trials/binaries.hpp"
#include "vsgrasp/trials/network_fault_campaign.hpp"

using namespace vsgrasp;
using namespace vsgrasp::trials;
namespace fs = std::filesystem;

namespace {
// What the relay of each job of a condition's run measured on the image and command channels.
void add_relay_stats(const fs::path& dir, int jobs, ConditionResult* r) {
  for (int j = 0; j < jobs; ++j) {
    std::ifstream f(dir / "logs" / ("job" + std::to_string(j)) / "relay_stats.json");
    std::stringstream ss;
    ss << f.rdbuf();
    add_relay_channel(ss.str(), "CAMERA_BOTTOM", &r->image);
    add_relay_channel(ss.str(), "ARM_COMMAND", &r->arm_command);
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vsgrasp-network-faults: PBVS trials under network faults (loss 0/5/20%, +50/+150 ms on the image "
               "and command channels), the table as Markdown and JSON"};
  CampaignParams p;
  std::string out, bin_dir;
  std::vector<std::string> only;
  app.add_option("--trials", p.trials, "trials per condition")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--seed", p.seed, "seed of trial 0 (the same seeds in every condition)")->capture_default_str();
  app.add_option("--jobs", p.jobs, "parallel jobs of each vsgrasp-trials run")->check(CLI::Range(1, 16))->capture_default_str();
  app.add_option("--timeout-per-trial", p.timeout_per_trial, "sim seconds before a trial is a time-out")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--out", out, "output folder (one subfolder per condition, faults.md, faults.json)")->required();
  app.add_option("--conditions", only, "only these conditions (loss0, loss5, loss20, delay50, delay150)")->delimiter(',');
  bool summarise_only = false;
  app.add_flag("--summarise-only", summarise_only,
               "do not run: make the table again from OUT/<condition>/trials.csv of an earlier run");
  app.add_option("--bin-dir", bin_dir, "folder of vsgrasp-trials (default: next to this executable, then $PATH)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  set_log_name("vsgrasp-network-faults");
  install_shutdown_handlers();
  std::vector<FaultCondition> conditions;
  for (const auto& c : default_fault_conditions())
    if (only.empty() || std::find(only.begin(), only.end(), c.name) != only.end()) conditions.push_back(c);
  for (const auto& name : only) {
    bool known = false;
    for (const auto& c : default_fault_conditions()) known = known || c.name == name;
    if (!known) {
      log_error("unknown condition '", name, "' (loss0, loss5, loss20, delay50, delay150)");
      return 2;
    }
  }
  const std::string trials_bin = find_binary("vsgrasp-trials", bin_dir.empty() ? self_dir() : bin_dir);
  if (trials_bin.empty()) {
    log_error("vsgrasp-trials not found");
    return 2;
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    log_error("cannot create ", out, ": ", ec.message());
    return 2;
  }
  std::ostringstream cmd;
  cmd << "vsgrasp-network-faults --trials " << p.trials << " --seed " << p.seed << " --jobs " << p.jobs
      << " --timeout-per-trial " << p.timeout_per_trial;
  if (!only.empty()) {
    cmd << " --conditions ";
    for (std::size_t i = 0; i < only.size(); ++i) cmd << (i ? "," : "") << only[i];
  }
  cmd << " --out " << process::shell_quote(process::relative_word(out, fs::current_path().string()));

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ConditionResult> results;
  for (const auto& c : conditions) {
    if (shutdown_requested()) break;
    const fs::path dir = fs::path(out) / c.name;
    if (summarise_only) {
      std::vector<CsvRow> rows;
      try {
        std::ifstream f(dir / "trials.csv");
        rows = read_csv(f);
      } catch (const std::exception& e) {
        log_error(c.name, ": ", e.what());
      }
      ConditionResult r = summarise_condition(c, rows);
      add_relay_stats(dir, p.jobs, &r);
      r.wall_s = std::numeric_limits<double>::quiet_NaN();
      std::ifstream meta(fs::path(out) / (c.name + ".row"));
      meta >> r.wall_s >> r.load_mean;
      results.push_back(r);
      continue;
    }
    fs::remove_all(dir, ec);
    fs::create_directories(dir, ec);
    const auto argv_c = condition_trials_argv(trials_bin, c, p, dir.string());
    log_info(c.label, ": ", process::join_command(argv_c));
    const auto c0 = std::chrono::steady_clock::now();
    process::ChildProcess child(argv_c, process::ChildOptions::logged_to((fs::path(out) / (c.name + ".log")).string()),
                                c.name);
    std::string why;
    if (!child.start(&why)) {
      log_error(c.name, ": ", why);
      return 1;
    }
    double load_sum = 0;
    int load_n = 0;
    auto last_sample = std::chrono::steady_clock::now() - std::chrono::seconds(10);
    while (child.running()) {
      if (shutdown_requested()) child.stop(10.0, SIGINT);
      if (std::chrono::steady_clock::now() - last_sample > std::chrono::seconds(5)) {
        last_sample = std::chrono::steady_clock::now();
        double l = 0;
        if (std::ifstream("/proc/loadavg") >> l) {
          load_sum += l;
          ++load_n;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    std::vector<CsvRow> rows;
    try {
      std::ifstream f(dir / "trials.csv");
      rows = read_csv(f);
    } catch (const std::exception& e) {
      log_error(c.name, ": ", (dir / "trials.csv").string(), ": ", e.what());
    }
    ConditionResult r = summarise_condition(c, rows);
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    r.load_mean = load_n ? load_sum / load_n : std::numeric_limits<double>::quiet_NaN();
    add_relay_stats(dir, p.jobs, &r);
    log_info(c.label, ": ", r.successes, " of ", r.n, " successes, ", r.stale_vision_commands, " stale-acted commands in vision states (",
             r.stale_commands, " in all), ",
             r.wall_s, " s wall, load ", r.load_mean, " (", child.status_text(), ")");
    std::ofstream(fs::path(out) / (c.name + ".row")) << r.wall_s << " " << r.load_mean << "\n";
    results.push_back(r);
  }
  if (summarise_only) {
    // Wall time and load come from the run's own records (unknown: "-").
    std::ifstream meta(fs::path(out) / "campaign.wall");
    double w = std::numeric_limits<double>::quiet_NaN();
    meta >> w;
    const std::string md = fault_table_markdown(results, p, cmd.str() + " --summarise-only", w);
    std::cout << md;
    std::ofstream(fs::path(out) / "faults.md") << md;
    std::ofstream js(fs::path(out) / "faults.json");
    write_fault_table_json(js, results, p, cmd.str() + " --summarise-only", w);
    return 0;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!summarise_only) std::ofstream(fs::path(out) / "campaign.wall") << wall << "\n";
  const std::string md = fault_table_markdown(results, p, cmd.str(), wall);
  std::cout << md;
  std::ofstream(fs::path(out) / "faults.md") << md;
  std::ofstream js(fs::path(out) / "faults.json");
  write_fault_table_json(js, results, p, cmd.str(), wall);
  log_info("wrote ", (fs::path(out) / "faults.md").string(), " and faults.json in ", wall / 60.0, " min");
  return shutdown_requested() ? 130 : 0;
}
