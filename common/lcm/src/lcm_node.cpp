#include "vsgrasp/lcm/lcm_node.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"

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

LcmNode::~LcmNode() {
  try {
    for (const std::string& line : input_summary()) log_info(line);
  } catch (...) {
  }
}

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

void LcmNode::note_rejection(const std::string& channel, ChannelStats& s, const char* what,
                             const std::string& detail) {
  s.last_refusal = detail;
  const uint64_t n = s.rejected();
  // The first few rejections of a channel are all logged, then one in a hundred;
  // the destructor logs the totals by kind.
  if (n <= 5 || n % 100 == 0)
    log_warn("rejected message on ", channel, ": ", what, detail.empty() ? "" : " (", detail,
             detail.empty() ? "" : ")", "; ", n, " rejected so far");
}

namespace {
uint64_t* counter_for(ChannelStats& s, DecodeOutcome::Kind kind) {
  switch (kind) {
    case DecodeOutcome::TooLarge: return &s.too_large;
    case DecodeOutcome::BadCount: return &s.bad_count;
    case DecodeOutcome::Truncated: return &s.truncated;
    case DecodeOutcome::WrongType: return &s.wrong_type;
    case DecodeOutcome::TrailingBytes: return &s.trailing_bytes;
    case DecodeOutcome::Ok:
    case DecodeOutcome::Invalid: break;
  }
  return &s.invalid;
}
}  // namespace

void LcmNode::SubscriptionBase::on_buffer(const lcm::ReceiveBuffer* rbuf, const std::string& ch) {
  // Called from LCM's C dispatch: no exception may leave this function.
  try {
    ChannelStats& s = node->stats_[ch];
    ++s.received;
    const std::size_t size = rbuf->data_size;
    DecodeOutcome outcome = decode(rbuf->data, size);
    if (!outcome.ok()) {
      ++*counter_for(s, outcome.kind);
      node->note_rejection(ch, s, decode_kind_name(outcome.kind),
                           std::to_string(size) + " bytes: " + outcome.why);
      return;
    }
    MessageInfo info{ch, rbuf->recv_utime, size};
    try {
      deliver(info);
      ++s.delivered;
    } catch (const std::exception& e) {
      ++s.handler_errors;
      node->note_rejection(ch, s, "handler failed", e.what());
    } catch (...) {
      ++s.handler_errors;
      node->note_rejection(ch, s, "handler failed", "unknown exception");
    }
  } catch (...) {
    // Out of memory while counting or logging: nothing more can be done here.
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

std::vector<std::string> LcmNode::input_summary() const {
  std::vector<std::string> lines;
  for (const auto& [channel, s] : stats_) {
    if (s.rejected() == 0) continue;
    lines.push_back("LCM input " + channel + ": " + std::to_string(s.received) + " received, " +
                    std::to_string(s.delivered) + " delivered, " + std::to_string(s.rejected()) + " rejected (" +
                    "too_large " + std::to_string(s.too_large) + ", bad_count " + std::to_string(s.bad_count) +
                    ", truncated " + std::to_string(s.truncated) + ", wrong_type " + std::to_string(s.wrong_type) +
                    ", trailing_bytes " + std::to_string(s.trailing_bytes) + ", invalid " +
                    std::to_string(s.invalid) + ", handler " + std::to_string(s.handler_errors) + ")");
  }
  return lines;
}

uint64_t LcmNode::total_rejected() const {
  uint64_t n = 0;
  for (const auto& kv : stats_) n += kv.second.rejected();
  return n;
}

}  // namespace vsgrasp
