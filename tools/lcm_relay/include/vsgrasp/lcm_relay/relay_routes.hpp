#pragma once
// Which channels cross the relay, and in which direction. The two sets are
// disjoint by construction, so nothing the relay publishes on one side can
// come back to it as input there and be relayed back (LCM delivers a node's
// own multicast to itself):
//
//   computer -> robot: channels matching a `down` pattern;
//   robot -> computer: channels matching an `up` pattern and no `down` one.
//
// The defaults follow the channel contract (lcmtypes/README.md): what the
// servo and the trial runner send to the robot (ARM_, HEAD_, BASE_,
// HAND_COMMAND, SIM_CONTROL) goes down; everything the robot side publishes
// (camera, ROBOT_STATE, SIM_TRUTH, SIM_STATUS...) goes up. The trackers' and
// the servo's own channels (HAND_POSE, OBJECT_POSE, SERVO_*) stay on the
// computer side.
#include <optional>
#include <string>
#include <vector>

#include "vsgrasp/lcm_relay/channel_pattern.hpp"
#include "vsgrasp/lcm_relay/delay_queue.hpp"

namespace vsgrasp::relay {

// "ARM_COMMAND", "HEAD_COMMAND", "BASE_COMMAND", "HAND_COMMAND", "SIM_CONTROL".
std::vector<std::string> default_down_channels();
// "*".
std::vector<std::string> default_up_channels();

class RelayRoutes {
 public:
  // Throws PatternError on a bad pattern.
  RelayRoutes(const std::vector<std::string>& up = default_up_channels(),
              const std::vector<std::string>& down = default_down_channels());

  // The side a message heard on `from` is relayed to, or nothing.
  std::optional<Side> route(Side from, const std::string& channel) const;
  bool up(const std::string& channel) const;    // robot -> computer
  bool down(const std::string& channel) const;  // computer -> robot
  // One regex per side for its LCM subscription (a coarse filter; route() decides).
  std::string subscription(Side side) const;

 private:
  std::vector<ChannelPattern> up_, down_;
};

}  // namespace vsgrasp::relay
