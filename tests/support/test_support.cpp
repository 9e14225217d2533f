#include "test_support.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#ifndef VSGRASP_BINARY_DIR
#error "VSGRASP_BINARY_DIR must be defined"
#endif
#ifndef VSGRASP_SOURCE_DIR
#error "VSGRASP_SOURCE_DIR must be defined"
#endif

extern char** environ;

namespace vsgrasp::test {

std::string private_lcm_url() {
  static std::atomic<int> counter{0};
  // Ports 20000..59999 by pid and a per-process counter.
  const int port = 20000 + static_cast<int>((static_cast<long>(getpid()) * 16 + counter++) % 40000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

std::string binary_path(const std::string& name) { return std::string(VSGRASP_BINARY_DIR) + "/bin/" + name; }
std::string source_path(const std::string& relative) { return std::string(VSGRASP_SOURCE_DIR) + "/" + relative; }

Subprocess::Subprocess(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
  start(argv, extra_env);
}

Subprocess::~Subprocess() {
  if (pid_ > 0 && !reaped_) terminate();
  if (fd_ >= 0) close(fd_);
}

void Subprocess::start(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
  int pipefd[2];
  if (pipe(pipefd) != 0) throw std::runtime_error("pipe failed");
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) env.emplace_back(*e);
  for (const auto& e : extra_env) env.push_back(e);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(pipefd[1], STDOUT_FILENO);
    dup2(pipefd[1], STDERR_FILENO);
    close(pipefd[0]);
    close(pipefd[1]);
    setpgid(0, 0);
    std::vector<char*> a, en;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    for (const auto& s : env) en.push_back(const_cast<char*>(s.c_str()));
    en.push_back(nullptr);
    execve(a[0], a.data(), en.data());
    std::fprintf(stderr, "exec %s failed: %s\n", a[0], std::strerror(errno));
    _exit(127);
  }
  close(pipefd[1]);
  fd_ = pipefd[0];
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) | O_NONBLOCK);
  reaped_ = false;
}

bool Subprocess::running() {
  if (pid_ <= 0 || reaped_) return false;
  int st = 0;
  const pid_t r = waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    status_ = st;
    return false;
  }
  return true;
}

bool Subprocess::read_line(std::string& line, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto nl = pending_.find('\n');
    if (nl != std::string::npos) {
      line = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      return true;
    }
    if (fd_ < 0) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd p{fd_, POLLIN, 0};
    // At least one poll, so that a zero time-out still reads what is there.
    if (poll(&p, 1, static_cast<int>(std::max<long>(0, left.count()))) <= 0) {
      if (left.count() <= 0) return false;
      continue;
    }
    char buf[4096];
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n > 0) {
      pending_.append(buf, static_cast<std::size_t>(n));
      all_.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0) {
      if (!pending_.empty()) {
        line = pending_;
        pending_.clear();
        return true;
      }
      return false;
    }
  }
}

bool Subprocess::wait_for_output(const std::string& needle, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string line;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (!read_line(line, left)) return false;
    if (line.find(needle) != std::string::npos) return true;
  }
  return false;
}

int Subprocess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string line;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return -1;
    read_line(line, std::chrono::milliseconds(20));  // keep draining the pipe
  }
  while (read_line(line, std::chrono::milliseconds(0))) {
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

void Subprocess::signal(int sig) {
  if (pid_ > 0 && !reaped_) ::kill(pid_, sig);
}

void Subprocess::terminate() {
  if (pid_ <= 0 || reaped_) return;
  ::kill(pid_, SIGTERM);
  if (wait(std::chrono::milliseconds(3000)) == -1) {
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    wait(std::chrono::milliseconds(3000));
  }
}

}  // namespace vsgrasp::test
