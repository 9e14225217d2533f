#pragma once
// What happens to each message of a channel: the first rule whose pattern
// matches the channel applies (no rule: passed on at once). The decisions come
// from one generator per channel, seeded from the seed and the channel's name,
// and every message draws the same five numbers whatever happens to it: the
// k-th message of a channel gets the same fate for the same seed, whatever the
// traffic on the other channels.
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "vsgrasp/lcm_relay/fault_spec.hpp"

namespace vsgrasp::relay {

struct FaultDecision {
  bool dropped = false;
  bool duplicated = false;
  bool reordered = false;
  std::vector<double> delays_s;  // one per copy to send (empty when dropped)
};

class FaultModel {
 public:
  FaultModel() = default;
  FaultModel(std::vector<FaultRule> rules, uint64_t seed);

  // The rule for a channel (nullptr: none).
  const FaultRule* rule_for(const std::string& channel) const;
  FaultDecision decide(const std::string& channel);
  const std::vector<FaultRule>& rules() const { return rules_; }
  uint64_t seed() const { return seed_; }

 private:
  struct ChannelState {
    const FaultRule* rule = nullptr;
    std::mt19937_64 rng;
  };
  ChannelState& state(const std::string& channel);

  std::vector<FaultRule> rules_;
  uint64_t seed_ = 0;
  std::map<std::string, ChannelState> channels_;
};

// FNV-1a of a string (the per-channel part of the seed).
uint64_t fnv1a(const std::string& s);

}  // namespace vsgrasp::relay
