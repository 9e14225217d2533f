// Scripts: wait ms, wait cmd ... status, run_script, and the record of
// commands that finished on their own; with the deputy's side played by hand.
#include <gtest/gtest.h>

#include "vsgrasp/procman/config.hpp"
#include "vsgrasp/procman/protocol.hpp"
#include "vsgrasp/procman/script_runner.hpp"
#include "vsgrasp/procman/sheriff.hpp"

using namespace vsgrasp::procman;

namespace {
const char* kConfig = R"(
group "sys" {
  cmd "server" { exec = "server"; }
  cmd "logger" { exec = "logger"; }
}
cmd "trial" { exec = "trial"; }
script "bring_up" {
  start group "sys" wait "running";
}
script "demo" {
  run_script "bring_up";
  wait ms 300;
  start cmd "trial";
  wait cmd "trial" status "stopped";
  stop everything wait "stopped";
}
)";

// A deputy that does whatever the orders say, instantly, when told to.
struct FakeDeputy {
  std::map<int32_t, bot_procman::deputy_cmd2_t> cmds;
  int next_pid = 1000;
  // carries out the orders; `exits` names commands whose run ends by itself
  // with that wait status
  bot_procman::info2_t act(const bot_procman::orders2_t& o, const std::map<std::string, int>& exits = {}) {
    for (const auto& s : o.cmds) {
      auto& d = cmds[s.sheriff_id];
      d.cmd = s.cmd;
      d.sheriff_id = s.sheriff_id;
      if (d.pid == 0 && d.actual_runid != s.desired_runid && !s.force_quit) {
        d.pid = next_pid++;
        d.actual_runid = s.desired_runid;
        d.exit_code = 0;
      } else if (d.pid > 0 && (s.force_quit || s.desired_runid != d.actual_runid)) {
        d.pid = 0;
        d.exit_code = 15;  // killed by SIGTERM
      } else if (d.pid == 0) {
        d.actual_runid = s.desired_runid;
      }
      auto e = exits.find(s.cmd.command_name);
      if (e != exits.end() && d.pid > 0) {
        d.pid = 0;
        d.exit_code = e->second;
      }
    }
    bot_procman::info2_t i;
    i.utime = now_utime();
    i.host = "dep";
    for (const auto& [id, d] : cmds) i.cmds.push_back(d);
    i.ncmds = static_cast<int32_t>(i.cmds.size());
    i.num_options = 0;
    return i;
  }
};
}  // namespace

TEST(ProcmanScript, WaitsRunsSubscriptsAndRecordsOneShots) {
  const Config config = parse_config(kConfig, "script.cfg");
  check_scripts(config);
  Sheriff sheriff("test-sheriff");
  sheriff.load(config, [](const CommandSpec&) { return std::string("dep"); });
  FakeDeputy dep;
  // the deputy reports first (a sheriff sends orders only to deputies it heard from)
  sheriff.handle_info(dep.act(bot_procman::orders2_t{}), now_utime());
  for (auto* c : sheriff.all_commands()) EXPECT_EQ(c->status(), CommandStatus::Unknown);
  auto orders = [&] { return sheriff.make_orders(now_utime()).at(0); };
  sheriff.handle_info(dep.act(orders()), now_utime());
  for (auto* c : sheriff.all_commands()) EXPECT_EQ(c->status(), CommandStatus::StoppedOk);

  ScriptRunner runner(sheriff, config);
  std::vector<std::string> log;
  runner.on_action = [&](const ScriptAction& a) { log.push_back(a.str()); };
  runner.start("demo");
  double t = 100.0;
  // run_script, then start group "sys" wait "running": the deputy has not acted yet
  EXPECT_EQ(runner.step(t), ScriptRunner::State::Running);
  EXPECT_EQ(runner.current_action(), "start group \"sys\" wait \"running\";");
  EXPECT_EQ(sheriff.commands_with_id("server")[0]->status(), CommandStatus::TryingToStart);
  EXPECT_EQ(sheriff.commands_with_id("trial")[0]->desired_runid, 0);
  sheriff.handle_info(dep.act(orders()), now_utime());
  EXPECT_EQ(sheriff.commands_with_id("server")[0]->status(), CommandStatus::Running);
  // now wait ms 300
  EXPECT_EQ(runner.step(t), ScriptRunner::State::Running);
  EXPECT_EQ(runner.current_action(), "wait ms 300;");
  EXPECT_EQ(runner.step(t + 0.299), ScriptRunner::State::Running);
  EXPECT_EQ(sheriff.commands_with_id("trial")[0]->desired_runid, 0) << "still waiting";
  // start cmd "trial"; wait cmd "trial" status "stopped"
  EXPECT_EQ(runner.step(t + 0.301), ScriptRunner::State::Running);
  EXPECT_EQ(runner.current_action(), "wait cmd \"trial\" status \"stopped\";");
  EXPECT_EQ(sheriff.commands_with_id("trial")[0]->desired_runid, 1);
  sheriff.handle_info(dep.act(orders()), now_utime());  // trial runs
  EXPECT_EQ(runner.step(t + 1), ScriptRunner::State::Running);
  sheriff.handle_info(dep.act(orders(), {{"trial", 3 << 8}}), now_utime());  // trial exits with 3
  EXPECT_EQ(sheriff.commands_with_id("trial")[0]->status(), CommandStatus::StoppedError);
  // stop everything wait "stopped"
  EXPECT_EQ(runner.step(t + 2), ScriptRunner::State::Running);
  EXPECT_EQ(runner.current_action(), "stop everything wait \"stopped\";");
  sheriff.handle_info(dep.act(orders()), now_utime());
  EXPECT_EQ(runner.step(t + 3), ScriptRunner::State::Done);
  for (const char* id : {"server", "logger"}) EXPECT_EQ(sheriff.commands_with_id(id)[0]->status(), CommandStatus::StoppedOk);

  ASSERT_EQ(runner.finished_on_their_own().size(), 1u) << "only trial ended by itself";
  EXPECT_EQ(runner.finished_on_their_own()[0].id, "trial");
  EXPECT_EQ(runner.finished_on_their_own()[0].exit_status, 3 << 8);
  EXPECT_EQ(log, (std::vector<std::string>{"run_script \"bring_up\";", "start group \"sys\" wait \"running\";",
                                           "wait ms 300;", "start cmd \"trial\";",
                                           "wait cmd \"trial\" status \"stopped\";", "stop everything wait \"stopped\";"}));
}

