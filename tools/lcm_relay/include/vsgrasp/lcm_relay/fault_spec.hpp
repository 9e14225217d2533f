#pragma once
// The faults of one channel pattern, as given on the command line:
//
//   PATTERN:key=value[,key=value...]
//   CAMERA_BOTTOM*:drop=0.05,delay=0.15,jitter=0.02
//   re:(ARM|HEAD)_COMMAND:duplicate=0.1,reorder=0.2,gap=0.05
//
// keys (all optional, at least one):
//   drop=P        probability that a message is lost                [0, 1]
//   delay=S       added latency, seconds of wall time                [0, 10]
//   jitter=S      the latency is drawn uniformly in delay +- jitter
//                 (clipped at 0); large jitter reorders messages     [0, 10]
//   duplicate=P   probability that a message is sent twice (the copy
//                 with its own latency draw)                         [0, 1]
//   reorder=P     probability that a message is held back `gap` more
//                 seconds, so that the next ones overtake it         [0, 1]
//   gap=S         that extra hold (default 0.1 s)                    (0, 10]
// Bad specs throw FaultSpecError naming the spec and the key.
#include <stdexcept>
#include <string>
#include <vector>

#include "vsgrasp/lcm_relay/channel_pattern.hpp"

namespace vsgrasp::relay {

class FaultSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct FaultParams {
  double drop = 0, delay = 0, jitter = 0, duplicate = 0, reorder = 0, gap = 0.1;
  bool none() const { return drop == 0 && delay == 0 && jitter == 0 && duplicate == 0 && reorder == 0; }
};

struct FaultRule {
  ChannelPattern pattern;
  FaultParams params;
};

FaultRule parse_fault_spec(const std::string& spec);
// "drop=0.05,delay=0.15,jitter=0.02" (only the keys that are set).
std::string format_fault_params(const FaultParams& p);

}  // namespace vsgrasp::relay
