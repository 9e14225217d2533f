#include "vsgrasp/trials/markdown_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/trials/job.hpp"

namespace vsgrasp::trials {

namespace {

using report::figure_text;

// A table cell: no '|' and no line break.
std::string cell(std::string s) {
  for (auto& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

std::string method_name(const GroupSummary& g) {
  std::string m = g.mode == "pbvs" ? "PBVS" : g.mode == "open-loop" ? "Open loop (IK on the nominal model)" : g.mode;
  if (g.override_gain) m += ", arm gain " + format_gain(g.arm_gain);
  return m + " (sim)";
}

}  // namespace

std::string format_rate(int successes, int n) {
  if (n <= 0) return "-";
  return fmt::format("{} of {} ({:.0f}%)", successes, n, 100.0 * successes / n);
}

std::string format_mean_median(const Stats& s, int precision) {
  if (s.n == 0) return "-";
  return figure_text(s.mean, precision) + " (median " + figure_text(s.median, precision) + ")";
}

std::string format_causes(const std::map<std::string, int>& causes) {
  if (causes.empty()) return "none";
  std::vector<std::pair<std::string, int>> v(causes.begin(), causes.end());
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string out;
  for (const auto& [c, n] : v) out += (out.empty() ? "" : "; ") + c + " (" + std::to_string(n) + ")";
  return out;
}

void write_table2(std::ostream& os, const std::vector<GroupSummary>& groups) {
  os << "| method | time to grasp (s) | success rate | sensitivity / failure causes |\n";
  os << "|---|---|---|---|\n";
  for (const auto& g : groups) {
    if (g.sweep) continue;
    os << "| " << cell(method_name(g)) << " | " << format_mean_median(g.time_to_grasp) << " | "
       << format_rate(g.successes, g.n) << " | " << cell(format_causes(g.failure_causes)) << " |\n";
  }
  os << "| PBVS (paper, real Pepper) | 28 | 72% (18 of 25) | object tracker lost (lighting), mis-estimated, "
        "badly initialised |\n";
  os << "| MoveIt only (paper, real Pepper) | 2.6 | 23.2% | arm calibration and kinematic inaccuracy |\n";
}

void write_table1(std::ostream& os, const std::vector<GroupSummary>& groups) {
  os << "| linf | final error (mm) | final error (deg) | convergence time (s) | success rate |\n";
  os << "|---|---|---|---|---|\n";
  for (const auto& g : groups) {
    if (!g.sweep) continue;
    os << "| " << figure_text(g.linf, 3) << " | " << format_mean_median(g.final_error_mm) << " | "
       << format_mean_median(g.final_error_deg) << " | " << format_mean_median(g.convergence_time) << " | "
       << format_rate(g.successes, g.n) << " |\n";
  }
  os << "\nThe paper (real Pepper): linf 0.02: 1 mm, 1 deg, 30 s; 0.07: 4 mm, 3 deg, 25 s; 0.1: 6 mm, 8 deg, 12 s.\n";
}

void write_summary_markdown(std::ostream& os, const TrialsOptions& o, const std::vector<GroupSummary>& groups,
                            const CampaignInfo& info, const std::vector<std::string>& plots) {
  os << "# vsgrasp trials\n\n";
  os << info.completed << " of " << info.planned << " trials run" << (info.interrupted ? " (interrupted)" : "")
     << ", seeds " << o.seed << ".." << (o.seed + o.trials - 1) << ", " << o.jobs << " job(s), "
     << figure_text(info.wall_seconds, 0) << " s wall, started " << info.started << ". Per-trial time-out "
     << figure_text(o.timeout_per_trial, 0) << " s sim. A grasp counts as a success only by the simulator's criterion "
     << "(box lifted 5 cm and held 2 s). Times to grasp, final errors and convergence times are over the trials "
     << "that reached GRASP; the final error is the ARM_SERVO error of the last cycle before GRASP.\n\n";
  os << "World: profile " << o.profile << ", start " << (o.start.empty() ? o.profile + "'s own" : o.start)
     << ", disturbances " << (o.disturb.empty() ? "none" : o.disturb) << ", servo settings "
     << (o.servo_config.empty() ? "vsgrasp-servo's servo.yaml" : o.servo_config) << ".\n\n";
  os << "Hand: plate " << (o.hand_plate.empty() ? "roundel (the scenario's)" : o.hand_plate)
     << ", hand tracker --detector " << hand_detector_for(o.hand_plate, o.hand_detector) << ".\n\n";
  os << "## Table 2: method comparison\n\n";
  write_table2(os, groups);
  int harness = 0;
  for (const auto& g : groups) harness += g.harness_errors;
  for (const auto& g : groups)
    if (const std::string line = object_error_line(g); !line.empty()) os << "\n" << g.group << ": " << line << ".\n";
  for (const auto& g : groups) os << "\n" << g.group << ": " << pose_safety_line(g) << ".\n";
  if (harness > 0)
    os << "\n" << harness << " trial(s) could not be run (a process died or did not answer): not counted above, "
       << "see trials.csv.\n";
  if (std::any_of(groups.begin(), groups.end(), [](const GroupSummary& g) { return g.sweep; })) {
    os << "\n## Table 1: gain sweep (linf)\n\n";
    write_table1(os, groups);
  }
  bool any = false;
  for (const auto& p : plots)
    if (!p.empty()) any = true;
  if (any) {
    os << "\n## Plots\n\n";
    for (const auto& p : plots)
      if (!p.empty()) os << "![" << p << "](" << p << ")\n\n";
  }
}

}  // namespace vsgrasp::trials
