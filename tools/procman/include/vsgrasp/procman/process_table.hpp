#pragma once
// The deputy's process table: starts commands (no shell, each in its own
// session and process group, output on a pseudo-terminal like libbot2's
// deputy), reaps them, forwards their output, respawns them with back-off,
// stops them with their stop signal then SIGKILL, kills their whole tree,
// and measures their CPU and memory from /proc.
//
// The tree: the command's process group (its pid; safe while the command is
// not reaped, for its pid and so its group number cannot be reused before),
// plus every descendant seen while it ran (recorded once a second and at
// every signal, with its start time: a descendant that escaped into a
// session of its own and was re-parented is still killed). A recorded pid is
// signalled only while it names the same process (pid and start time, through
// a pidfd); one that now names another process is left alone and counted
// (reused_pids).
//
// Single-threaded: call poll() often (it never blocks longer than asked).
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <list>
#include <string>
#include <vector>

#include "vsgrasp/procman/process_identity.hpp"

namespace vsgrasp::procman {

// libbot2's deputy respawn throttle: 10 ms doubling to 1 s.
constexpr int kMinRespawnDelayMs = 10;
constexpr int kMaxRespawnDelayMs = 1000;

struct ManagedCommand {
  // what the sheriff asked for
  int32_t sheriff_id = 0;
  std::string name;  // command id
  std::string exec;
  std::string group;
  bool auto_respawn = false;
  int stop_signal = 2;
  double stop_time_allowed = 7.0;

  // state
  pid_t pid = 0;               // 0 when not running; also its process group
  uint64_t start_time = 0;     // of pid (/proc start time)
  int32_t actual_runid = 0;
  int exit_status = 0;         // raw waitpid() status of the last run
  bool should_be_stopped = false;
  bool remove_requested = false;
  int starts = 0;              // processes started so far
  int respawn_backoff_ms = kMinRespawnDelayMs;
  double last_start_s = -1e9;
  double respawn_at_s = -1;    // >= 0: a respawn is scheduled then
  double first_kill_s = -1;    // >= 0: stop_signal was sent then
  bool sigkill_sent = false;
  int out_fd = -1;             // pty master
  std::vector<ProcessIdentity> descendants_to_kill;  // seen while it ran
  int64_t reused_pids = 0;  // recorded pids that came to name another process: never signalled

  // usage (update_usage())
  float cpu_usage = 0;
  int64_t mem_vsize = 0, mem_rss = 0;
  uint64_t prev_cpu_jiffies = 0;
  bool have_prev_cpu = false;

  bool running() const { return pid > 0; }
};

class ProcessTable {
 public:
  // Output a command wrote (raw chunks), and things the table has to say
  // about a command ("terminated by signal 9", "cannot start: ...").
  using OutputHandler = std::function<void(const ManagedCommand&, const std::string& text)>;
  using NoticeHandler = std::function<void(const ManagedCommand&, const std::string& text)>;
  // A command started or ended (its state changed).
  using ChangeHandler = std::function<void(const ManagedCommand&)>;

  ProcessTable() = default;
  ~ProcessTable();  // SIGKILLs whatever still runs
  ProcessTable(const ProcessTable&) = delete;
  ProcessTable& operator=(const ProcessTable&) = delete;

  void on_output(OutputHandler h) { on_output_ = std::move(h); }
  void on_notice(NoticeHandler h) { on_notice_ = std::move(h); }
  void on_change(ChangeHandler h) { on_change_ = std::move(h); }

  ManagedCommand& add(ManagedCommand spec);
  ManagedCommand* find(int32_t sheriff_id);
  ManagedCommand* find_by_name(const std::string& name);
  std::list<ManagedCommand>& commands() { return commands_; }
  // Removes a command that is not running (false if it runs).
  bool remove(int32_t sheriff_id);

  // Starts the command for run id `runid`. On failure (bad exec string, fork
  // failed) the run counts as ended with exit status 127 << 8, a notice says
  // why, and a respawn is scheduled if auto_respawn. Returns false then.
  bool start(ManagedCommand& cmd, int32_t runid);
  // Asks the command to stop: stop_signal to its process group and every
  // descendant now, SIGKILL once stop_time_allowed has passed (poll() does
  // that). Cancels a scheduled respawn. No-op when not running.
  void stop(ManagedCommand& cmd);
  // Stops everything and refuses to start or respawn from now on.
  void stop_all();
  bool any_running() const;

  // Waits at most timeout_ms for output, then reaps, escalates stops and
  // respawns. `extra_fd` >= 0 is polled as well; returns true if it is
  // readable.
  bool poll(int timeout_ms, int extra_fd = -1);
  // The pty fds to watch (for callers that poll themselves) and the work to
  // do when one is readable or when a timer may be due.
  std::vector<int> fds() const;
  void service(const std::vector<int>& readable_fds);

  // Reads /proc: every command's CPU share since the last call, vsize, rss;
  // and records the descendants of every running command.
  void update_usage();
  // Records the command's current descendants (pid and start time); forgets
  // recorded ones that have gone.
  void record_descendants(ManagedCommand& cmd);

  // Time base (seconds, steady clock); tests may look at it.
  static double now_s();

 private:
  void read_output(ManagedCommand& cmd);
  void reap();
  void timers();
  void signal_tree(ManagedCommand& cmd, int sig);
  void signal_recorded(ManagedCommand& cmd, int sig);
  void ended(ManagedCommand& cmd, int status);
  void close_output(ManagedCommand& cmd);

  std::list<ManagedCommand> commands_;
  bool exiting_ = false;
  uint64_t prev_host_jiffies_ = 0;
  OutputHandler on_output_;
  NoticeHandler on_notice_;
  ChangeHandler on_change_;
};

// "exit 3", "signal 9 (Killed)", "running" for a raw wait status.
std::string describe_wait_status(int status);

}  // namespace vsgrasp::procman
