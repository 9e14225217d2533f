#pragma once
// libbot2 bot-procman protocol constants (messaging version 2).
#include <cstdint>
#include <string>

#include "bot_procman/command2_t.hpp"

namespace vsgrasp::procman {

constexpr const char* kOrdersChannel = "PMD_ORDERS2";     // sheriff -> deputy: orders2_t
constexpr const char* kInfoChannel = "PMD_INFO2";         // deputy -> sheriff: info2_t
constexpr const char* kPrintfChannel = "PMD_PRINTF";      // deputy -> sheriff: printf_t
constexpr const char* kDiscoverChannel = "PMD_DISCOVER";  // both: discovery_t

// A deputy spends its first 1.5 s looking for another deputy of its name.
constexpr int64_t kDiscoveryTimeUs = 1500000;
// ... publishing discovery_t every 200 ms meanwhile.
constexpr int64_t kDiscoveryPeriodUs = 200000;
// Orders older than this are ignored by deputies (libbot2: 60 s).
constexpr int64_t kMaxOrdersAgeUs = 60000000;
// Deputy reports older than this are ignored by sheriffs (libbot2: 30 s).
constexpr int64_t kMaxInfoAgeUs = 30000000;

int64_t now_utime();

// The command part of a sheriff's order (sheriff_cmd2_t) or a deputy's report
// (deputy_cmd2_t): libbot2 sends no options.
bot_procman::command2_t make_command2(const std::string& exec, const std::string& name, const std::string& group,
                                      bool auto_respawn, int stop_signal, double stop_time_allowed);

}  // namespace vsgrasp::procman
