#pragma once
// Messages waiting for their release time (wall clock, microseconds), in
// release order; equal times keep their arrival order. Bounded in bytes: a
// message that does not fit is refused (the caller counts it).
#include <cstdint>
#include <memory>
#include <optional>
#include <queue>
#include <string>
#include <vector>

namespace vsgrasp::relay {

enum class Side { Robot, Computer };
// "robot", "computer"; the other side.
const char* side_name(Side s);
inline Side other(Side s) { return s == Side::Robot ? Side::Computer : Side::Robot; }

struct QueuedMessage {
  int64_t release_us = 0;
  uint64_t sequence = 0;      // arrival order, for ties
  int64_t received_us = 0;
  Side to = Side::Computer;   // side to publish on
  std::string channel;
  std::shared_ptr<const std::vector<uint8_t>> data;  // shared by duplicates
};

class DelayQueue {
 public:
  explicit DelayQueue(std::size_t max_bytes = 256u << 20) : max_bytes_(max_bytes) {}

  // False if it would exceed the byte bound (the message is not queued).
  bool push(QueuedMessage m);
  // The earliest message if its release time is <= now_us.
  std::optional<QueuedMessage> pop_due(int64_t now_us);
  std::optional<int64_t> next_release() const;
  std::size_t size() const { return heap_.size(); }
  std::size_t bytes() const { return bytes_; }
  bool empty() const { return heap_.empty(); }

 private:
  struct Later {
    bool operator()(const QueuedMessage& a, const QueuedMessage& b) const {
      return a.release_us != b.release_us ? a.release_us > b.release_us : a.sequence > b.sequence;
    }
  };
  std::priority_queue<QueuedMessage, std::vector<QueuedMessage>, Later> heap_;
  std::size_t max_bytes_, bytes_ = 0;
};

}  // namespace vsgrasp::relay
