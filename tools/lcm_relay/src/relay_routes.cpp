#include "vsgrasp/lcm_relay/relay_routes.hpp"

namespace vsgrasp::relay {

std::vector<std::string> default_down_channels() {
  return {"ARM_COMMAND", "HEAD_COMMAND", "BASE_COMMAND", "HAND_COMMAND", "SIM_CONTROL"};
}

std::vector<std::string> default_up_channels() { return {"*"}; }

RelayRoutes::RelayRoutes(const std::vector<std::string>& up, const std::vector<std::string>& down) {
  for (const auto& p : up) up_.emplace_back(p);
  for (const auto& p : down) down_.emplace_back(p);
}

namespace {
bool any(const std::vector<ChannelPattern>& v, const std::string& c) {
  for (const auto& p : v)
    if (p.matches(c)) return true;
  return false;
}
std::string alternatives(const std::vector<ChannelPattern>& v) {
  if (v.empty()) return "";
  std::string out;
  for (const auto& p : v) out += (out.empty() ? "(" : "|(") + p.regex() + ")";
  return out;
}
}  // namespace

bool RelayRoutes::down(const std::string& channel) const { return any(down_, channel); }
bool RelayRoutes::up(const std::string& channel) const { return !down(channel) && any(up_, channel); }

std::optional<Side> RelayRoutes::route(Side from, const std::string& channel) const {
  if (from == Side::Robot && up(channel)) return Side::Computer;
  if (from == Side::Computer && down(channel)) return Side::Robot;
  return std::nullopt;
}

std::string RelayRoutes::subscription(Side side) const {
  return alternatives(side == Side::Robot ? up_ : down_);
}

}  // namespace vsgrasp::relay
