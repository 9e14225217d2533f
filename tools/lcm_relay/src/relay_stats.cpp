#include "vsgrasp/lcm_relay/relay_stats.hpp"

#include <algorithm>
#include <cstdio>

#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"

namespace vsgrasp::relay {

ChannelCounters RelayStats::total(Side from) const {
  ChannelCounters t;
  for (const auto& [key, c] : counters_) {
    if (key.first != from) continue;
    t.received += c.received;
    t.sent += c.sent;
    t.dropped += c.dropped;
    t.duplicated += c.duplicated;
    t.reordered += c.reordered;
    t.overflow += c.overflow;
    t.publish_errors += c.publish_errors;
    t.bytes += c.bytes;
    t.delay_sum_s += c.delay_sum_s;
    t.delay_max_s = std::max(t.delay_max_s, c.delay_max_s);
  }
  return t;
}

std::string RelayStats::line(std::size_t queue_size, std::size_t queue_bytes) const {
  std::string out;
  for (Side s : {Side::Robot, Side::Computer}) {
    const ChannelCounters t = total(s);
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s%s %llu rx %llu tx %llu drop (%.1f%%) %llu dup %llu reord %llu overflow, delay %.1f ms mean %.1f max",
                  out.empty() ? "" : "; ", s == Side::Robot ? "robot->computer" : "computer->robot",
                  static_cast<unsigned long long>(t.received), static_cast<unsigned long long>(t.sent),
                  static_cast<unsigned long long>(t.dropped),
                  t.received ? 100.0 * static_cast<double>(t.dropped) / static_cast<double>(t.received) : 0.0,
                  static_cast<unsigned long long>(t.duplicated), static_cast<unsigned long long>(t.reordered),
                  static_cast<unsigned long long>(t.overflow), 1e3 * t.mean_delay_s(), 1e3 * t.delay_max_s);
    out += buf;
  }
  char q[96];
  std::snprintf(q, sizeof q, "; queue %zu (%.1f MB), %llu ignored", queue_size, static_cast<double>(queue_bytes) / 1e6,
                static_cast<unsigned long long>(ignored));
  return out + q;
}

namespace {
report::Json counters_json(const ChannelCounters& c) {
  return {{"received", c.received},
          {"sent", c.sent},
          {"dropped", c.dropped},
          {"duplicated", c.duplicated},
          {"reordered", c.reordered},
          {"overflow", c.overflow},
          {"publish_errors", c.publish_errors},
          {"bytes", c.bytes},
          {"mean_delay_ms", report::rounded(1e3 * c.mean_delay_s(), 3)},
          {"max_delay_ms", report::rounded(1e3 * c.delay_max_s, 3)}};
}
}  // namespace

void RelayStats::write_json(std::ostream& os, double wall_s) const {
  report::Json j;
  j["wall_s"] = wall_s;
  j["ignored"] = ignored;
  for (Side s : {Side::Robot, Side::Computer}) {
    auto& d = j["directions"][s == Side::Robot ? "robot_to_computer" : "computer_to_robot"];
    d["total"] = counters_json(total(s));
    d["channels"] = report::Json::object();
    for (const auto& [key, c] : counters_)
      if (key.first == s) d["channels"][key.second] = counters_json(c);
  }
  report::write_json(os, j);
}

}  // namespace vsgrasp::relay
