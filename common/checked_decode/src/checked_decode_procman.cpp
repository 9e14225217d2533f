// The walkers of libbot2's bot_procman types (tools/procman/lcmtypes/), field
// for field in the order of the .lcm files, and their buffer caps.
#include "bot_procman/command2_t.hpp"
#include "bot_procman/deputy_cmd2_t.hpp"
#include "bot_procman/discovery_t.hpp"
#include "bot_procman/info2_t.hpp"
#include "bot_procman/orders2_t.hpp"
#include "bot_procman/printf_t.hpp"
#include "bot_procman/sheriff_cmd2_t.hpp"
#include "checked_decode_cursor.hpp"

namespace vsgrasp {
namespace wire {
namespace {

constexpr std::size_t kD = 8;    // int64
constexpr std::size_t kI = 4;    // int32, float
constexpr std::size_t kB = 1;    // int8, boolean
constexpr std::size_t kStr = 5;  // the shortest string: length 1 and its NUL

// Caps, one line of justification each.
constexpr int32_t kMaxExecBytes = 16 << 10;     // a command line (the kernel's own limit per argument is 128 KiB)
constexpr int32_t kMaxCommands = 1024;          // commands one sheriff manages (procman.cfg has 12)
constexpr int32_t kMaxOptions = 64;             // key/value options per command or message (libbot2 sends none)
constexpr int32_t kMaxPrintfBytes = 64 << 10;   // one chunk of a child's output (the deputy reads 4 KiB at a time)
constexpr std::size_t kTableCap = kSmallCap;    // orders/info for 1024 commands of ~1 KiB each: 1 MiB
constexpr std::size_t kCommandCap = 64u << 10;  // one command alone: a 16 KiB command line and its options
constexpr std::size_t kPrintfCap = 128u << 10;  // a 64 KiB text and two names
constexpr std::size_t kDiscoveryCap = 1024;     // a host name and two integers

constexpr std::size_t kMinCommand = 3 * kStr + 2 * kB + kI + kI;  // command2_t with empty strings and options

bool options(Cursor& c) {
  int32_t n = 0;
  if (!c.count("num_options", kMaxOptions, 2 * kStr, &n)) return false;
  for (int32_t i = 0; i < n; ++i)
    if (!c.string("option_names", kMaxTextBytes)) return false;
  for (int32_t i = 0; i < n; ++i)
    if (!c.string("option_values", kMaxTextBytes)) return false;
  return true;
}

bool walk_command2(Cursor& c) {
  return c.string("exec_str", kMaxExecBytes) && c.string("command_name", kMaxNameBytes) &&
         c.string("group", kMaxNameBytes) && c.skip("auto_respawn,stop_signal", kB, 2) &&
         c.skip("stop_time_allowed", kI) && options(c);
}

bool nested_command2(Cursor& c) {
  Nest n(c, "cmd");
  return walk_command2(c);
}

bool walk_sheriff_cmd2(Cursor& c) {
  return nested_command2(c) && c.skip("desired_runid", kI) && c.skip("force_quit", kB) && c.skip("sheriff_id", kI);
}

bool walk_deputy_cmd2(Cursor& c) {
  return nested_command2(c) && c.skip("pid,actual_runid,exit_code,cpu_usage", kI, 4) &&
         c.skip("mem_vsize_bytes,mem_rss_bytes", kD, 2) && c.skip("sheriff_id", kI);
}

bool walk_orders2(Cursor& c) {
  int32_t n = 0;
  if (!c.skip("utime", kD) || !c.string("host", kMaxNameBytes) || !c.string("sheriff_name", kMaxNameBytes) ||
      !c.count("ncmds", kMaxCommands, kMinCommand + 2 * kI + kB, &n))
    return false;
  for (int32_t i = 0; i < n; ++i) {
    Nest cmd(c, "cmds", i);
    if (!walk_sheriff_cmd2(c)) return false;
  }
  return options(c);
}

bool walk_info2(Cursor& c) {
  int32_t n = 0;
  if (!c.skip("utime", kD) || !c.string("host", kMaxNameBytes) || !c.skip("cpu_load", kI) ||
      !c.skip("phys_mem_total_bytes,phys_mem_free_bytes,swap_total_bytes,swap_free_bytes", kD, 4) ||
      !c.count("ncmds", kMaxCommands, kMinCommand + 5 * kI + 2 * kD, &n))
    return false;
  for (int32_t i = 0; i < n; ++i) {
    Nest cmd(c, "cmds", i);
    if (!walk_deputy_cmd2(c)) return false;
  }
  return options(c);
}

bool walk_printf(Cursor& c) {
  return c.skip("utime", kD) && c.string("deputy_name", kMaxNameBytes) && c.skip("sheriff_id", kI) &&
         c.string("text", kMaxPrintfBytes);
}

bool walk_discovery(Cursor& c) {
  return c.skip("utime", kD) && c.string("host", kMaxNameBytes) && c.skip("nonce", kD);
}

}  // namespace
}  // namespace wire

VSGRASP_DEFINE_CHECKED_DECODE(bot_procman::command2_t, wire::kCommandCap, wire::walk_command2)
VSGRASP_DEFINE_CHECKED_DECODE(bot_procman::sheriff_cmd2_t, wire::kCommandCap, wire::walk_sheriff_cmd2)
VSGRASP_DEFINE_CHECKED_DECODE(bot_procman::deputy_cmd2_t, wire::kCommandCap, wire::walk_deputy_cmd2)
VSGRASP_DEFINE_CHECKED_DECODE(bot_procman::orders2_t, wire::kTableCap, wire::walk_orders2)
VSGRASP_DEFINE_CHECKED_DECODE(bot_procman::info2_t, wire::kTableCap, wire::walk_info2)
VSGRASP_DEFINE_CHECKED_DECODE(bot_procman::printf_t, wire::kPrintfCap, wire::walk_printf)
VSGRASP_DEFINE_CHECKED_DECODE(bot_procman::discovery_t, wire::kDiscoveryCap, wire::walk_discovery)

}  // namespace vsgrasp
