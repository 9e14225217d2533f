#include "vsgrasp/trials/fault_link.hpp"

#include "vsgrasp/lcm_relay/fault_spec.hpp"

namespace vsgrasp::trials {

std::string robot_lcm_url(int job, long pid) {
  const long port = 40000 + (pid % 1500) * 16 + job;
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

std::vector<std::string> relay_argv(const std::string& relay_binary, const std::string& robot_url,
                                    const std::string& computer_url, const FaultLink& link) {
  std::vector<std::string> argv = {relay_binary, "--robot-url", robot_url, "--computer-url", computer_url};
  for (const auto& f : link.faults) {
    argv.push_back("--fault");
    argv.push_back(f);
  }
  argv.push_back("--seed");
  argv.push_back(std::to_string(link.seed));
  argv.push_back("--stats-interval");
  argv.push_back("10");
  if (!link.stats_json.empty()) {
    argv.push_back("--stats-json");
    argv.push_back(link.stats_json);
  }
  return argv;
}

std::string check_fault_specs(const std::vector<std::string>& specs) {
  for (const auto& s : specs) {
    try {
      relay::parse_fault_spec(s);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
  }
  return "";
}

}  // namespace vsgrasp::trials
