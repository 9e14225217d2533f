#pragma once
// Per-group statistics of a campaign: the numbers of the tables.
#include <map>
#include <string>
#include <vector>

#include "vsgrasp/trials/trial_record.hpp"

namespace vsgrasp::trials {

struct Stats {
  int n = 0;
  double mean = kNaN, median = kNaN, min = kNaN, max = kNaN;
};
// NaN values are skipped.
Stats stats_of(std::vector<double> values);

struct GroupSummary {
  std::string group, mode;
  bool sweep = false;
  double linf = kNaN;
  bool override_gain = false;
  Gain arm_gain;
  int n = 0;              // trials run (harness errors excluded)
  int successes = 0;
  int harness_errors = 0;
  int reached_grasp = 0;
  double success_rate = kNaN;  // successes / n
  // Over the trials that reached GRASP:
  Stats time_to_grasp;         // s
  Stats final_error_mm;
  Stats final_error_deg;
  Stats convergence_time;      // s in ARM_SERVO
  Stats total_time;            // s, every trial run
  std::map<std::string, int> failure_causes;  // failure_category -> count
};

// One summary per group, in plan order of the records.
std::vector<GroupSummary> summarise(const std::vector<TrialRecord>& records);

}  // namespace vsgrasp::trials
