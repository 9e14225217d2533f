#pragma once
// Which process a pid names. A pid is only a number: once its process is
// reaped the kernel may give it to any new process. A process is therefore
// identified by its pid and its start time (/proc/<pid>/stat field 22, clock
// ticks after boot), and signalled only while both still match, through a
// pidfd so that the pid cannot change hands between the check and the signal.
#include <sys/types.h>

#include <cstdint>
#include <vector>

namespace vsgrasp::procman {

struct ProcessIdentity {
  pid_t pid = 0;
  uint64_t start_time = 0;  // /proc/<pid>/stat starttime
  bool operator==(const ProcessIdentity& o) const { return pid == o.pid && start_time == o.start_time; }
};

// The process that `pid` names now (nullopt-like: pid 0 when there is none).
ProcessIdentity identify(pid_t pid);
// True while `who` still runs (or is a zombie not yet reaped) under its pid.
bool still_same(const ProcessIdentity& who);

enum class SignalResult {
  Sent,     // delivered to that very process
  Gone,     // no process has that pid any more
  NotSame,  // the pid now names another process: not signalled
};
SignalResult signal_if_same(const ProcessIdentity& who, int sig);

// Every process whose parent chain reaches `root`, from one /proc scan; empty
// if the pid of `root` no longer names that process.
std::vector<ProcessIdentity> descendants_of(const ProcessIdentity& root);

// Processes left in the process group or session `leader` led, after that
// leader was reaped (pid != leader). A pgid or sid cannot be reused while a
// member holds it, but once the group is empty a new process that gets the
// leader's pid may lead a new group of that number: if a process runs under
// the leader's pid, the group is not ours and nothing is returned.
std::vector<ProcessIdentity> leftovers_of_group(pid_t leader);

}  // namespace vsgrasp::procman
