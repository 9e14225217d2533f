#pragma once
// The relay without its transport: a message heard on one side is routed
// (RelayRoutes), given its fate by the fault model (dropped, delayed,
// duplicated, held back) and queued until its release time; release_due()
// hands the due ones to a publisher for the other side. Bytes are relayed as
// they came (never decoded), whatever they are. Times are wall-clock
// microseconds given by the caller.
#include <cstdint>
#include <functional>
#include <string>

#include "vsgrasp/lcm_relay/delay_queue.hpp"
#include "vsgrasp/lcm_relay/fault_model.hpp"
#include "vsgrasp/lcm_relay/relay_routes.hpp"
#include "vsgrasp/lcm_relay/relay_stats.hpp"

namespace vsgrasp::relay {

class Relay {
 public:
  // publish(to, channel, data, size) -> false if the transport refused.
  using Publisher = std::function<bool(Side, const std::string&, const uint8_t*, std::size_t)>;

  Relay(RelayRoutes routes, FaultModel faults, std::size_t max_queue_bytes = 256u << 20);

  // A message heard on `from` at now_us. Returns the number of copies queued.
  int on_message(Side from, const std::string& channel, const void* data, std::size_t size, int64_t now_us);
  // Publishes every message due at now_us, in release order; returns how many.
  std::size_t release_due(int64_t now_us, const Publisher& publish);
  // When the next message falls due (nothing queued: nullopt).
  std::optional<int64_t> next_release() const { return queue_.next_release(); }

  const RelayRoutes& routes() const { return routes_; }
  const FaultModel& faults() const { return faults_; }
  const RelayStats& stats() const { return stats_; }
  const DelayQueue& queue() const { return queue_; }

 private:
  RelayRoutes routes_;
  FaultModel faults_;
  DelayQueue queue_;
  RelayStats stats_;
  uint64_t sequence_ = 0;
};

}  // namespace vsgrasp::relay
