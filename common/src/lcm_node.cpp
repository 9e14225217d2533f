#include "vsgrasp/common/lcm_node.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "vsgrasp/common/clock.hpp"
#include "vsgrasp/common/log.hpp"
#include "vsgrasp/common/shutdown.hpp"

namespace vsgrasp {

std::string default_lcm_url() {
  const char* env = std::getenv("LCM_DEFAULT_URL");
  if (env && *env) return env;
  return kDefaultLcmUrl;
}

std::string with_receive_buffer(const std::string& url, std::size_t bytes) {
  // Images are ~1 MB: with the kernel's default UDP receive buffer (~200 KB)
  // LCM drops their fragments. Ask for a bigger buffer unless the URL says.
  if (url.rfind("udpm://", 0) != 0 || url.find("recv_buf_size=") != std::string::npos) return url;
  return url + (url.find('?') == std::string::npos ? "?" : "&") + "recv_buf_size=" + std::to_string(bytes);
}

LcmNode::LcmNode(const std::string& url) : url_(url.empty() ? default_lcm_url() : url) {
  lcm_ = std::make_unique<lcm::LCM>(with_receive_buffer(url_, kReceiveBufferBytes));
  if (!lcm_->good()) throw LcmError("cannot open LCM URL '" + url_ + "'");
}

LcmNode::~LcmNode() = default;

std::unique_ptr<LcmNode> open_lcm_node(const std::string& url) {
  try {
    return std::make_unique<LcmNode>(url);
  } catch (const LcmError& e) {
    log_error(e.what());
    return nullptr;
  }
}

bool LcmNode::publish_raw(const std::string& channel, const void* data, std::size_t size) {
  if (lcm_->publish(channel, data, static_cast<unsigned int>(size)) != 0)
    return publish_failed(channel, "lcm publish failed");
  return true;
}

bool LcmNode::publish_failed(const std::string& channel, const char* why) {
  log_error("publish on ", channel, ": ", why);
  return false;
}

void LcmNode::note_rejection(const std::string& channel, const char* what, const std::string& detail) {
  const ChannelStats& s = stats_[channel];
  const uint64_t n = s.rejected();
  // The first few rejections are all logged, then one in a hundred.
  if (n <= 5 || n % 100 == 0)
    log_warn("rejected message on ", channel, ": ", what, detail.empty() ? "" : " (", detail,
             detail.empty() ? "" : ")", "; ", n, " rejected so far");
}

void LcmNode::SubscriptionBase::on_buffer(const lcm::ReceiveBuffer* rbuf, const std::string& ch) {
  ChannelStats& s = node->stats_[ch];
  ++s.received;
  const int used = decode(rbuf->data, rbuf->data_size);
  if (used < 0) {
    ++s.decode_errors;
    node->note_rejection(ch, "cannot decode", std::to_string(rbuf->data_size) +
                                                  " bytes: truncated, corrupt or another type");
    return;
  }
  if (static_cast<uint32_t>(used) != rbuf->data_size) {
    ++s.size_errors;
    node->note_rejection(ch, "wrong size", std::to_string(rbuf->data_size) + " bytes, message is " +
                                               std::to_string(used));
    return;
  }
  MessageInfo info{ch, rbuf->recv_utime, rbuf->data_size};
  try {
    deliver(info);
    ++s.delivered;
  } catch (const std::exception& e) {
    ++s.handler_errors;
    node->note_rejection(ch, "handler failed", e.what());
  }
}

int LcmNode::handle(double timeout_s) {
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000.0));
  const int rc = lcm_->handleTimeout(ms);
  if (rc > 0) return 1;
  if (rc == 0) return 0;
  return -1;
}

void LcmNode::spin(double tick_s, const std::function<void()>& on_tick) {
  stop_ = false;
  int64_t next_tick = wall_utime() + static_cast<int64_t>(tick_s * 1e6);
  while (!stop_ && !shutdown_requested()) {
    const int64_t now = wall_utime();
    const double wait = std::max(0.0, (next_tick - now) * 1e-6);
    handle(wait);
    if (wall_utime() >= next_tick) {
      next_tick = wall_utime() + static_cast<int64_t>(tick_s * 1e6);
      if (on_tick) on_tick();
    }
  }
}

ChannelStats LcmNode::stats(const std::string& channel) const {
  auto it = stats_.find(channel);
  return it == stats_.end() ? ChannelStats{} : it->second;
}

uint64_t LcmNode::total_rejected() const {
  uint64_t n = 0;
  for (const auto& kv : stats_) n += kv.second.rejected();
  return n;
}

}  // namespace vsgrasp
