// private_lcm_url(): two claims never share a port, in one process or in
// processes running at the same time, and a claim ends with its process.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_support.hpp"

using namespace vsgrasp::test;

namespace {

int port_of(const std::string& url) {
  // udpm://GROUP:PORT?ttl=0
  const auto colon = url.rfind(':');
  const auto q = url.find('?', colon);
  return std::stoi(url.substr(colon + 1, q - colon - 1));
}

// True if another open file description can take the port's lock now.
bool lock_is_free(int port) {
  const std::string path = "/tmp/vsgrasp-test-port-" + std::to_string(port) + ".lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

// A child that claims `n` URLs, writes their ports to a pipe, and keeps them
// until the parent closes its end of a second pipe.
struct Claimer {
  pid_t pid = -1;
  int ports_fd = -1, hold_fd = -1;
};

Claimer start_claimer(int n) {
  int ports[2], hold[2];
  if (pipe(ports) != 0 || pipe(hold) != 0) throw std::runtime_error("pipe failed");
  Claimer c;
  c.pid = fork();
  if (c.pid < 0) throw std::runtime_error("fork failed");
  if (c.pid == 0) {
    close(ports[0]);
    close(hold[1]);
    for (int i = 0; i < n; ++i) {
      const int p = port_of(private_lcm_url());
      if (write(ports[1], &p, sizeof p) != static_cast<ssize_t>(sizeof p)) _exit(3);
    }
    close(ports[1]);
    char b;
    while (read(hold[0], &b, 1) > 0) {
    }
    _exit(0);
  }
  close(ports[1]);
  close(hold[0]);
  c.ports_fd = ports[0];
  c.hold_fd = hold[1];
  return c;
}

std::vector<int> read_ports(const Claimer& c) {
  std::vector<int> out;
  int p;
  while (read(c.ports_fd, &p, sizeof p) == static_cast<ssize_t>(sizeof p)) out.push_back(p);
  return out;
}

// Lets the claimers go (all at once: a later child holds a copy of an
// earlier one's hold pipe) and returns their exit codes.
std::vector<int> finish(std::vector<Claimer*> cs) {
  for (Claimer* c : cs) {
    close(c->hold_fd);
    close(c->ports_fd);
  }
  std::vector<int> codes;
  for (Claimer* c : cs) {
    int st = 0;
    waitpid(c->pid, &st, 0);
    codes.push_back(WIFEXITED(st) ? WEXITSTATUS(st) : -1);
  }
  return codes;
}

}  // namespace

TEST(PrivateLcmUrl, ClaimsInOneProcessAreDistinctAndHeld) {
  std::set<int> ports;
  for (int i = 0; i < 40; ++i) {
    const std::string url = private_lcm_url();
    EXPECT_EQ(url.rfind("udpm://239.255.76.67:", 0), 0u) << url;
    EXPECT_NE(url.find("?ttl=0"), std::string::npos) << url;
    const int p = port_of(url);
    EXPECT_GE(p, 64000) << url;
    EXPECT_LE(p, 65535) << url;
    EXPECT_TRUE(ports.insert(p).second) << "port " << p << " claimed twice";
    EXPECT_FALSE(lock_is_free(p)) << "port " << p << " claimed but its lock is not held";
  }
}

TEST(PrivateLcmUrl, ProcessesClaimingTogetherNeverShareAPort) {
  // Two children claim at the same moment (from the same random state: forked
  // after this process has claimed, so they contend for the same locks), then
  // this process claims while both still hold theirs.
  const int n = 30;
  (void)private_lcm_url();
  Claimer a = start_claimer(n), b = start_claimer(n);
  const std::vector<int> pa = read_ports(a), pb = read_ports(b);
  ASSERT_EQ(pa.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(pb.size(), static_cast<std::size_t>(n));
  std::set<int> all;
  for (int p : pa) EXPECT_TRUE(all.insert(p).second) << "port " << p << " twice";
  for (int p : pb) EXPECT_TRUE(all.insert(p).second) << "port " << p << " in both children";
  for (int i = 0; i < n; ++i) {
    const int p = port_of(private_lcm_url());
    EXPECT_TRUE(all.insert(p).second) << "port " << p << " is a child's and was claimed again";
  }
  for (int p : pa) EXPECT_FALSE(lock_is_free(p)) << "child's port " << p << " not held";
  EXPECT_EQ(finish({&a, &b}), (std::vector<int>{0, 0}));
  // A claim ends with its process, however short-lived.
  for (int p : pa) EXPECT_TRUE(lock_is_free(p)) << "port " << p << " still locked after its child exited";
}

TEST(PrivateLcmUrl, APortHeldWithoutTheLockIsSkipped) {
  // Three free ports of the range; the first two held by plain sockets (what a
  // process outside the scheme, or a stray LCM node, holds): a claim over the
  // three gets the third, and a fourth claim over them finds none.
  std::vector<int> sockets;
  auto hold = [&](int port) {
    const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    a.sin_port = htons(static_cast<uint16_t>(port));
    if (s >= 0 && ::bind(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) {
      sockets.push_back(s);
      return true;
    }
    if (s >= 0) ::close(s);
    return false;
  };
  int first = -1;
  for (int p = 64000; p + 2 <= 65535 && first < 0; p += 3) {
    if (!lock_is_free(p) || !lock_is_free(p + 1) || !lock_is_free(p + 2)) continue;
    if (!hold(p)) continue;
    if (!hold(p + 1)) {
      for (int s : sockets) ::close(s);
      sockets.clear();
      continue;
    }
    first = p;
  }
  ASSERT_GT(first, 0) << "no three free test ports in a row";
  const int got = claim_test_port(first, first + 2);
  EXPECT_EQ(got, first + 2);
  EXPECT_THROW(claim_test_port(first, first + 2), std::runtime_error);
  for (int s : sockets) ::close(s);
}
