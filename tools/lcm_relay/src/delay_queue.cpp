#include "vsgrasp/lcm_relay/delay_queue.hpp"

namespace vsgrasp::relay {

const char* side_name(Side s) { return s == Side::Robot ? "robot" : "computer"; }

bool DelayQueue::push(QueuedMessage m) {
  const std::size_t n = m.data ? m.data->size() : 0;
  if (bytes_ + n > max_bytes_) return false;
  bytes_ += n;
  heap_.push(std::move(m));
  return true;
}

std::optional<QueuedMessage> DelayQueue::pop_due(int64_t now_us) {
  if (heap_.empty() || heap_.top().release_us > now_us) return std::nullopt;
  QueuedMessage m = heap_.top();
  heap_.pop();
  bytes_ -= m.data ? m.data->size() : 0;
  return m;
}

std::optional<int64_t> DelayQueue::next_release() const {
  if (heap_.empty()) return std::nullopt;
  return heap_.top().release_us;
}

}  // namespace vsgrasp::relay
