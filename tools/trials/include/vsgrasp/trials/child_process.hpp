#pragma once
// A child process in a process group of its own (setpgid), its stdout and
// stderr appended to a log file. stop() signals the whole group: SIGTERM (or
// the signal given), then SIGKILL after a grace period. The child also gets
// SIGKILL if the thread that started it dies (PR_SET_PDEATHSIG), so a killed
// runner leaves nothing behind; kill_all_children() is for exit paths.
#include <sys/types.h>

#include <string>
#include <vector>

namespace vsgrasp::trials {

class ChildProcess {
 public:
  ChildProcess(std::string name, std::vector<std::string> argv, std::string log_file);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // false (and *why) if it could not be started.
  bool start(std::string* why = nullptr);
  // Reaps the child if it has exited.
  bool running();
  // "exited with 1", "killed by signal 11", "running".
  std::string status_text();
  void stop(double grace_s = 3.0, int first_signal = 15 /* SIGTERM */);

  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  const std::string& log_file() const { return log_file_; }
  const std::vector<std::string>& argv() const { return argv_; }

 private:
  std::string name_;
  std::vector<std::string> argv_;
  std::string log_file_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

// SIGKILL to the group of every child still registered (idempotent).
void kill_all_children();

// The command line as one shell-like string (for the logs).
std::string join_command(const std::vector<std::string>& argv);

}  // namespace vsgrasp::trials
