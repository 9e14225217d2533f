#include "vsgrasp/procman/proc_stats.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace vsgrasp::procman {

std::optional<HostStats> read_host_stats() {
  HostStats h;
  std::ifstream stat("/proc/stat");
  if (!stat) return std::nullopt;
  std::string cpu;
  uint64_t user = 0, nice = 0, system = 0, idle = 0;
  stat >> cpu >> user >> nice >> system >> idle;
  if (cpu != "cpu") return std::nullopt;
  h.busy_jiffies = user + nice + system;
  h.total_jiffies = h.busy_jiffies + idle;
  std::ifstream mem("/proc/meminfo");
  std::string line;
  while (std::getline(mem, line)) {
    std::istringstream ls(line);
    std::string key;
    int64_t kb = 0;
    ls >> key >> kb;
    if (key == "MemTotal:") h.mem_total = kb * 1024;
    else if (key == "MemFree:") h.mem_free = kb * 1024;
    else if (key == "SwapTotal:") h.swap_total = kb * 1024;
    else if (key == "SwapFree:") h.swap_free = kb * 1024;
  }
  return h;
}

std::optional<ProcStats> read_proc_stats(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  if (!in) return std::nullopt;
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The command name (field 2) is in parentheses and may contain anything.
  const std::size_t close = all.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(all.substr(close + 1));
  std::string f[40];
  int count = 0;
  while (count < 40 && rest >> f[count]) ++count;
  // rest starts at field 3 (state): index k here is field k + 3.
  if (count < 22) return std::nullopt;
  ProcStats p;
  p.ppid = static_cast<pid_t>(std::atol(f[1].c_str()));
  p.pgid = static_cast<pid_t>(std::atol(f[2].c_str()));
  p.sid = static_cast<pid_t>(std::atol(f[3].c_str()));
  p.start_time = std::strtoull(f[19].c_str(), nullptr, 10);
  p.cpu_jiffies = std::strtoull(f[11].c_str(), nullptr, 10) + std::strtoull(f[12].c_str(), nullptr, 10);
  p.vsize = std::strtoll(f[20].c_str(), nullptr, 10);
  p.rss = std::strtoll(f[21].c_str(), nullptr, 10) * static_cast<int64_t>(sysconf(_SC_PAGESIZE));
  return p;
}

float cpu_share(uint64_t used, uint64_t elapsed) {
  if (elapsed == 0 || used > elapsed) return 0.0f;
  return static_cast<float>(static_cast<double>(used) / static_cast<double>(elapsed));
}

}  // namespace vsgrasp::procman
