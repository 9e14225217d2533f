#pragma once
// Two "hosts" on one machine: two network namespaces joined by a veth pair,
// each end with an address of a private /30 and a multicast route
// (224.0.0.0/4) on the veth, loopback up. Made with iproute2's `ip`; nothing
// is added to or changed in the namespace the caller runs in, so all traffic
// between the two stays on the veth.
//
// LCM multicast crosses the veth only with ttl >= 1 in the URL (the project's
// default ttl=0 keeps every datagram on its own host, i.e. its own namespace).
//
// The namespaces are named <prefix>-<pid>-<n>-a / -b and deleted (with every
// process still inside them) by the destructor; create() first deletes the
// namespaces of an earlier run of the same prefix whose process is gone.
#include <memory>
#include <string>
#include <vector>

namespace vsgrasp::netns {

// Path of iproute2's `ip` ("" if none is found).
std::string find_ip();

// Runs `ip ARGS...`; returns its exit code (127 if it cannot run) and its
// merged stdout/stderr in *output.
int run_ip(const std::vector<std::string>& args, std::string* output = nullptr);

class NetnsPair {
 public:
  // The pair, or null with the reason in *why (no `ip`, not permitted, ...).
  static std::unique_ptr<NetnsPair> create(const std::string& prefix, std::string* why);
  ~NetnsPair();
  NetnsPair(const NetnsPair&) = delete;
  NetnsPair& operator=(const NetnsPair&) = delete;

  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }
  // Addresses of the veth ends in a() and b().
  static constexpr const char* kAddressA = "10.213.76.1";
  static constexpr const char* kAddressB = "10.213.76.2";
  static constexpr const char* kVethA = "veth-a";
  static constexpr const char* kVethB = "veth-b";

  // argv prefix that runs a program inside namespace `ns`.
  std::vector<std::string> exec_prefix(const std::string& ns) const;

  // Pids of the processes inside namespace `ns`.
  std::vector<int> pids(const std::string& ns) const;

  // SIGKILLs what is left inside both and deletes them (also done by the
  // destructor); true if both are gone.
  bool destroy();

 private:
  NetnsPair() = default;
  std::string ip_, a_, b_;
  bool destroyed_ = false;
};

}  // namespace vsgrasp::netns
