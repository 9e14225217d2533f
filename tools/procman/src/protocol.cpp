#include "vsgrasp/procman/protocol.hpp"

#include <sys/time.h>

namespace vsgrasp::procman {

int64_t now_utime() {
  timeval tv{};
  gettimeofday(&tv, nullptr);
  return static_cast<int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
}

bot_procman::command2_t make_command2(const std::string& exec, const std::string& name, const std::string& group,
                                      bool auto_respawn, int stop_signal, double stop_time_allowed) {
  bot_procman::command2_t c;
  c.exec_str = exec;
  c.command_name = name;
  c.group = group;
  c.auto_respawn = auto_respawn ? 1 : 0;
  c.stop_signal = static_cast<int8_t>(stop_signal);
  c.stop_time_allowed = static_cast<float>(stop_time_allowed);
  c.num_options = 0;
  return c;
}

}  // namespace vsgrasp::procman
