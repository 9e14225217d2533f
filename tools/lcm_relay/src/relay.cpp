#include "vsgrasp/lcm_relay/relay.hpp"

#include <algorithm>
#include <cmath>

namespace vsgrasp::relay {

Relay::Relay(RelayRoutes routes, FaultModel faults, std::size_t max_queue_bytes)
    : routes_(std::move(routes)), faults_(std::move(faults)), queue_(max_queue_bytes) {}

int Relay::on_message(Side from, const std::string& channel, const void* data, std::size_t size, int64_t now_us) {
  const std::optional<Side> to = routes_.route(from, channel);
  if (!to) {
    ++stats_.ignored;
    return 0;
  }
  ChannelCounters& c = stats_.at(from, channel);
  ++c.received;
  c.bytes += size;
  const FaultDecision d = faults_.decide(channel);
  if (d.dropped) {
    ++c.dropped;
    return 0;
  }
  if (d.reordered) ++c.reordered;
  if (d.duplicated) ++c.duplicated;
  const auto* bytes = static_cast<const uint8_t*>(data);
  auto shared = std::make_shared<const std::vector<uint8_t>>(bytes, bytes + (data ? size : 0));
  int queued = 0;
  for (double delay : d.delays_s) {
    QueuedMessage m;
    m.release_us = now_us + static_cast<int64_t>(std::llround(delay * 1e6));
    m.sequence = sequence_++;
    m.received_us = now_us;
    m.to = *to;
    m.channel = channel;
    m.data = shared;
    if (queue_.push(std::move(m))) ++queued;
    else ++c.overflow;
  }
  return queued;
}

std::size_t Relay::release_due(int64_t now_us, const Publisher& publish) {
  std::size_t n = 0;
  while (auto m = queue_.pop_due(now_us)) {
    ChannelCounters& c = stats_.at(other(m->to), m->channel);
    if (publish(m->to, m->channel, m->data->data(), m->data->size())) {
      ++c.sent;
      const double delay = static_cast<double>(now_us - m->received_us) * 1e-6;
      c.delay_sum_s += delay;
      c.delay_max_s = std::max(c.delay_max_s, delay);
    } else {
      ++c.publish_errors;
    }
    ++n;
  }
  return n;
}

}  // namespace vsgrasp::relay
