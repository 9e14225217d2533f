#pragma once
// summary.md: Table 2 of the paper (method | time to grasp | success rate |
// sensitivity / failure causes) for the main mode and the open-loop
// comparison, Table 1 (linf | final error mm | deg | convergence time |
// success rate) for a linf sweep, each with the paper's real-Pepper numbers
// beside ours, and links to the plots.
#include <ostream>
#include <string>
#include <vector>

#include "vsgrasp/trials/json_summary.hpp"
#include "vsgrasp/trials/options.hpp"
#include "vsgrasp/trials/summary.hpp"

namespace vsgrasp::trials {

// "3 of 5 (60%)"; "-" without trials.
std::string format_rate(int successes, int n);
// "12.3 (median 11.0)"; "-" without values.
std::string format_mean_median(const Stats& s, int precision = 1);
// "timeout after # s sim in ARM_SERVO (2), ..." most frequent first; "none" if empty.
std::string format_causes(const std::map<std::string, int>& causes);

void write_table2(std::ostream& os, const std::vector<GroupSummary>& groups);
void write_table1(std::ostream& os, const std::vector<GroupSummary>& groups);
// The whole summary.md; plots are file names relative to OUT ("" = none).
void write_summary_markdown(std::ostream& os, const TrialsOptions& o, const std::vector<GroupSummary>& groups,
                            const CampaignInfo& info, const std::vector<std::string>& plots);

}  // namespace vsgrasp::trials
