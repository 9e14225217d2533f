#include "vsgrasp/process/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <set>
#include <thread>

#include "vsgrasp/process/shell_quote.hpp"

extern char** environ;

namespace vsgrasp::process {

namespace {

std::mutex g_mutex;
std::set<pid_t> g_groups;

void register_group(pid_t p) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_groups.insert(p);
}
void unregister_group(pid_t p) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_groups.erase(p);
}

using steady = std::chrono::steady_clock;

// now + timeout, without overflowing for "for ever" time-outs.
steady::time_point deadline_after(std::chrono::milliseconds timeout) {
  const auto now = steady::now();
  if (timeout >= std::chrono::duration_cast<std::chrono::milliseconds>(steady::time_point::max() - now))
    return steady::time_point::max();
  return now + timeout;
}

std::chrono::milliseconds left_until(steady::time_point deadline) {
  if (deadline == steady::time_point::max()) return std::chrono::milliseconds(1000);
  return std::chrono::duration_cast<std::chrono::milliseconds>(deadline - steady::now());
}

// Our environment with the NAME=value entries of `set` in place of ours.
std::vector<std::string> environment_with(const std::vector<std::string>& set) {
  std::vector<std::string> env;
  auto name_of = [](const std::string& e) { return e.substr(0, e.find('=')); };
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e), name = name_of(entry);
    bool replaced = false;
    for (const auto& s : set) replaced = replaced || name_of(s) == name;
    if (!replaced) env.push_back(entry);
  }
  for (const auto& s : set) env.push_back(s);
  return env;
}

std::string file_name(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

void kill_all_children() {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (pid_t p : g_groups) ::kill(-p, SIGKILL);
}

ChildProcess::ChildProcess(std::vector<std::string> argv, ChildOptions options, std::string name)
    : argv_(std::move(argv)), options_(std::move(options)), name_(std::move(name)) {
  if (name_.empty() && !argv_.empty()) name_ = file_name(argv_[0]);
}

ChildProcess::~ChildProcess() {
  stop();
  close_pipe();
}

void ChildProcess::close_pipe() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool ChildProcess::start(std::vector<std::string> argv, ChildOptions options, std::string* why) {
  if (pid_ > 0 && running()) {
    if (why) *why = name_ + ": already running";
    return false;
  }
  argv_ = std::move(argv);
  options_ = std::move(options);
  name_ = argv_.empty() ? "" : file_name(argv_[0]);
  return start(why);
}

bool ChildProcess::start(std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (argv_.empty()) return fail(name_ + ": empty command");
  if (pid_ > 0) {
    if (running()) return fail(name_ + ": already running");
    stop();  // the earlier child's group
  }
  close_pipe();
  pending_.clear();
  all_.clear();
  pid_ = -1;
  reaped_ = false;
  status_ = 0;

  // Everything the child needs is made before the fork: after it, only calls
  // that are safe in the child of a threaded process.
  std::vector<char*> a;
  for (auto& s : argv_) a.push_back(s.data());
  a.push_back(nullptr);
  std::vector<std::string> env_s;
  std::vector<char*> env;
  if (!options_.env.empty()) {
    env_s = environment_with(options_.env);
    for (auto& s : env_s) env.push_back(s.data());
    env.push_back(nullptr);
  }
  const std::string exec_failed = "exec " + argv_[0] + " failed: ";

  int out_fd = -1, read_fd = -1;
  if (options_.output == ChildOptions::Output::File) {
    const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (options_.append ? O_APPEND : O_TRUNC);
    out_fd = ::open(options_.log_file.c_str(), flags, 0644);
    if (out_fd < 0) return fail("cannot open " + options_.log_file + ": " + std::strerror(errno));
    if (options_.log_command) {
      const std::string banner = "=== " + join_command(argv_) + "\n";
      if (::write(out_fd, banner.data(), banner.size()) < 0) { /* the log is best effort */ }
    }
  } else if (options_.output == ChildOptions::Output::Pipe) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return fail(std::string("pipe failed: ") + std::strerror(errno));
    read_fd = fds[0];
    out_fd = fds[1];
  }
  const bool merge = options_.merge_stderr, stdin_null = options_.stdin_null, pdeath = options_.die_with_parent;
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const std::string reason = std::string("fork failed: ") + std::strerror(errno);
    if (out_fd >= 0) ::close(out_fd);
    if (read_fd >= 0) ::close(read_fd);
    return fail(reason);
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    if (pdeath) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) _exit(127);  // the parent died already
    }
    // Default signal dispositions and an empty mask, whatever the parent set.
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    if (stdin_null) {
      const int in = ::open("/dev/null", O_RDONLY);
      if (in >= 0) ::dup2(in, STDIN_FILENO);
    }
    if (out_fd >= 0) {
      ::dup2(out_fd, STDOUT_FILENO);
      if (merge) ::dup2(out_fd, STDERR_FILENO);
    }
    if (env.empty()) ::execvp(a[0], a.data());
    else ::execvpe(a[0], a.data(), env.data());
    const char* err = std::strerror(errno);
    if (::write(STDERR_FILENO, exec_failed.data(), exec_failed.size()) < 0 ||
        ::write(STDERR_FILENO, err, std::strlen(err)) < 0 || ::write(STDERR_FILENO, "\n", 1) < 0) {
      // nothing more to do
    }
    _exit(127);
  }
  ::setpgid(pid, pid);  // both sides, so that the group exists before any kill
  if (out_fd >= 0) ::close(out_fd);
  if (read_fd >= 0) {
    fd_ = read_fd;
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
  }
  pid_ = pid;
  register_group(pid);
  return true;
}

