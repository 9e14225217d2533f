#include "vsgrasp/procman/process_identity.hpp"

#include <dirent.h>
#include <signal.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <map>

#include "vsgrasp/procman/proc_stats.hpp"

namespace vsgrasp::procman {

namespace {

std::map<pid_t, ProcStats> scan() {
  std::map<pid_t, ProcStats> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (!end || *end != '\0' || pid <= 0) continue;
    if (auto s = read_proc_stats(static_cast<pid_t>(pid))) out[static_cast<pid_t>(pid)] = *s;
  }
  closedir(d);
  return out;
}

int open_pidfd(pid_t pid) {
#ifdef SYS_pidfd_open
  return static_cast<int>(syscall(SYS_pidfd_open, pid, 0));
#else
  (void)pid;
  errno = ENOSYS;
  return -1;
#endif
}

bool send_through(int pidfd, pid_t pid, int sig) {
#ifdef SYS_pidfd_send_signal
  if (pidfd >= 0) return syscall(SYS_pidfd_send_signal, pidfd, sig, nullptr, 0) == 0;
#endif
  return ::kill(pid, sig) == 0;
}

}  // namespace

ProcessIdentity identify(pid_t pid) {
  if (pid <= 0) return {};
  const auto s = read_proc_stats(pid);
  if (!s) return {};
  return {pid, s->start_time};
}

bool still_same(const ProcessIdentity& who) {
  if (who.pid <= 0) return false;
  const auto s = read_proc_stats(who.pid);
  return s && s->start_time == who.start_time;
}

SignalResult signal_if_same(const ProcessIdentity& who, int sig) {
  if (who.pid <= 1) return SignalResult::NotSame;  // never init, never "every process"
  // The pidfd first: it holds on to whichever process has the pid now. If that
  // one has the recorded start time, it is the recorded process (a pid is
  // never given to two processes at once, and a process never comes back).
  const int fd = open_pidfd(who.pid);
  if (fd < 0 && errno == ESRCH) return SignalResult::Gone;
  const auto s = read_proc_stats(who.pid);
  SignalResult r;
  if (!s) r = SignalResult::Gone;
  else if (s->start_time != who.start_time) r = SignalResult::NotSame;
  else r = send_through(fd, who.pid, sig) ? SignalResult::Sent : SignalResult::Gone;
  if (fd >= 0) close(fd);
  return r;
}

std::vector<ProcessIdentity> descendants_of(const ProcessIdentity& root) {
  const auto procs = scan();
  std::vector<ProcessIdentity> out;
  const auto r = procs.find(root.pid);
  if (r == procs.end() || r->second.start_time != root.start_time) return out;
  std::vector<pid_t> frontier{root.pid};
  while (!frontier.empty()) {
    const pid_t p = frontier.back();
    frontier.pop_back();
    for (const auto& [pid, s] : procs)
      if (s.ppid == p && pid != root.pid) {
        out.push_back({pid, s.start_time});
        frontier.push_back(pid);
      }
  }
  return out;
}

std::vector<ProcessIdentity> leftovers_of_group(pid_t leader) {
  std::vector<ProcessIdentity> out;
  if (leader <= 1) return out;
  const auto procs = scan();
  if (procs.count(leader)) return out;  // someone else has the pid now
  for (const auto& [pid, s] : procs)
    if (pid != leader && (s.pgid == leader || s.sid == leader)) out.push_back({pid, s.start_time});
  return out;
}

}  // namespace vsgrasp::procman
