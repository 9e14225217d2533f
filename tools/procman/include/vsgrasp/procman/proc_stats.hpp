#pragma once
// What Linux's /proc says about the host and about a process.
#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <vector>

namespace vsgrasp::procman {

struct HostStats {
  uint64_t busy_jiffies = 0;   // user + nice + system
  uint64_t total_jiffies = 0;  // busy + idle
  int64_t mem_total = 0, mem_free = 0, swap_total = 0, swap_free = 0;  // bytes
};

struct ProcStats {
  uint64_t cpu_jiffies = 0;  // utime + stime
  int64_t vsize = 0;         // bytes
  int64_t rss = 0;           // bytes
  pid_t ppid = 0;
  pid_t pgid = 0;
  pid_t sid = 0;             // session
  uint64_t start_time = 0;   // clock ticks after boot (with the pid: which process)
};

std::optional<HostStats> read_host_stats();
std::optional<ProcStats> read_proc_stats(pid_t pid);

// CPU share of `now - before` over the host's elapsed jiffies, in [0, 1].
float cpu_share(uint64_t used_jiffies, uint64_t elapsed_jiffies);
// (Process trees and signalling a process safely: process_identity.hpp.)

}  // namespace vsgrasp::procman
