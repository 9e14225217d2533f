#include "vsgrasp/trials/json_summary.hpp"

#include <cmath>
#include <cstdio>

namespace vsgrasp::trials {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

namespace {

std::string gain_json(const Gain& g) {
  return "[" + json_number(g.l0) + ", " + json_number(g.linf) + ", " + json_number(g.l0_slope) + "]";
}

void write_group(std::ostream& os, const GroupSummary& g, const std::string& indent) {
  const std::string in = indent + "  ";
  os << "{\n";
  os << in << "\"group\": " << json_string(g.group) << ",\n";
  os << in << "\"mode\": " << json_string(g.mode) << ",\n";
  os << in << "\"arm_gain\": " << (g.override_gain ? gain_json(g.arm_gain) : "null") << ",\n";
  if (g.sweep) os << in << "\"linf\": " << json_number(g.linf) << ",\n";
  os << in << "\"n\": " << g.n << ",\n";
  os << in << "\"successes\": " << g.successes << ",\n";
  os << in << "\"success_rate\": " << json_number(g.success_rate) << ",\n";
  os << in << "\"reached_grasp\": " << g.reached_grasp << ",\n";
  os << in << "\"harness_errors\": " << g.harness_errors << ",\n";
  os << in << "\"time_to_grasp\": {\"n\": " << g.time_to_grasp.n << ", \"mean\": " << json_number(g.time_to_grasp.mean)
     << ", \"median\": " << json_number(g.time_to_grasp.median) << "},\n";
  os << in << "\"final_error\": {\"n\": " << g.final_error_mm.n << ", \"mean_mm\": " << json_number(g.final_error_mm.mean)
     << ", \"mean_deg\": " << json_number(g.final_error_deg.mean) << ", \"median_mm\": "
     << json_number(g.final_error_mm.median) << ", \"median_deg\": " << json_number(g.final_error_deg.median) << "},\n";
  os << in << "\"convergence_time\": {\"n\": " << g.convergence_time.n
     << ", \"mean\": " << json_number(g.convergence_time.mean)
     << ", \"median\": " << json_number(g.convergence_time.median) << "},\n";
  os << in << "\"total_time\": {\"n\": " << g.total_time.n << ", \"mean\": " << json_number(g.total_time.mean)
     << ", \"median\": " << json_number(g.total_time.median) << "},\n";
  os << in << "\"failure_causes\": {";
  bool first = true;
  for (const auto& [cause, count] : g.failure_causes) {
    os << (first ? "" : ", ") << json_string(cause) << ": " << count;
    first = false;
  }
  os << "}\n" << indent << "}";
}

}  // namespace

void write_summary_json(std::ostream& os, const TrialsOptions& o, const std::vector<GroupSummary>& groups,
                        const CampaignInfo& info) {
  os << "{\n  \"configuration\": {\n";
  os << "    \"trials\": " << o.trials << ",\n";
  os << "    \"seed\": " << o.seed << ",\n";
  os << "    \"mode\": " << json_string(o.mode) << ",\n";
  os << "    \"compare_open_loop\": " << (o.compare_open_loop ? "true" : "false") << ",\n";
  os << "    \"jobs\": " << o.jobs << ",\n";
  os << "    \"arm_gain\": " << (o.gain ? gain_json(*o.gain) : "null") << ",\n";
  os << "    \"base_gain\": " << gain_json(o.base_gain) << ",\n";
  os << "    \"sweep_linf\": [";
  for (std::size_t i = 0; i < o.sweep_linf.size(); ++i) os << (i ? ", " : "") << json_number(o.sweep_linf[i]);
  os << "],\n";
  os << "    \"timeout_per_trial_s\": " << json_number(o.timeout_per_trial) << ",\n";
  os << "    \"verdict_grace_s\": " << json_number(o.verdict_grace) << ",\n";
  os << "    \"keep_logs\": " << (o.keep_logs ? "true" : "false") << ",\n";
  os << "    \"simulator\": " << json_string(o.realtime ? "realtime" : "lockstep") << ",\n";
  os << "    \"relay\": " << (o.relay ? "true" : "false") << ",\n";
  os << "    \"faults\": [";
  for (std::size_t i = 0; i < o.faults.size(); ++i) os << (i ? ", " : "") << json_string(o.faults[i]);
  os << "],\n";
  os << "    \"fault_seed\": " << o.fault_seed << ",\n";
  os << "    \"success_criterion\": \"SIM_STATUS.grasp_outcome == OUTCOME_SUCCESS (box lifted 5 cm and held 2 s)\"\n";
  os << "  },\n";
  os << "  \"campaign\": {\"planned\": " << info.planned << ", \"completed\": " << info.completed
     << ", \"interrupted\": " << (info.interrupted ? "true" : "false")
     << ", \"wall_seconds\": " << json_number(info.wall_seconds) << ", \"started\": " << json_string(info.started)
     << "},\n";
  os << "  \"modes\": {";
  bool first = true;
  for (const auto& g : groups) {
    if (g.sweep) continue;
    os << (first ? "\n    " : ",\n    ") << json_string(g.mode) << ": ";
    write_group(os, g, "    ");
    first = false;
  }
  os << (first ? "}" : "\n  }") << ",\n";
  os << "  \"sweep\": [";
  first = true;
  for (const auto& g : groups) {
    if (!g.sweep) continue;
    os << (first ? "\n    " : ",\n    ");
    write_group(os, g, "    ");
    first = false;
  }
  os << (first ? "]" : "\n  ]") << "\n}\n";
}

}  // namespace vsgrasp::trials
