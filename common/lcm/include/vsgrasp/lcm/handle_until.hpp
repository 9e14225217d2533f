#pragma once
// Dispatching an LcmNode until a condition holds or a deadline (tools and tests).
#include <cstdint>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"

namespace vsgrasp {

// Handles messages until done() or timeout_s of wall time; true if done().
template <class Pred>
bool handle_until(LcmNode& node, Pred done, double timeout_s) {
  const int64_t end = wall_utime() + static_cast<int64_t>(timeout_s * 1e6);
  while (!done()) {
    if (wall_utime() > end) return false;
    node.handle(0.02);
  }
  return true;
}

}  // namespace vsgrasp
