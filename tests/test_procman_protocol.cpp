// libbot2 bot_procman messages: fingerprints, round trips, and a sheriff and a
// deputy in separate processes over a private LCM URL.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <thread>

#include "bot_procman/command2_t.hpp"
#include "bot_procman/deputy_cmd2_t.hpp"
#include "bot_procman/discovery_t.hpp"
#include "bot_procman/info2_t.hpp"
#include "bot_procman/orders2_t.hpp"
#include "bot_procman/printf_t.hpp"
#include "bot_procman/sheriff_cmd2_t.hpp"
#include "support/test_support.hpp"
#include "vsgrasp/lcm/handle_until.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/procman/protocol.hpp"
#include "vsgrasp/procman/sheriff.hpp"

using namespace vsgrasp;
using namespace vsgrasp::procman;
using namespace vsgrasp::test;
using namespace std::chrono_literals;

namespace {
template <class T>
T round_trip(const T& in) {
  std::vector<uint8_t> buf(static_cast<std::size_t>(in.getEncodedSize()));
  EXPECT_EQ(in.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  T out;
  EXPECT_EQ(out.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return out;
}

bot_procman::command2_t a_command() {
  bot_procman::command2_t c;
  c.exec_str = "vsgrasp-sim --lockstep";
  c.command_name = "sim";
  c.group = "robot/sim";
  c.auto_respawn = 1;
  c.stop_signal = 15;
  c.stop_time_allowed = 5;
  c.num_options = 1;
  c.option_names = {"k"};
  c.option_values = {"v"};
  return c;
}
}  // namespace

// The fingerprints (getHash(), what goes on the wire) of the code lcm-gen
// 1.3.1 generates from libbot2's own .lcm files (bot2-procman/lcmtypes at
// libbot2 23613a8): equal fingerprints mean the same names, types and order,
// i.e. libbot2 sheriffs and deputies decode ours and we decode theirs.
TEST(ProcmanProtocol, FingerprintsMatchLibbot2) {
  EXPECT_EQ(bot_procman::command2_t::getHash(), static_cast<int64_t>(0xf905d4ffa029810dULL));
  EXPECT_EQ(bot_procman::sheriff_cmd2_t::getHash(), static_cast<int64_t>(0x809fa6b3fc1ff2adULL));
  EXPECT_EQ(bot_procman::deputy_cmd2_t::getHash(), static_cast<int64_t>(0x0f17aadccbe2f96eULL));
  EXPECT_EQ(bot_procman::orders2_t::getHash(), static_cast<int64_t>(0xef1277a9fdb17943ULL));
  EXPECT_EQ(bot_procman::info2_t::getHash(), static_cast<int64_t>(0xd0cf2ed34edd8314ULL));
  EXPECT_EQ(bot_procman::printf_t::getHash(), static_cast<int64_t>(0x0abac44d8e3a7badULL));
  EXPECT_EQ(bot_procman::discovery_t::getHash(), static_cast<int64_t>(0x1116e1fff6333a71ULL));
}

TEST(ProcmanProtocol, EveryTypeRoundTrips) {
  const auto c = round_trip(a_command());
  EXPECT_EQ(c.exec_str, "vsgrasp-sim --lockstep");
  EXPECT_EQ(c.command_name, "sim");
  EXPECT_EQ(c.group, "robot/sim");
  EXPECT_EQ(c.auto_respawn, 1);
  EXPECT_EQ(c.stop_signal, 15);
  EXPECT_FLOAT_EQ(c.stop_time_allowed, 5);
  EXPECT_EQ(c.option_values, std::vector<std::string>{"v"});

  bot_procman::sheriff_cmd2_t s;
  s.cmd = a_command();
  s.desired_runid = 7;
  s.force_quit = 1;
  s.sheriff_id = 123456;
  const auto s2 = round_trip(s);
  EXPECT_EQ(s2.desired_runid, 7);
  EXPECT_EQ(s2.force_quit, 1);
  EXPECT_EQ(s2.sheriff_id, 123456);
  EXPECT_EQ(s2.cmd.command_name, "sim");

  bot_procman::orders2_t o;
  o.utime = 42;
  o.host = "robot";
  o.sheriff_name = "me";
  o.cmds = {s, s};
  o.ncmds = 2;
  o.num_options = 0;
  const auto o2 = round_trip(o);
  EXPECT_EQ(o2.ncmds, 2);
  EXPECT_EQ(o2.host, "robot");
  EXPECT_EQ(o2.sheriff_name, "me");
  EXPECT_EQ(o2.cmds[1].sheriff_id, 123456);

  bot_procman::deputy_cmd2_t d;
  d.cmd = a_command();
  d.pid = 99;
  d.actual_runid = 7;
  d.exit_code = 3 << 8;
  d.cpu_usage = 0.25f;
  d.mem_vsize_bytes = 1ll << 33;
  d.mem_rss_bytes = 1ll << 20;
  d.sheriff_id = 5;
  bot_procman::info2_t i;
  i.utime = 43;
  i.host = "robot";
  i.cpu_load = 0.5f;
  i.phys_mem_total_bytes = 8ll << 30;
  i.phys_mem_free_bytes = 1ll << 30;
  i.swap_total_bytes = 2;
  i.swap_free_bytes = 1;
  i.cmds = {d};
  i.ncmds = 1;
  i.num_options = 0;
  const auto i2 = round_trip(i);
  ASSERT_EQ(i2.ncmds, 1);
  EXPECT_EQ(i2.cmds[0].pid, 99);
  EXPECT_EQ(i2.cmds[0].exit_code, 3 << 8);
  EXPECT_EQ(i2.cmds[0].mem_vsize_bytes, 1ll << 33);
  EXPECT_FLOAT_EQ(i2.cpu_load, 0.5f);
  EXPECT_EQ(i2.phys_mem_total_bytes, 8ll << 30);

  bot_procman::printf_t p;
  p.utime = 44;
  p.deputy_name = "robot";
  p.sheriff_id = 5;
  p.text = "hello\n";
  const auto p2 = round_trip(p);
  EXPECT_EQ(p2.text, "hello\n");
  EXPECT_EQ(p2.sheriff_id, 5);

  bot_procman::discovery_t q;
  q.utime = 45;
  q.host = "robot";
  q.nonce = 1234;
  const auto q2 = round_trip(q);
  EXPECT_EQ(q2.host, "robot");
  EXPECT_EQ(q2.nonce, 1234);
}

// The deputy is `vsgrasp-procman --deputy` in its own process; the sheriff
// is this test, with the library's Sheriff over LCM.
TEST(ProcmanProtocol, SheriffAndDeputyInSeparateProcesses) {
  const std::string url = private_lcm_url();
  Subprocess deputy({binary_path("vsgrasp-procman"), "--deputy", "--name", "testdep", "--lcm-url", url});
  LcmNode node(url);
  Sheriff sheriff;
  CommandSpec spec;
  spec.id = "sleeper";
  spec.exec = "sh -c 'echo started; exec sleep 30'";
  spec.group = "g";
  spec.stop_signal = 15;
  spec.stop_time_allowed = 2;
  SheriffCommand& added = sheriff.add_command(spec, "testdep");
  const int32_t id = added.sheriff_id;
  bot_procman::info2_t last;
  int infos = 0;
  std::string printed;
  node.subscribe<bot_procman::info2_t>(kInfoChannel, [&](const bot_procman::info2_t& m, const MessageInfo&) {
    if (m.host != "testdep") return;
    last = m;
    ++infos;
    sheriff.handle_info(m, now_utime());
  });
  node.subscribe<bot_procman::printf_t>(kPrintfChannel, [&](const bot_procman::printf_t& m, const MessageInfo&) {
    if (m.sheriff_id == id) printed += m.text;
  });
  node.publish(kDiscoverChannel, Sheriff::make_discovery(now_utime()));
  auto spin_until = [&](std::chrono::milliseconds limit, auto pred) {
    const auto until = std::chrono::steady_clock::now() + limit;
    auto next_orders = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() < until) {
      if (pred()) return true;
      if (std::chrono::steady_clock::now() >= next_orders) {
        for (const auto& o : sheriff.make_orders(now_utime())) node.publish(kOrdersChannel, o);
        next_orders = std::chrono::steady_clock::now() + 200ms;
      }
      node.handle(0.05);
    }
    return pred();
  };
  // the deputy reports once its 1.5 s of discovery are over
  ASSERT_TRUE(spin_until(6s, [&] { return infos > 0; })) << deputy.output();
  SheriffCommand* cmd = sheriff.commands_with_id("sleeper").at(0);
  EXPECT_EQ(cmd->status(), CommandStatus::Unknown);  // not yet in the deputy's table

  sheriff.start(*cmd);
  ASSERT_TRUE(spin_until(5s, [&] { return cmd->status() == CommandStatus::Running; })) << deputy.output();
  ASSERT_EQ(last.ncmds, 1);
  EXPECT_EQ(last.cmds[0].sheriff_id, id);
  EXPECT_GT(last.cmds[0].pid, 0);
  EXPECT_EQ(last.cmds[0].actual_runid, cmd->desired_runid);
  EXPECT_EQ(last.cmds[0].cmd.command_name, "sleeper");
  EXPECT_EQ(last.cmds[0].cmd.group, "g");
  EXPECT_EQ(last.cmds[0].cmd.stop_signal, 15);
  const pid_t pid = last.cmds[0].pid;
  EXPECT_TRUE(spin_until(3s, [&] { return printed.find("started") != std::string::npos; })) << printed;
  // resource figures arrive with the 1 Hz report
  EXPECT_TRUE(spin_until(3s, [&] { return last.ncmds == 1 && last.cmds[0].mem_rss_bytes > 0; }));
  EXPECT_GT(last.phys_mem_total_bytes, 0);

  sheriff.stop(*cmd);
  ASSERT_TRUE(spin_until(5s, [&] { return is_stopped(cmd->status()); })) << deputy.output();
  EXPECT_EQ(cmd->status(), CommandStatus::StoppedOk);
  EXPECT_EQ(last.cmds[0].pid, 0);
  EXPECT_TRUE(WIFSIGNALED(last.cmds[0].exit_code));
  EXPECT_EQ(WTERMSIG(last.cmds[0].exit_code), 15);
  EXPECT_NE(kill(pid, 0), 0);
  // the deputy forwarded the output to its terminal with the command's id
  deputy.signal(SIGINT);
  EXPECT_EQ(deputy.wait(10s), 0) << deputy.output();
  EXPECT_NE(deputy.output().find("[sleeper] started"), std::string::npos) << deputy.output();
}

TEST(ProcmanProtocol, SecondDeputyOfTheSameNameGivesUp) {
  const std::string url = private_lcm_url();
  Subprocess first({binary_path("vsgrasp-procman"), "--deputy", "--name", "twin", "--lcm-url", url});
  LcmNode node(url);
  // The first is past its discovery period once it reports (to a sheriff's discovery).
  int first_reports = 0;
  node.subscribe<bot_procman::info2_t>(kInfoChannel, [&](const bot_procman::info2_t& m, const MessageInfo&) {
    first_reports += m.host == "twin";
  });
  const auto ready_by = std::chrono::steady_clock::now() + 10s;
  while (first_reports == 0 && std::chrono::steady_clock::now() < ready_by) {
    node.publish(kDiscoverChannel, Sheriff::make_discovery(now_utime()));
    handle_until(node, [&] { return first_reports > 0; }, 0.2);
  }
  ASSERT_GT(first_reports, 0) << "the first deputy never reported in 10 s\n" << first.output();
  Subprocess second({binary_path("vsgrasp-procman"), "--deputy", "--name", "twin", "--lcm-url", url});
  // a sheriff's discovery makes the first deputy report: the second sees it
  const auto until = std::chrono::steady_clock::now() + 3s;
  while (std::chrono::steady_clock::now() < until && second.running()) {
    node.publish(kDiscoverChannel, Sheriff::make_discovery(now_utime()));
    node.handle(0.1);
  }
  EXPECT_EQ(second.wait(5s), 2) << second.output();
  EXPECT_TRUE(first.running());
  first.signal(SIGTERM);
  EXPECT_EQ(first.wait(10s), 0);
}

// The whole tool: one invocation, sheriff and local deputy, a script with a
// one-shot command whose exit code decides procman's.
TEST(ProcmanProtocol, SingleInvocationRunsTheScriptAndStopsWhatItStarted) {
  const std::string cfg = "/tmp/vsgrasp_procman_test_" + std::to_string(getpid()) + ".cfg";
  const std::string pidfile = cfg + ".pid";
  {
    std::ofstream f(cfg);
    f << "group \"sys\" {\n"
         "  cmd \"server\" { exec = \"sh -c 'echo $$ > "
      << pidfile
      << "; exec sleep 60'\"; stop_signal = 15; stop_time_allowed = 2; }\n"
         "}\n"
         "cmd \"trial\" { exec = \"sh -c 'echo trial ran; exit ${TRIAL_RC}'\"; }\n"
         "script \"demo\" {\n"
         "  start group \"sys\" wait \"running\";\n"
         "  start cmd \"trial\";\n"
         "  wait cmd \"trial\" status \"stopped\";\n"
         "}\n";
  }
  for (const std::string rc : {"0", "5"}) {
    const std::string url = private_lcm_url();
    Subprocess pm({binary_path("vsgrasp-procman"), "--config", cfg, "--script", "demo", "--exit-when-done",
                   "--lcm-url", url, "--name", "local" + rc},
                  {"TRIAL_RC=" + rc});
    const int code = pm.wait(20s);
    EXPECT_EQ(code, rc == "0" ? 0 : 1) << pm.output();
    EXPECT_NE(pm.output().find("[trial] trial ran"), std::string::npos) << pm.output();
    EXPECT_NE(pm.output().find("trial finished on its own: exit " + rc), std::string::npos) << pm.output();
    EXPECT_NE(pm.output().find("script \"demo\" completed"), std::string::npos) << pm.output();
    pid_t server = 0;
    std::ifstream(pidfile) >> server;
    ASSERT_GT(server, 0);
    EXPECT_NE(kill(server, 0), 0) << "the server it started is stopped";
    std::remove(pidfile.c_str());
  }
  // a config error: file:line:column, exit code 2
  {
    std::ofstream f(cfg);
    f << "cmd \"a\" {\n  exec = \"x\";\n  colour = \"red\";\n}\n";
  }
  Subprocess bad({binary_path("vsgrasp-procman"), "--config", cfg, "--lcm-url", private_lcm_url()});
  EXPECT_EQ(bad.wait(10s), 2);
  EXPECT_NE(bad.output().find(cfg + ":3:3: unknown attribute 'colour'"), std::string::npos) << bad.output();
  std::remove(cfg.c_str());
}

TEST(ProcmanProtocol, SigtermStopsEverythingTheSheriffStarted) {
  const std::string cfg = "/tmp/vsgrasp_procman_term_" + std::to_string(getpid()) + ".cfg";
  const std::string pidfile = cfg + ".pid";
  {
    std::ofstream f(cfg);
    f << "cmd \"stubborn\" { exec = \"sh -c 'trap \\\"\\\" INT; echo $$ > " << pidfile
      << "; while :; do sleep 0.1; done'\"; stop_time_allowed = 1; }\n"
         "script \"up\" { start cmd \"stubborn\" wait \"running\"; }\n";
  }
  Subprocess pm({binary_path("vsgrasp-procman"), "--config", cfg, "--script", "up", "--lcm-url", private_lcm_url()});
  ASSERT_TRUE(pm.wait_for_output("script \"up\" completed", 10s)) << pm.output();
  pid_t pid = 0;
  for (int i = 0; i < 100 && pid <= 0; ++i) {
    std::this_thread::sleep_for(20ms);  // polls for the pid file, for up to 2 s
    std::ifstream(pidfile) >> pid;
  }
  ASSERT_GT(pid, 0);
  EXPECT_EQ(kill(pid, 0), 0);
  pm.signal(SIGTERM);
  EXPECT_EQ(pm.wait(10s), 0) << pm.output();  // no --exit-when-done: a signal is the normal end
  EXPECT_NE(kill(pid, 0), 0) << "SIGINT ignored, then SIGKILL";
  std::remove(pidfile.c_str());
  std::remove(cfg.c_str());
}
