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
  // The object tracker during ARM_SERVO, every image of every trial run
  // (TrialRecord::object_errors, mm), and the images not TRACKING there.
  std::vector<double> object_errors_mm;
  int object_not_tracking = 0;
  // TrialRecord's commands on a LOST object pose and holds on a contradicted one, summed.
  int lost_pose_commands_base = 0, lost_pose_commands_arm = 0, contradicted_holds = 0;
};
// "Commands computed from a LOST object pose: 0 in BASE_APPROACH, 0 in
// ARM_SERVO; 12 HOLD cycles on a contradicted object pose".
std::string pose_safety_line(const GroupSummary& g);
// "Object pose during ARM_SERVO: median 2.1 mm, 95th percentile 5.0 mm over 812
// images (3 not TRACKING)", or "" when no trial of the group got that far.
std::string object_error_line(const GroupSummary& g);

// One summary per group, in plan order of the records.
std::vector<GroupSummary> summarise(const std::vector<TrialRecord>& records);

}  // namespace vsgrasp::trials
