#pragma once
// Helpers shared by the tests: private LCM URLs and child processes.
#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace vsgrasp::test {

// A multicast URL (ttl=0: the traffic never leaves the host) on a port that no
// other process of this machine has claimed and no socket holds, claimed for
// the life of this process, so that tests can run in parallel (ctest -j). The
// scheme is described in test_support.cpp.
std::string private_lcm_url();
// The port alone: claimed the same way, as long as this process lives.
int claim_test_port();
// The same within ports first..last (the scheme's own test).
int claim_test_port(int first, int last);

// Path of a built binary (build/bin/NAME) and of the source tree.
std::string binary_path(const std::string& name);
std::string source_path(const std::string& relative);

// A child process with its stdout (and stderr, merged) on a pipe.
class Subprocess {
 public:
  Subprocess() = default;
  explicit Subprocess(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env = {});
  ~Subprocess();
  Subprocess(const Subprocess&) = delete;
  Subprocess& operator=(const Subprocess&) = delete;

  void start(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env = {});
  pid_t pid() const { return pid_; }
  bool running();
  // Reads one line of output; false on EOF or time-out.
  bool read_line(std::string& line, std::chrono::milliseconds timeout);
  // Reads lines until one contains `needle`; false if it never comes.
  bool wait_for_output(const std::string& needle, std::chrono::milliseconds timeout);
  // Everything read so far.
  const std::string& output() const { return all_; }
  // Waits for exit; returns the exit code, 128 + signal, or -1 on time-out.
  int wait(std::chrono::milliseconds timeout);
  void signal(int sig);
  // SIGTERM, then SIGKILL after a grace period.
  void terminate();

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  std::string pending_;
  std::string all_;
};

}  // namespace vsgrasp::test
