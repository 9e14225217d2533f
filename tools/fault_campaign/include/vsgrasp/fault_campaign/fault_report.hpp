#pragma once
// The campaign's figures: a Markdown fragment (table, notes and the command
// line that produced it) for docs/reliability.md, and the same as JSON.
#include <string>
#include <vector>

#include "vsgrasp/fault_campaign/fault_trial.hpp"

namespace vsgrasp::fault_campaign {

std::string to_markdown(const std::vector<FaultTrialResult>& results, const std::string& command_line,
                        double wall_s);
std::string to_json(const std::vector<FaultTrialResult>& results, const std::string& command_line, double wall_s);

}  // namespace vsgrasp::fault_campaign
