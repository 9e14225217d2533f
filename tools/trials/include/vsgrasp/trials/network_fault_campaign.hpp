#pragma once
// The network-fault campaign of docs/reliability.md: the same PBVS trials
// (same seeds) under each condition, the relay between the simulator and the
// trackers + servo, the simulator in real time (fault_link.hpp). One
// vsgrasp-trials run per condition into OUT/<name>; the table comes from their
// trials.csv and the relays' statistics.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "vsgrasp/trials/csv_reader.hpp"

namespace vsgrasp::trials {

struct FaultCondition {
  std::string name;                 // folder and key: "loss5"
  std::string label;                // table row: "5% loss"
  std::vector<std::string> faults;  // --fault specs (none: the relay alone)
};

// Loss 0, 5, 20% and added latency 50, 150 ms, each on the image channels
// (CAMERA_BOTTOM*) and the command channels (*_COMMAND).
std::vector<FaultCondition> default_fault_conditions();

struct CampaignParams {
  int trials = 10;
  long long seed = 100;
  int jobs = 2;
  double timeout_per_trial = 90;
  std::string mode = "pbvs";
};

// vsgrasp-trials --trials N --seed S --mode pbvs --jobs J --relay [--fault F]...
// --timeout-per-trial T --no-plots --out DIR
std::vector<std::string> condition_trials_argv(const std::string& trials_binary, const FaultCondition& c,
                                               const CampaignParams& p, const std::string& out_dir);

// What the relays measured on one channel, summed over the jobs.
struct MeasuredChannel {
  uint64_t received = 0, dropped = 0, sent = 0;
  double delay_sum_ms = 0;  // mean_delay_ms * sent, summed
  double loss() const { return received ? static_cast<double>(dropped) / static_cast<double>(received) : 0.0; }
  double mean_delay_ms() const { return sent ? delay_sum_ms / static_cast<double>(sent) : 0.0; }
};
// Adds the counters of `channel` from one relay statistics JSON (relay_stats.hpp's
// format); false if the channel is not in it.
bool add_relay_channel(const std::string& json, const std::string& channel, MeasuredChannel* out);

struct ConditionResult {
  FaultCondition condition;
  int n = 0, successes = 0, harness_errors = 0, trials_with_hold = 0;
  double hold_mean_s = 0, hold_max_s = 0;  // HOLD time per trial
  int64_t stale_commands = 0, late_commands = 0, watchdog_stops = 0;
  int64_t stale_vision_commands = 0;  // in the states that act on vision: must be 0
  std::string stale_states;           // "ACQUIRE:3;LIFT:1" summed over the trials
  double time_to_grasp_mean_s = 0;  // over the trials that reached GRASP (NaN: none)
  double rtf_mean = 0;              // NaN: unknown
  MeasuredChannel image, arm_command;
  double wall_s = 0;
  double load_mean = 0;             // 1-minute load average, sampled during the row (NaN: unknown)
};

// Statistics of one condition from its trials.csv rows (harness errors not counted).
ConditionResult summarise_condition(const FaultCondition& c, const std::vector<CsvRow>& rows);

std::string fault_table_markdown(const std::vector<ConditionResult>& results, const CampaignParams& p,
                                 const std::string& command, double wall_s);
void write_fault_table_json(std::ostream& os, const std::vector<ConditionResult>& results, const CampaignParams& p,
                            const std::string& command, double wall_s);

}  // namespace vsgrasp::trials
