#include "vsgrasp/trials/network_fault_campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/trials/trial_record.hpp"

namespace vsgrasp::trials {

namespace {
using report::figure_text;
const char* kImages = "CAMERA_BOTTOM*";
const char* kCommands = "*_COMMAND";

double num(const CsvRow& r, const std::string& k) {
  auto it = r.find(k);
  if (it == r.end() || it->second.empty()) return std::numeric_limits<double>::quiet_NaN();
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}
}  // namespace

std::vector<FaultCondition> default_fault_conditions() {
  auto both = [](const std::string& params) {
    return std::vector<std::string>{std::string(kImages) + ":" + params, std::string(kCommands) + ":" + params};
  };
  return {
      {"loss0", "0% loss (relay, no fault)", {}},
      {"loss5", "5% loss", both("drop=0.05")},
      {"loss20", "20% loss", both("drop=0.2")},
      {"delay50", "+50 ms latency", both("delay=0.05")},
      {"delay150", "+150 ms latency", both("delay=0.15")},
  };
}

std::vector<std::string> condition_trials_argv(const std::string& trials_binary, const FaultCondition& c,
                                               const CampaignParams& p, const std::string& out_dir) {
  std::vector<std::string> a = {trials_binary, "--trials", std::to_string(p.trials), "--seed", std::to_string(p.seed),
                                "--mode", p.mode, "--jobs", std::to_string(p.jobs), "--relay"};
  for (const auto& f : c.faults) {
    a.push_back("--fault");
    a.push_back(f);
  }
  std::ostringstream t;
  t << p.timeout_per_trial;
  for (const std::string& s : {std::string("--timeout-per-trial"), t.str(), std::string("--no-plots"),
                               std::string("--out"), out_dir})
    a.push_back(s);
  return a;
}

namespace {
// The first object named `key` in document order, at any depth.
const report::Json* find_object(const report::Json& j, const std::string& key) {
  if (!j.is_object() && !j.is_array()) return nullptr;
  for (const auto& [k, v] : j.items()) {
    if (j.is_object() && k == key && v.is_object()) return &v;
    if (const report::Json* f = find_object(v, key)) return f;
  }
  return nullptr;
}
}  // namespace

bool add_relay_channel(const std::string& json, const std::string& channel, MeasuredChannel* out) {
  const report::Json doc = report::Json::parse(json, nullptr, false);
  if (doc.is_discarded()) return false;
  const report::Json* ch = find_object(doc, channel);
  if (!ch) return false;
  auto field = [&](const char* name) {
    const auto it = ch->find(name);
    return it != ch->end() && it->is_number() ? it->get<double>() : 0.0;
  };
  out->received += static_cast<uint64_t>(field("received"));
  out->dropped += static_cast<uint64_t>(field("dropped"));
  const double sent = field("sent");
  out->sent += static_cast<uint64_t>(sent);
  out->delay_sum_ms += field("mean_delay_ms") * sent;
  return true;
}

ConditionResult summarise_condition(const FaultCondition& c, const std::vector<CsvRow>& rows) {
  ConditionResult r;
  r.condition = c;
  double ttg = 0, rtf = 0;
  int ttg_n = 0, rtf_n = 0;
  std::map<std::string, int64_t> by_state;
  for (const auto& row : rows) {
    if (num(row, "harness_error") == 1) {
      ++r.harness_errors;
      continue;
    }
    ++r.n;
    if (num(row, "success") == 1) ++r.successes;
    const double hold = std::isfinite(num(row, "time_HOLD_s")) ? num(row, "time_HOLD_s") : 0.0;
    r.hold_mean_s += hold;
    r.hold_max_s = std::max(r.hold_max_s, hold);
    if (hold > 0 || num(row, "holds") > 0) ++r.trials_with_hold;
    for (auto [key, dst] : {std::pair<const char*, int64_t*>{"stale_commands", &r.stale_commands},
                            {"late_commands", &r.late_commands},
                            {"watchdog_stops", &r.watchdog_stops}}) {
      const double v = num(row, key);
      if (std::isfinite(v)) *dst += static_cast<int64_t>(v);
    }
    auto it = row.find("stale_by_state");
    if (it != row.end()) r.stale_vision_commands += stale_in_vision_states(it->second);
    if (it != row.end() && !it->second.empty()) {
      std::stringstream ss(it->second);
      std::string item;
      while (std::getline(ss, item, ';')) {
        const std::size_t colon = item.rfind(':');
        if (colon == std::string::npos) continue;
        by_state[item.substr(0, colon)] += std::atoll(item.c_str() + colon + 1);
      }
    }
    if (num(row, "reached_grasp") == 1 && std::isfinite(num(row, "time_to_grasp_s"))) {
      ttg += num(row, "time_to_grasp_s");
      ++ttg_n;
    }
    if (std::isfinite(num(row, "real_time_factor"))) {
      rtf += num(row, "real_time_factor");
      ++rtf_n;
    }
  }
  for (const auto& [state, count] : by_state)
    r.stale_states += (r.stale_states.empty() ? "" : ", ") + state + " " + std::to_string(count);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (r.n) r.hold_mean_s /= r.n;
  r.time_to_grasp_mean_s = ttg_n ? ttg / ttg_n : nan;
  r.rtf_mean = rtf_n ? rtf / rtf_n : nan;
  r.load_mean = nan;  // the runner samples it
  return r;
}

std::string fault_table_markdown(const std::vector<ConditionResult>& results, const CampaignParams& p,
                                 const std::string& command, double wall_s) {
  std::ostringstream os;
  os << "| condition | success | HOLD per trial, mean / max (s) | trials with HOLD | stale-acted commands, "
        "vision states | stale-image moving commands, all states | late commands refused | watchdog stops | "
        "time to grasp (s) | measured image loss, delay | measured ARM_COMMAND loss, delay | real-time factor | load average |\n";
  os << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    os << "| " << r.condition.label << " | " << r.successes << " of " << r.n
       << (r.harness_errors ? " (" + std::to_string(r.harness_errors) + " not run)" : "") << " | "
       << figure_text(r.hold_mean_s, 2) << " / " << figure_text(r.hold_max_s, 2) << " | " << r.trials_with_hold << " | "
       << r.stale_vision_commands << " | " << r.stale_commands
       << (r.stale_states.empty() ? "" : " (" + r.stale_states + ")") << " | " << r.late_commands << " | "
       << r.watchdog_stops << " | "
       << figure_text(r.time_to_grasp_mean_s, 1) << " | " << figure_text(100 * r.image.loss(), 1) << "%, "
       << figure_text(r.image.mean_delay_ms(), 0) << " ms | " << figure_text(100 * r.arm_command.loss(), 1) << "%, "
       << figure_text(r.arm_command.mean_delay_ms(), 0) << " ms | " << figure_text(r.rtf_mean, 2) << " | " << figure_text(r.load_mean, 1)
       << " |\n";
  }
  os << "\n" << p.trials << " PBVS trials per condition, seeds " << p.seed << ".." << p.seed + p.trials - 1
     << " in every row, " << p.jobs << " jobs; faults on `CAMERA_BOTTOM*` and `*_COMMAND` through "
     << "vsgrasp-lcm-relay, simulator in real time (a real-time factor below 1 or a high load average means the "
     << "machine could not keep up: rerun that row); campaign wall time " << figure_text(wall_s / 60.0, 1) << " min.\n\n";
  os << "```sh\n" << command << "\n```\n";
  return os.str();
}

