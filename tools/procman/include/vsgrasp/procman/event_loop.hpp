#pragma once
// One iteration of procman's single-threaded loop: wait (bounded) for LCM
// traffic, a command's output or an extra fd (stdin), then dispatch.
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/procman/process_table.hpp"

namespace vsgrasp::procman {

// Waits at most max_wait_ms. Handles every pending LCM message, services the
// process table (if any). Returns true when extra_fd (>= 0) is readable.
bool run_loop_once(LcmNode& node, ProcessTable* table, int max_wait_ms, int extra_fd = -1);

}  // namespace vsgrasp::procman
