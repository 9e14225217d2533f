#pragma once
// Minimal process log: one line per event on stderr, prefixed with the
// process name and a level, so that procman forwards readable output.
#include <sstream>
#include <string>

namespace vsgrasp {

enum class LogLevel { Debug = 0, Info = 1, Warn = 2, Error = 3 };

void set_log_name(const std::string& process_name);
void set_log_level(LogLevel level);
LogLevel log_level();
void log_line(LogLevel level, const std::string& text);

namespace detail {
inline void append(std::ostringstream&) {}
template <class T, class... Rest>
void append(std::ostringstream& os, const T& v, const Rest&... rest) {
  os << v;
  append(os, rest...);
}
}  // namespace detail

template <class... Args>
void log(LogLevel level, const Args&... args) {
  if (level < log_level()) return;
  std::ostringstream os;
  detail::append(os, args...);
  log_line(level, os.str());
}
template <class... Args> void log_debug(const Args&... a) { log(LogLevel::Debug, a...); }
template <class... Args> void log_info(const Args&... a) { log(LogLevel::Info, a...); }
template <class... Args> void log_warn(const Args&... a) { log(LogLevel::Warn, a...); }
template <class... Args> void log_error(const Args&... a) { log(LogLevel::Error, a...); }

}  // namespace vsgrasp
