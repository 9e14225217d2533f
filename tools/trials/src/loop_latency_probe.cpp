#include "vsgrasp/trials/loop_latency_probe.hpp"

#include "vsgrasp/base_command_t.hpp"
#include "vsgrasp/joint_command_t.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::trials {

namespace {
// The wall utime under `key` in the image's metadata (decimal text), 0 if absent or malformed.
int64_t wall_stamp(const image_t& img, const char* key) {
  for (const auto& m : img.metadata) {
    if (m.key != key) continue;
    const std::string text(m.value.begin(), m.value.end());
    try {
      std::size_t used = 0;
      const long long v = std::stoll(text, &used);
      return used == text.size() && v > 0 ? v : 0;
    } catch (const std::exception&) {
      return 0;
    }
  }
  return 0;
}
}  // namespace

int64_t capture_wall_utime(const image_t& img) { return wall_stamp(img, kCaptureWallKey); }

int64_t publish_wall_utime(const image_t& img) { return wall_stamp(img, kPublishWallKey); }

struct LoopLatencyProbe::Impl {
  explicit Impl(const std::string& url) : node(url) {}
  LcmNode node;
  mutable std::mutex mutex;
  LoopLatency latency;
  std::atomic<bool> stop{false};
  std::thread thread;
};

LoopLatencyProbe::LoopLatencyProbe(const std::string& url) : impl_(std::make_unique<Impl>(url)) {
  Impl* p = impl_.get();
  p->node.subscribe<image_t>("CAMERA_BOTTOM", [p](const image_t& m, const MessageInfo& i) {
    std::lock_guard<std::mutex> lock(p->mutex);
    p->latency.on_image(m.utime, capture_wall_utime(m), i.recv_utime, publish_wall_utime(m));
  });
  auto pose = [p](const char* tracker) {
    return [p, tracker](const tracked_pose_t& m, const MessageInfo& i) {
      std::lock_guard<std::mutex> lock(p->mutex);
      p->latency.on_pose(tracker, m.source_utime, i.recv_utime, m.processing_us);
    };
  };
  p->node.subscribe<tracked_pose_t>("HAND_POSE", pose("hand"));
  p->node.subscribe<tracked_pose_t>("OBJECT_POSE", pose("object"));
  auto joints = [p](const joint_command_t& m, const MessageInfo& i) {
    std::lock_guard<std::mutex> lock(p->mutex);
    p->latency.on_command(m.source_utime, i.recv_utime);
  };
  p->node.subscribe<joint_command_t>("ARM_COMMAND", joints);
  p->node.subscribe<joint_command_t>("HEAD_COMMAND", joints);
  p->node.subscribe<base_command_t>("BASE_COMMAND", [p](const base_command_t& m, const MessageInfo& i) {
    std::lock_guard<std::mutex> lock(p->mutex);
    p->latency.on_command(m.source_utime, i.recv_utime);
  });
  p->thread = std::thread([p] {
    while (!p->stop) p->node.handle(0.05);
  });
}

LoopLatencyProbe::~LoopLatencyProbe() { stop(); }

void LoopLatencyProbe::stop() {
  if (!impl_ || impl_->stop) return;
  impl_->stop = true;
  if (impl_->thread.joinable()) impl_->thread.join();
}

LoopLatency LoopLatencyProbe::snapshot() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->latency;
}

}  // namespace vsgrasp::trials
