#pragma once
// Counters of the relay, per direction and channel, and their text forms: a
// one-line summary for the periodic log and a JSON document.
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <utility>

#include "vsgrasp/lcm_relay/delay_queue.hpp"

namespace vsgrasp::relay {

struct ChannelCounters {
  uint64_t received = 0;    // heard on the source side and routed
  uint64_t sent = 0;        // published on the other side (duplicates included)
  uint64_t dropped = 0;     // lost by the fault model
  uint64_t duplicated = 0;  // sent twice
  uint64_t reordered = 0;   // held back by `reorder`
  uint64_t overflow = 0;    // refused: the delay queue was full
  uint64_t publish_errors = 0;
  uint64_t bytes = 0;       // received bytes
  double delay_sum_s = 0, delay_max_s = 0;  // measured, receive to publish
  double mean_delay_s() const { return sent ? delay_sum_s / static_cast<double>(sent) : 0.0; }
};

class RelayStats {
 public:
  ChannelCounters& at(Side from, const std::string& channel) { return counters_[{from, channel}]; }
  const std::map<std::pair<Side, std::string>, ChannelCounters>& all() const { return counters_; }
  uint64_t ignored = 0;  // heard but not routed (the other direction's channels, our own output)
  // Totals over every channel of a direction.
  ChannelCounters total(Side from) const;

  // "up 1500 rx 1425 tx 75 drop (5.0%) 0 dup, delay 150.2 ms; down ... ; queue 3 (2.8 MB)"
  std::string line(std::size_t queue_size, std::size_t queue_bytes) const;
  void write_json(std::ostream& os, double wall_s) const;

 private:
  std::map<std::pair<Side, std::string>, ChannelCounters> counters_;
};

}  // namespace vsgrasp::relay
