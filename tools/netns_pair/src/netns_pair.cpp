#include "vsgrasp/netns_pair/netns_pair.hpp"

#include <dirent.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>

#include "vsgrasp/process/child_process.hpp"

namespace vsgrasp::netns {

namespace {

bool executable(const std::string& path) { return !path.empty() && access(path.c_str(), X_OK) == 0; }

// Deletes the namespaces `<prefix>-<pid>-*` of processes that no longer run
// (a run that crashed before its destructor).
void sweep_stale(const std::string& prefix) {
  DIR* d = opendir("/run/netns");
  if (!d) return;
  std::vector<std::string> stale;
  const std::string head = prefix + "-";
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.rfind(head, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + head.size(), nullptr, 10);
    if (pid <= 0 || pid == getpid()) continue;
    if (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) stale.push_back(name);
  }
  closedir(d);
  for (const auto& ns : stale) {
    std::string out;
    if (run_ip({"netns", "pids", ns}, &out) == 0) {
      std::istringstream is(out);
      int pid;
      while (is >> pid)
        if (pid > 1) kill(pid, SIGKILL);
    }
    run_ip({"netns", "delete", ns});
  }
}

}  // namespace

std::string find_ip() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (executable(p)) return p;
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::istringstream is(path);
  std::string dir;
  while (std::getline(is, dir, ':'))
    if (executable(dir + "/ip")) return dir + "/ip";
  return "";
}

int run_ip(const std::vector<std::string>& args, std::string* output) {
  const std::string ip = find_ip();
  if (ip.empty()) {
    if (output) *output = "iproute2's `ip` is not installed";
    return 127;
  }
  std::vector<std::string> argv = {ip};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string out;
  const int code = process::run(argv, &out);
  if (output) *output = out;
  return code;
}

std::unique_ptr<NetnsPair> NetnsPair::create(const std::string& prefix, std::string* why) {
  auto fail = [&](const std::string& reason) -> std::unique_ptr<NetnsPair> {
    if (why) *why = reason;
    return nullptr;
  };
  const std::string ip = find_ip();
  if (ip.empty()) return fail("iproute2's `ip` is not installed (apt-get install iproute2)");
  if (geteuid() != 0) return fail("not root: making network namespaces needs root (CAP_SYS_ADMIN and CAP_NET_ADMIN)");
  sweep_stale(prefix);
  static std::atomic<int> counter{0};
  std::unique_ptr<NetnsPair> p(new NetnsPair);
  p->ip_ = ip;
  const std::string base = prefix + "-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
  p->a_ = base + "-a";
  p->b_ = base + "-b";
  std::string out;
  if (run_ip({"netns", "add", p->a_}, &out) != 0) {
    p->destroyed_ = true;
    return fail("cannot make a network namespace (`ip netns add`): " + out);
  }
  if (run_ip({"netns", "add", p->b_}, &out) != 0) {
    const std::string reason = "cannot make a network namespace (`ip netns add`): " + out;
    p->destroy();
    return fail(reason);
  }
  // Both veth ends are made inside the namespaces: the caller's namespace
  // never sees them.
  const std::vector<std::vector<std::string>> steps = {
      {"-n", p->a_, "link", "add", kVethA, "type", "veth", "peer", "name", kVethB, "netns", p->b_},
      {"-n", p->a_, "link", "set", "lo", "up"},
      {"-n", p->b_, "link", "set", "lo", "up"},
      {"-n", p->a_, "addr", "add", std::string(kAddressA) + "/30", "dev", kVethA},
      {"-n", p->b_, "addr", "add", std::string(kAddressB) + "/30", "dev", kVethB},
      {"-n", p->a_, "link", "set", kVethA, "up"},
      {"-n", p->b_, "link", "set", kVethB, "up"},
      {"-n", p->a_, "route", "add", "224.0.0.0/4", "dev", kVethA},
      {"-n", p->b_, "route", "add", "224.0.0.0/4", "dev", kVethB},
  };
  for (const auto& s : steps) {
    if (run_ip(s, &out) != 0) {
      std::string cmd = "ip";
      for (const auto& w : s) cmd += " " + w;
      const std::string reason = "`" + cmd + "` failed: " + out;
      p->destroy();
      return fail(reason);
    }
  }
  return p;
}

NetnsPair::~NetnsPair() { destroy(); }

std::vector<std::string> NetnsPair::exec_prefix(const std::string& ns) const { return {ip_, "netns", "exec", ns}; }

std::vector<int> NetnsPair::pids(const std::string& ns) const {
  std::vector<int> v;
  std::string out;
  if (run_ip({"netns", "pids", ns}, &out) != 0) return v;
  std::istringstream is(out);
  int pid;
  while (is >> pid) v.push_back(pid);
  return v;
}

bool NetnsPair::destroy() {
  if (destroyed_) return true;
  bool ok = true;
  for (const std::string* ns : {&a_, &b_}) {
    // Every process left inside is one this run started there.
    for (int attempt = 0; attempt < 50; ++attempt) {
      const auto left = pids(*ns);
      if (left.empty()) break;
      for (int pid : left)
        if (pid > 1 && pid != getpid()) kill(pid, SIGKILL);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::string out;
    if (run_ip({"netns", "delete", *ns}, &out) != 0 && access(("/run/netns/" + *ns).c_str(), F_OK) == 0) ok = false;
  }
  destroyed_ = ok;
  return ok;
}

}  // namespace vsgrasp::netns