void write_fault_table_json(std::ostream& os, const std::vector<ConditionResult>& results, const CampaignParams& p,
                            const std::string& command, double wall_s) {
  report::Json j;
  j["benchmark"] = "network faults";
  j["command"] = command;
  j["trials_per_condition"] = p.trials;
  j["seed"] = p.seed;
  j["jobs"] = p.jobs;
  j["mode"] = p.mode;
  j["simulator"] = "realtime";
  j["wall_seconds"] = wall_s;
  j["conditions"] = report::Json::array();
  for (const auto& r : results) {
    report::Json c;
    c["name"] = r.condition.name;
    c["label"] = r.condition.label;
    c["faults"] = r.condition.faults;
    c["n"] = r.n;
    c["successes"] = r.successes;
    c["success_rate"] = r.n ? static_cast<double>(r.successes) / r.n : NAN;
    c["harness_errors"] = r.harness_errors;
    c["hold_mean_s"] = r.hold_mean_s;
    c["hold_max_s"] = r.hold_max_s;
    c["trials_with_hold"] = r.trials_with_hold;
    c["stale_vision_commands"] = r.stale_vision_commands;
    c["stale_commands"] = r.stale_commands;
    c["stale_by_state"] = r.stale_states;
    c["late_commands"] = r.late_commands;
    c["watchdog_stops"] = r.watchdog_stops;
    c["time_to_grasp_mean_s"] = r.time_to_grasp_mean_s;
    c["image_loss"] = r.image.loss();
    c["image_delay_ms"] = r.image.mean_delay_ms();
    c["arm_command_loss"] = r.arm_command.loss();
    c["arm_command_delay_ms"] = r.arm_command.mean_delay_ms();
    c["real_time_factor"] = r.rtf_mean;
    c["load_average"] = r.load_mean;
    c["wall_s"] = r.wall_s;
    j["conditions"].push_back(c);
  }
  report::write_json(os, j);
}

}  // namespace vsgrasp::trials