bool ChildProcess::running() {
  if (pid_ <= 0 || reaped_) return false;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_ || (r < 0 && errno == ECHILD)) {
    reaped_ = true;
    status_ = st;
    return false;
  }
  return true;
}

int ChildProcess::exit_code() {
  if (pid_ <= 0 || running()) return -1;
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

bool ChildProcess::read_pipe(int wait_ms) {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, wait_ms) <= 0) return false;
  char buf[4096];
  const ssize_t n = ::read(fd_, buf, sizeof buf);
  if (n > 0) {
    pending_.append(buf, static_cast<std::size_t>(n));
    all_.append(buf, static_cast<std::size_t>(n));
    return true;
  }
  if (n == 0) {
    close_pipe();
    return true;
  }
  return false;  // EAGAIN or EINTR: nothing this time
}

int ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = deadline_after(timeout);
  while (running()) {
    if (steady::now() >= deadline) return -1;
    // Keep the pipe drained, so that a child writing to it is not blocked.
    if (fd_ >= 0) read_pipe(20);
    else std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // What the child wrote before it ended (a grandchild holding the pipe does not block this).
  while (read_pipe(0)) {
  }
  return exit_code();
}

std::string ChildProcess::status_text() {
  if (pid_ <= 0) return "not started";
  if (running()) return "running";
  if (WIFEXITED(status_)) return "exited with " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) return "killed by signal " + std::to_string(WTERMSIG(status_));
  return "ended";
}

void ChildProcess::signal(int sig) {
  if (pid_ > 0 && !reaped_) ::kill(pid_, sig);
}

void ChildProcess::stop(double grace_s, int first_signal) {
  if (pid_ <= 0) return;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (!g_groups.count(pid_)) return;  // stopped already
  }
  if (running()) {
    ::kill(-pid_, first_signal);
    const auto deadline = steady::now() + std::chrono::duration_cast<steady::duration>(std::chrono::duration<double>(grace_s));
    while (running() && steady::now() < deadline) {
      if (fd_ >= 0) wait(std::chrono::milliseconds(20));
      else std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // The leader may be gone while others of its group are not.
  ::kill(-pid_, SIGKILL);
  if (!reaped_) {
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
    status_ = st;
    reaped_ = true;
  }
  unregister_group(pid_);
}

bool ChildProcess::read_line(std::string& line, std::chrono::milliseconds timeout) {
  const auto deadline = deadline_after(timeout);
  for (;;) {
    const auto nl = pending_.find('\n');
    if (nl != std::string::npos) {
      line = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      return true;
    }
    if (fd_ < 0) {
      if (pending_.empty()) return false;
      line = pending_;  // the last line, without its newline
      pending_.clear();
      return true;
    }
    const auto left = left_until(deadline);
    // At least one poll, so that a zero time-out still reads what is there.
    if (!read_pipe(static_cast<int>(std::max<long long>(0, left.count()))) && left.count() <= 0) return false;
  }
}

bool ChildProcess::wait_for_output(const std::string& needle, std::chrono::milliseconds timeout, std::string* line) {
  const auto deadline = deadline_after(timeout);
  std::string l;
  while (steady::now() < deadline) {
    if (!read_line(l, left_until(deadline))) return false;
    if (l.find(needle) != std::string::npos) {
      if (line) *line = l;
      return true;
    }
  }
  return false;
}

int run(const std::vector<std::string>& argv, std::string* output) {
  ChildOptions o;
  o.output = ChildOptions::Output::Pipe;
  o.stdin_null = true;
  ChildProcess child(argv, o);
  std::string why;
  if (!child.start(&why)) {
    if (output) *output = why;
    return 127;
  }
  const int code = child.wait(std::chrono::milliseconds::max());
  if (output) {
    std::string out = child.output();
    while (!out.empty() && std::isspace(static_cast<unsigned char>(out.back()))) out.pop_back();
    *output = out;
  }
  return code;
}

int run_logged(const std::vector<std::string>& argv, const std::string& log_file) {
  ChildOptions o;
  o.output = ChildOptions::Output::File;
  o.log_file = log_file;
  o.append = false;
  o.stdin_null = true;
  ChildProcess child(argv, o);
  if (!child.start()) return 127;
  return child.wait(std::chrono::milliseconds::max());
}

}  // namespace vsgrasp::process
