#include "test_support.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <random>
#include <stdexcept>

#ifndef VSGRASP_BINARY_DIR
#error "VSGRASP_BINARY_DIR must be defined"
#endif
#ifndef VSGRASP_SOURCE_DIR
#error "VSGRASP_SOURCE_DIR must be defined"
#endif

namespace vsgrasp::test {

// How a port is claimed, so that no two test processes of one machine (ctest
// -j, two checkouts, a test and a stray child of an earlier one) share one:
// - Ports kFirstTestPort..kLastTestPort only: above the kernel's ephemeral range
//   (32768..60999 by default, /proc/sys/net/ipv4/ip_local_port_range) and past
//   the pid-derived ranges of the tools the tests run (vsgrasp-trials' jobs,
//   relay and fault campaign, vsgrasp-hostile: 7300..63999).
// - A port is ours while we hold an exclusive flock on
//   /tmp/vsgrasp-test-port-<port>.lock. The descriptor stays open for the life of
//   the process (close-on-exec: children do not inherit it), and the kernel
//   drops the lock when the process ends, however it ends. flock locks of two
//   open() of one file conflict even inside one process, so two claims in one
//   process differ too.
// - A locked port is also probed: a UDP bind to INADDR_ANY:port without
//   SO_REUSEADDR fails while any socket holds the port (an LCM node, which binds
//   with SO_REUSEADDR, or a process that takes no lock), and the port is skipped.
// - The search starts at a random port and walks the range, so that processes
//   started together rarely contend for the same lock.
// The multicast group stays LCM's default: Linux delivers a group's datagrams
// to every socket bound to the port (IP_MULTICAST_ALL), so only the port
// separates two URLs on one host.
namespace {
constexpr int kFirstTestPort = 64000;
constexpr int kLastTestPort = 65535;

bool port_unbound(int port) {
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = ::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

// The lock's descriptor if the port is now ours, else -1.
int try_claim(int port) {
  const std::string path = "/tmp/vsgrasp-test-port-" + std::to_string(port) + ".lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return -1;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0 || !port_unbound(port)) {
    ::close(fd);
    return -1;
  }
  return fd;  // kept open: the claim lasts as long as the process
}
}  // namespace

int claim_test_port(int first, int last) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  static std::mt19937 rng{std::random_device{}() ^ static_cast<unsigned>(getpid())};
  const int n = last - first + 1;
  const int start = std::uniform_int_distribution<int>(0, n - 1)(rng);
  for (int i = 0; i < n; ++i) {
    const int port = first + (start + i) % n;
    if (try_claim(port) >= 0) return port;
  }
  throw std::runtime_error("no free LCM test port in " + std::to_string(first) + ".." + std::to_string(last));
}

int claim_test_port() { return claim_test_port(kFirstTestPort, kLastTestPort); }

std::string private_lcm_url() { return "udpm://239.255.76.67:" + std::to_string(claim_test_port()) + "?ttl=0"; }

std::string binary_path(const std::string& name) { return std::string(VSGRASP_BINARY_DIR) + "/bin/" + name; }
std::string source_path(const std::string& relative) { return std::string(VSGRASP_SOURCE_DIR) + "/" + relative; }

Subprocess::Subprocess(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
  start(argv, extra_env);
}

void Subprocess::start(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
  process::ChildOptions o;
  o.output = process::ChildOptions::Output::Pipe;
  o.env = extra_env;
  std::string why;
  if (!process::ChildProcess::start(argv, o, &why)) throw std::runtime_error(why);
}

}  // namespace vsgrasp::test
