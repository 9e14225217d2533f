#include "vsgrasp/lcm_relay/relay_stats.hpp"

#include <algorithm>
#include <cstdio>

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
std::string json_escape(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      out += b;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}
void counters_json(std::ostream& os, const ChannelCounters& c) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "\"received\": %llu, \"sent\": %llu, \"dropped\": %llu, \"duplicated\": %llu, \"reordered\": %llu, "
                "\"overflow\": %llu, \"publish_errors\": %llu, \"bytes\": %llu, \"mean_delay_ms\": %.3f, "
                "\"max_delay_ms\": %.3f",
                static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.sent),
                static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(c.duplicated),
                static_cast<unsigned long long>(c.reordered), static_cast<unsigned long long>(c.overflow),
                static_cast<unsigned long long>(c.publish_errors), static_cast<unsigned long long>(c.bytes),
                1e3 * c.mean_delay_s(), 1e3 * c.delay_max_s);
  os << buf;
}
}  // namespace

void RelayStats::write_json(std::ostream& os, double wall_s) const {
  os << "{\n  \"wall_s\": " << wall_s << ",\n  \"ignored\": " << ignored << ",\n  \"directions\": {\n";
  bool first_side = true;
  for (Side s : {Side::Robot, Side::Computer}) {
    os << (first_side ? "" : ",\n") << "    \"" << (s == Side::Robot ? "robot_to_computer" : "computer_to_robot")
       << "\": {\"total\": {";
    first_side = false;
    counters_json(os, total(s));
    os << "}, \"channels\": {";
    bool first = true;
    for (const auto& [key, c] : counters_) {
      if (key.first != s) continue;
      os << (first ? "\n" : ",\n") << "      \"" << json_escape(key.second) << "\": {";
      counters_json(os, c);
      os << "}";
      first = false;
    }
    os << "}}";
  }
  os << "\n  }\n}\n";
}

}  // namespace vsgrasp::relay
