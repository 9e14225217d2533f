#pragma once
// The campaign: every trial to run, in order. Groups are the rows of the
// tables: the main mode, the open-loop comparison (same seeds) and one group
// per swept linf value (same seeds again).
#include <cstdint>
#include <string>
#include <vector>

#include "vsgrasp/trials/options.hpp"

namespace vsgrasp::trials {

struct TrialSpec {
  int index = 0;              // campaign index (trial_result_t.trial, OUT/logs/trial<K>.lcmlog)
  int index_in_group = 0;
  std::string group;          // "pbvs", "open-loop", "pbvs linf=0.02"
  std::string mode;           // "pbvs" | "open-loop"
  int64_t seed = 0;
  bool override_gain = false; // send arm_gain / base_gain with START
  Gain arm_gain;              // meaningful with override_gain
  Gain base_gain;
  bool sweep = false;         // a Table 1 group
  double linf = 0;            // with sweep
};

std::vector<TrialSpec> make_plan(const TrialsOptions& o);
// Group names in plan order, without repeats.
std::vector<std::string> group_names(const std::vector<TrialSpec>& plan);

}  // namespace vsgrasp::trials
