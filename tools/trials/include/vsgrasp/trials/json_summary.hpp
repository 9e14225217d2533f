#pragma once
// summary.json: the configuration, then per mode (the main comparison) and
// per swept linf value: n, successes, success_rate, time_to_grasp mean and
// median, final error mean in mm and deg, the failure-cause histogram.
// Written with nlohmann-json: NaN (no value) as null.
#include <ostream>
#include <string>
#include <vector>

#include "vsgrasp/trials/options.hpp"
#include "vsgrasp/trials/summary.hpp"

namespace vsgrasp::trials {

struct CampaignInfo {
  int planned = 0;          // trials in the plan
  int completed = 0;        // trials that ran to an outcome or a harness error
  bool interrupted = false; // SIGINT / SIGTERM before the end
  double wall_seconds = 0;
  std::string started;      // ISO 8601 wall time
};

void write_summary_json(std::ostream& os, const TrialsOptions& o, const std::vector<GroupSummary>& groups,
                        const CampaignInfo& info);

}  // namespace vsgrasp::trials
