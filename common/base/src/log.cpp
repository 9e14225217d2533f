#include "vsgrasp/base/log.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace vsgrasp {
namespace {
std::string g_name = "vsgrasp";
std::atomic<int> g_level{static_cast<int>(LogLevel::Info)};
std::mutex g_mutex;
const char* level_name(LogLevel l) {
  switch (l) {
    case LogLevel::Debug: return "debug";
    case LogLevel::Info: return "info";
    case LogLevel::Warn: return "warn";
    case LogLevel::Error: return "error";
  }
  return "?";
}
}  // namespace

void set_log_name(const std::string& process_name) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_name = process_name;
}
void set_log_level(LogLevel level) { g_level = static_cast<int>(level); }
LogLevel log_level() { return static_cast<LogLevel>(g_level.load()); }

void log_line(LogLevel level, const std::string& text) {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "[%s] %s: %s\n", g_name.c_str(), level_name(level), text.c_str());
  std::fflush(stderr);
}

}  // namespace vsgrasp
