// One end of the two-process LCM test: `pub` sends N numbered joint_state_t
// messages at a fixed rate, `sub` receives them and reports what was lost.
#include <chrono>
#include <cstdio>
#include <set>
#include <thread>

#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"

using namespace vsgrasp;

int main(int argc, char** argv) {
  CLI::App app("vsgrasp LCM loopback peer (test helper)");
  CommonOptions common;
  add_common_options(app, common);
  std::string role = "sub", channel = "LCM_PEER_TEST";
  int count = 1000;
  double rate = 5000, timeout = 20;
  app.add_option("role", role, "pub or sub")->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--channel", channel);
  app.add_option("--count", count);
  app.add_option("--rate", rate, "messages per second (pub)");
  app.add_option("--timeout", timeout, "seconds to wait for all messages (sub)");
  if (int rc = parse_command_line(app, argc, argv, common, "lcm-peer-" + role); rc >= 0) return rc;

  LcmNode node(common.lcm_url);
  if (role == "pub") {
    joint_state_t m;
    m.num_joints = 5;
    m.name = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"};
    m.position.assign(5, 0.0);
    m.velocity.assign(5, 0.0);
    m.effort.assign(5, 0.0);
    const auto period = std::chrono::duration<double>(1.0 / rate);
    auto next = std::chrono::steady_clock::now();
    const auto t0 = next;
    for (int i = 0; i < count && !shutdown_requested(); ++i) {
      m.utime = i;
      m.position[0] = i * 0.001;
      node.publish(channel, m);
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("sent %d in %.3f s\n", count, s);
    return 0;
  }

  std::set<int64_t> seen;
  int out_of_order = 0, duplicates = 0;
  int64_t last = -1;
  node.subscribe<joint_state_t>(channel, [&](const joint_state_t& m, const MessageInfo&) {
    if (!seen.insert(m.utime).second) ++duplicates;
    if (m.utime < last) ++out_of_order;
    last = m.utime;
    if (static_cast<int>(seen.size()) >= count) node.stop();
  });
  std::printf("ready\n");
  std::fflush(stdout);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  node.spin(0.05, [&] {
    if (std::chrono::steady_clock::now() > deadline) node.stop();
  });
  const int lost = count - static_cast<int>(seen.size());
  std::printf("received %zu lost %d out_of_order %d duplicates %d rejected %llu\n", seen.size(), lost,
              out_of_order, duplicates, static_cast<unsigned long long>(node.total_rejected()));
  return lost == 0 && duplicates == 0 ? 0 : 1;
}