TEST(ProcmanScript, UnknownScriptIsAnError) {
  const Config config = parse_config(kConfig, "script.cfg");
  Sheriff sheriff("s");
  sheriff.load(config, [](const CommandSpec&) { return std::string("dep"); });
  ScriptRunner runner(sheriff, config);
  EXPECT_THROW(runner.start("nope"), ConfigError);
}

TEST(ProcmanScript, StatusFollowsLibbot2) {
  SheriffCommand c;
  EXPECT_EQ(c.status(), CommandStatus::Unknown);
  c.updated_from_info = true;
  c.pid = 0;
  EXPECT_EQ(c.status(), CommandStatus::StoppedOk);
  c.desired_runid = 1;
  EXPECT_EQ(c.status(), CommandStatus::TryingToStart);
  c.pid = 10;
  EXPECT_EQ(c.status(), CommandStatus::Restarting);
  c.actual_runid = 1;
  EXPECT_EQ(c.status(), CommandStatus::Running);
  c.force_quit = true;
  EXPECT_EQ(c.status(), CommandStatus::TryingToStop);
  c.pid = 0;
  c.exit_code = 9;  // SIGKILL after a stop: fine
  EXPECT_EQ(c.status(), CommandStatus::StoppedOk);
  c.force_quit = false;
  EXPECT_EQ(c.status(), CommandStatus::StoppedError);  // killed without being asked to stop
  c.exit_code = 1 << 8;
  EXPECT_EQ(c.status(), CommandStatus::StoppedError);
  EXPECT_STREQ(status_name(CommandStatus::TryingToStart), "Starting (Command Sent)");
}

TEST(ProcmanScript, FirstReportAdoptsIdenticalRunningCommands) {
  // a new sheriff meets a deputy that already runs its command: it takes the
  // deputy's sheriff id instead of starting a second copy (libbot2)
  Config config = parse_config("cmd \"a\" { exec = \"a\"; }", "c.cfg");
  Sheriff sheriff("s");
  sheriff.load(config, [](const CommandSpec&) { return std::string("dep"); });
  bot_procman::info2_t i;
  i.utime = now_utime();
  i.host = "dep";
  bot_procman::deputy_cmd2_t d;
  d.cmd.exec_str = "a";
  d.cmd.command_name = "a";
  d.cmd.group = "";
  d.cmd.auto_respawn = 0;
  d.cmd.stop_signal = 2;
  d.cmd.stop_time_allowed = 7;
  d.cmd.num_options = 0;
  d.pid = 77;
  d.actual_runid = 4;
  d.sheriff_id = 999;
  i.cmds = {d};
  i.ncmds = 1;
  i.num_options = 0;
  sheriff.handle_info(i, now_utime());
  auto cmds = sheriff.all_commands();
  ASSERT_EQ(cmds.size(), 1u);
  EXPECT_EQ(cmds[0]->sheriff_id, 999);
  EXPECT_EQ(cmds[0]->status(), CommandStatus::Running);
  const auto o = sheriff.make_orders(now_utime());
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].cmds[0].desired_runid, 4);
  EXPECT_EQ(o[0].cmds[0].force_quit, 0);
}
