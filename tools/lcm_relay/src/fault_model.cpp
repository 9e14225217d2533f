#include "vsgrasp/lcm_relay/fault_model.hpp"

#include <algorithm>

namespace vsgrasp::relay {

uint64_t fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

FaultModel::FaultModel(std::vector<FaultRule> rules, uint64_t seed) : rules_(std::move(rules)), seed_(seed) {}

const FaultRule* FaultModel::rule_for(const std::string& channel) const {
  for (const auto& r : rules_)
    if (r.pattern.matches(channel)) return &r;
  return nullptr;
}

FaultModel::ChannelState& FaultModel::state(const std::string& channel) {
  auto it = channels_.find(channel);
  if (it != channels_.end()) return it->second;
  ChannelState s;
  s.rule = rule_for(channel);
  std::seed_seq seq{static_cast<uint32_t>(seed_), static_cast<uint32_t>(seed_ >> 32),
                    static_cast<uint32_t>(fnv1a(channel)), static_cast<uint32_t>(fnv1a(channel) >> 32)};
  s.rng.seed(seq);
  return channels_.emplace(channel, std::move(s)).first->second;
}

FaultDecision FaultModel::decide(const std::string& channel) {
  ChannelState& s = state(channel);
  FaultDecision d;
  if (!s.rule) {
    d.delays_s.push_back(0.0);
    return d;
  }
  const FaultParams& p = s.rule->params;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Always the same five draws, in the same order.
  const double u_drop = u(s.rng), u_jitter = u(s.rng), u_reorder = u(s.rng), u_dup = u(s.rng), u_dup_jitter = u(s.rng);
  auto latency = [&](double uj) { return std::max(0.0, p.delay + p.jitter * (2.0 * uj - 1.0)); };
  if (u_drop < p.drop) {
    d.dropped = true;
    return d;
  }
  double first = latency(u_jitter);
  if (u_reorder < p.reorder) {
    first += p.gap;
    d.reordered = true;
  }
  d.delays_s.push_back(first);
  if (u_dup < p.duplicate) {
    d.duplicated = true;
    d.delays_s.push_back(latency(u_dup_jitter));
  }
  return d;
}

}  // namespace vsgrasp::relay
