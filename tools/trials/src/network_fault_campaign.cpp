#include "vsgrasp/trials/network_fault_campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include "vsgrasp/trials/json_summary.hpp"
#include "vsgrasp/trials/trial_record.hpp"

namespace vsgrasp::trials {

namespace {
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
std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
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

bool add_relay_channel(const std::string& json, const std::string& channel, MeasuredChannel* out) {
  const std::string key = "\"" + channel + "\": {";
  const std::size_t at = json.find(key);
  if (at == std::string::npos) return false;
  const std::size_t end = json.find('}', at);
  const std::string body = json.substr(at + key.size(), end - at - key.size());
  auto field = [&](const std::string& name) {
    const std::size_t p = body.find("\"" + name + "\": ");
    if (p == std::string::npos) return 0.0;
    return std::atof(body.c_str() + p + name.size() + 4);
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
       << fmt(r.hold_mean_s, 2) << " / " << fmt(r.hold_max_s, 2) << " | " << r.trials_with_hold << " | "
       << r.stale_vision_commands << " | " << r.stale_commands
       << (r.stale_states.empty() ? "" : " (" + r.stale_states + ")") << " | " << r.late_commands << " | "
       << r.watchdog_stops << " | "
       << fmt(r.time_to_grasp_mean_s, 1) << " | " << fmt(100 * r.image.loss(), 1) << "%, "
       << fmt(r.image.mean_delay_ms(), 0) << " ms | " << fmt(100 * r.arm_command.loss(), 1) << "%, "
       << fmt(r.arm_command.mean_delay_ms(), 0) << " ms | " << fmt(r.rtf_mean, 2) << " | " << fmt(r.load_mean, 1)
       << " |\n";
  }
  os << "\n" << p.trials << " PBVS trials per condition, seeds " << p.seed << ".." << p.seed + p.trials - 1
     << " in every row, " << p.jobs << " jobs; faults on `CAMERA_BOTTOM*` and `*_COMMAND` through "
     << "vsgrasp-lcm-relay, simulator in real time (a real-time factor below 1 or a high load average means the "
     << "machine could not keep up: rerun that row); campaign wall time " << fmt(wall_s / 60.0, 1) << " min.\n\n";
  os << "```sh\n" << command << "\n```\n";
  return os.str();
}

void write_fault_table_json(std::ostream& os, const std::vector<ConditionResult>& results, const CampaignParams& p,
                            const std::string& command, double wall_s) {
  os << "{\n  \"benchmark\": \"network faults\",\n  \"command\": " << json_string(command) << ",\n"
     << "  \"trials_per_condition\": " << p.trials << ",\n  \"seed\": " << p.seed << ",\n  \"jobs\": " << p.jobs
     << ",\n  \"mode\": " << json_string(p.mode) << ",\n  \"simulator\": \"realtime\",\n"
     << "  \"wall_seconds\": " << json_number(wall_s) << ",\n  \"conditions\": [";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    os << (i ? ",\n" : "\n") << "    {\"name\": " << json_string(r.condition.name)
       << ", \"label\": " << json_string(r.condition.label) << ", \"faults\": [";
    for (std::size_t k = 0; k < r.condition.faults.size(); ++k)
      os << (k ? ", " : "") << json_string(r.condition.faults[k]);
    os << "], \"n\": " << r.n << ", \"successes\": " << r.successes
       << ", \"success_rate\": " << json_number(r.n ? static_cast<double>(r.successes) / r.n : NAN)
       << ", \"harness_errors\": " << r.harness_errors << ", \"hold_mean_s\": " << json_number(r.hold_mean_s)
       << ", \"hold_max_s\": " << json_number(r.hold_max_s) << ", \"trials_with_hold\": " << r.trials_with_hold
       << ", \"stale_vision_commands\": " << r.stale_vision_commands
       << ", \"stale_commands\": " << r.stale_commands << ", \"stale_by_state\": " << json_string(r.stale_states)
       << ", \"late_commands\": " << r.late_commands
       << ", \"watchdog_stops\": " << r.watchdog_stops
       << ", \"time_to_grasp_mean_s\": " << json_number(r.time_to_grasp_mean_s)
       << ", \"image_loss\": " << json_number(r.image.loss())
       << ", \"image_delay_ms\": " << json_number(r.image.mean_delay_ms())
       << ", \"arm_command_loss\": " << json_number(r.arm_command.loss())
       << ", \"arm_command_delay_ms\": " << json_number(r.arm_command.mean_delay_ms())
       << ", \"real_time_factor\": " << json_number(r.rtf_mean) << ", \"load_average\": " << json_number(r.load_mean)
       << ", \"wall_s\": " << json_number(r.wall_s) << "}";
  }
  os << "\n  ]\n}\n";
}

}  // namespace vsgrasp::trials
