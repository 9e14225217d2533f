#pragma once
// A child process started by fork and exec, in a process group of its own
// (setpgid), so that stop() reaches whatever it started in its group too. Its
// standard output (and standard error, unless kept) goes to a log file, to a
// pipe read line by line, or stays ours. stop() sends SIGTERM (or the signal
// given) to the group, then SIGKILL after a grace period, and reaps it.
// Every started child is registered until it is reaped, so that an exit path
// can kill_all_children(). The trials, the fault campaign, the hostile
// battery, the load bench, the network namespaces and the tests start their
// children with it; procman has its own spawner (a pty and a session each).
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace vsgrasp::process {

struct ChildOptions {
  enum class Output {
    Inherit,  // our own stdout / stderr
    Pipe,     // read with read_line(), wait_for_output(), output()
    File,     // log_file
  };
  Output output = Output::Inherit;
  // Pipe or File: standard error goes there too (else it stays ours).
  bool merge_stderr = true;
  std::string log_file;
  bool append = true;          // File: append to it (else truncate it)
  bool log_command = false;    // File: first a line "=== <the command line>"
  bool stdin_null = false;     // standard input from /dev/null (else ours)
  // SIGKILL for the child if the thread that started it dies
  // (PR_SET_PDEATHSIG), so that a killed parent leaves nothing behind.
  bool die_with_parent = false;
  // NAME=value entries set in the child's environment (replacing ours).
  std::vector<std::string> env;

  // A tool's background process: output appended to log_file after a line
  // with the command, standard input from /dev/null, killed with its parent.
  static ChildOptions logged_to(std::string log_file) {
    ChildOptions o;
    o.output = Output::File;
    o.log_file = std::move(log_file);
    o.log_command = true;
    o.stdin_null = true;
    o.die_with_parent = true;
    return o;
  }
};

class ChildProcess {
 public:
  ChildProcess() = default;
  // argv[0] is a path, or a name looked up in $PATH. name is for messages
  // (the file name of argv[0] if empty).
  ChildProcess(std::vector<std::string> argv, ChildOptions options = {}, std::string name = "");
  ~ChildProcess();  // stop()
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // false (and *why) if it could not be started; an exec that fails is exit
  // code 127 with the reason on the child's stderr. Starts again after an
  // earlier child of this object was stopped or has ended.
  bool start(std::string* why = nullptr);
  // The same with another command (and options).
  bool start(std::vector<std::string> argv, ChildOptions options, std::string* why = nullptr);

  // Reaps the child if it has exited.
  bool running();
  // The exit code, 128 + the signal that killed it, -1 while it runs or before a start.
  int exit_code();
  // Waits for the end, reading the pipe meanwhile: exit_code(), or -1 at the time-out.
  int wait(std::chrono::milliseconds timeout);
  // "exited with 1", "killed by signal 11", "running", "not started".
  std::string status_text();
  // A signal to the child alone.
  void signal(int sig);
  // first_signal to the group, SIGKILL to it after grace_s, then reaped.
  void stop(double grace_s = 3.0, int first_signal = 15 /* SIGTERM */);

  // Output::Pipe: one line (without its newline; the last one may lack it),
  // false at the end of the output or at the time-out.
  bool read_line(std::string& line, std::chrono::milliseconds timeout);
  // Reads lines until one contains needle (that line in *line); false if none does in time.
  bool wait_for_output(const std::string& needle, std::chrono::milliseconds timeout, std::string* line = nullptr);
  // Everything read from the pipe so far.
  const std::string& output() const { return all_; }

  pid_t pid() const { return pid_; }
  const std::string& name() const { return name_; }
  const std::vector<std::string>& argv() const { return argv_; }
  const std::string& log_file() const { return options_.log_file; }

 private:
  void close_pipe();
  // Waits up to wait_ms for the pipe, then reads what is there into pending_
  // and all_ (closing it at its end): false if nothing came.
  bool read_pipe(int wait_ms);

  std::vector<std::string> argv_;
  ChildOptions options_;
  std::string name_;
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  int fd_ = -1;
  std::string pending_, all_;
};

// SIGKILL to the group of every child still registered (idempotent).
void kill_all_children();

// Runs argv to its end, standard output and error together into *output
// (trailing white space trimmed): the exit code, 128 + signal, 127 if it
// could not be started.
int run(const std::vector<std::string>& argv, std::string* output);
// The same with the output appended to a log file.
int run_logged(const std::vector<std::string>& argv, const std::string& log_file);

}  // namespace vsgrasp::process
