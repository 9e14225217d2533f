#include "vsgrasp/trials/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <mutex>
#include <set>
#include <thread>

namespace vsgrasp::trials {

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

}  // namespace

void kill_all_children() {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (pid_t p : g_groups) ::kill(-p, SIGKILL);
}

std::string join_command(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    if (a.find_first_of(" \t'\"?*&;$") == std::string::npos && !a.empty()) {
      out += a;
    } else {
      out += '\'';
      for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
      out += '\'';
    }
  }
  return out;
}

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv, std::string log_file)
    : name_(std::move(name)), argv_(std::move(argv)), log_file_(std::move(log_file)) {}

ChildProcess::~ChildProcess() { stop(); }

bool ChildProcess::start(std::string* why) {
  if (argv_.empty()) {
    if (why) *why = name_ + ": empty command";
    return false;
  }
  const int fd = ::open(log_file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (why) *why = "cannot open " + log_file_ + ": " + std::strerror(errno);
    return false;
  }
  const std::string banner = "=== " + join_command(argv_) + "\n";
  if (::write(fd, banner.data(), banner.size()) < 0) { /* the log is best effort */ }
  std::vector<char*> a;
  for (auto& s : argv_) a.push_back(s.data());
  a.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd);
    if (why) *why = std::string("fork failed: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) _exit(127);  // the parent died already
    // Default signal dispositions and an empty mask, whatever the runner set.
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) ::dup2(in, STDIN_FILENO);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(a[0], a.data());
    const std::string msg = std::string("exec ") + a[0] + " failed: " + std::strerror(errno) + "\n";
    if (::write(STDERR_FILENO, msg.data(), msg.size()) < 0) { /* nothing more to do */ }
    _exit(127);
  }
  ::setpgid(pid, pid);  // both sides, so that the group exists before any kill
  ::close(fd);
  pid_ = pid;
  reaped_ = false;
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

std::string ChildProcess::status_text() {
  if (pid_ <= 0) return "not started";
  if (running()) return "running";
  if (WIFEXITED(status_)) return "exited with " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) return "killed by signal " + std::to_string(WTERMSIG(status_));
  return "ended";
}

void ChildProcess::stop(double grace_s, int first_signal) {
  if (pid_ <= 0) return;
  if (running()) {
    ::kill(-pid_, first_signal);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (running() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // The leader may be gone while others of its group are not.
  ::kill(-pid_, SIGKILL);
  if (!reaped_) {
    int st = 0;
    if (::waitpid(pid_, &st, 0) == pid_) status_ = st;
    reaped_ = true;
  }
  unregister_group(pid_);
}

}  // namespace vsgrasp::trials
