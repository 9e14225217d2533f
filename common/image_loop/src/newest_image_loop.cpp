#include "vsgrasp/image_loop/newest_image_loop.hpp"

#include <algorithm>

#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"

namespace vsgrasp {

bool same_calibration(const camera_info_t& a, const camera_info_t& b) {
  return a.width == b.width && a.height == b.height && std::equal(std::begin(a.K), std::end(a.K), std::begin(b.K)) &&
         a.distortion_model == b.distortion_model && a.distortion == b.distortion;
}

NewestImageStats run_newest_image_loop(LcmNode& node, const std::string& image_channel, Clock& clock,
                                       const std::function<void(const camera_info_t&)>& on_camera,
                                       const std::function<void(const image_t&, int64_t recv_utime)>& process) {
  NewestImageStats stats;
  camera_info_t current;
  bool have_camera = false, have_image = false;
  image_t latest;
  int64_t latest_recv = 0;
  uint64_t refused = 0;
  auto time_ok = [&](int64_t utime, const std::string& channel) {
    const Clock::Verdict v = clock.observe(utime);
    if (usable(v)) return true;
    const uint64_t bad_time = ++stats.refused_time;
    if (bad_time <= 5 || bad_time % 100 == 0)
      log_warn("ignoring ", channel, " with utime ", utime, " (", verdict_name(v), "); ", bad_time, " so far");
    return false;
  };
  node.subscribe<camera_info_t>(image_channel + "_INFO", [&](const camera_info_t& info, const MessageInfo&) {
    if (!time_ok(info.utime, image_channel + "_INFO")) return;
    if (have_camera && same_calibration(current, info)) return;
    try {
      on_camera(info);
      current = info;
      have_camera = true;
      log_info("camera ", info.width, "x", info.height, " fx ", info.K[0], " (", info.distortion_model, ")");
    } catch (const std::exception& e) {
      if (++refused <= 5) log_warn("ignoring ", image_channel, "_INFO: ", e.what());
    }
  });
  node.subscribe<image_t>(image_channel, [&](const image_t& img, const MessageInfo& info) {
    if (!time_ok(img.utime, image_channel)) return;
    if (have_image) ++stats.skipped;
    latest = img;
    latest_recv = info.recv_utime;
    have_image = true;
  });
  while (!shutdown_requested()) {
    if (node.handle(0.1) < 0) continue;
    while (node.handle(0) > 0) {  // drain: only the newest frame is worth processing
    }
    if (!have_image) continue;
    have_image = false;
    process(latest, latest_recv);
    ++stats.processed;
  }
  return stats;
}

}  // namespace vsgrasp
