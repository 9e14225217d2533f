// The deputy's process table: output, respawn with back-off, stop escalation,
// whole-tree kill, CPU and memory from /proc.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "vsgrasp/procman/process_table.hpp"
#include "vsgrasp/procman/proc_stats.hpp"

using namespace vsgrasp::procman;

namespace {
ManagedCommand spec(const std::string& exec, bool respawn = false) {
  ManagedCommand c;
  c.sheriff_id = 1;
  c.name = "c";
  c.exec = exec;
  c.auto_respawn = respawn;
  return c;
}

// Polls the table until pred() or the time-out; returns pred().
template <class Pred>
bool poll_until(ProcessTable& t, double seconds, Pred pred) {
  const double until = ProcessTable::now_s() + seconds;
  while (ProcessTable::now_s() < until) {
    if (pred()) return true;
    t.poll(10);
  }
  return pred();
}

bool alive(pid_t pid) { return kill(pid, 0) == 0 || errno == EPERM; }

std::string tmp_path(const std::string& name) {
  return "/tmp/vsgrasp_procman_" + std::to_string(getpid()) + "_" + name;
}
}  // namespace

TEST(ProcmanProcess, RunsWithoutShellAndForwardsOutput) {
  ProcessTable t;
  std::string out;
  t.on_output([&](const ManagedCommand&, const std::string& s) { out += s; });
  auto& c = t.add(spec("GREETING=hello sh -c 'echo $GREETING world; echo err >&2; sleep 0.3; exit 4'"));
  ASSERT_TRUE(t.start(c, 1));
  EXPECT_GT(c.pid, 0);
  poll_until(t, 0.15, [] { return false; });
  EXPECT_EQ(getpgid(c.pid), c.pid);  // its own process group (and session)
  EXPECT_EQ(getsid(c.pid), c.pid);
  ASSERT_TRUE(poll_until(t, 5, [&] { return !c.running(); }));
  EXPECT_TRUE(WIFEXITED(c.exit_status));
  EXPECT_EQ(WEXITSTATUS(c.exit_status), 4);
  EXPECT_EQ(c.actual_runid, 1);
  EXPECT_NE(out.find("hello world\n"), std::string::npos) << out;
  EXPECT_NE(out.find("err\n"), std::string::npos) << out;
  EXPECT_EQ(c.starts, 1);
}

TEST(ProcmanProcess, BadExecIsAStoppedRunWithANotice) {
  ProcessTable t;
  std::string out, notice;
  t.on_output([&](const ManagedCommand&, const std::string& s) { out += s; });
  t.on_notice([&](const ManagedCommand&, const std::string& s) { notice += s; });
  auto& bad_quote = t.add(spec("echo 'unterminated"));
  EXPECT_FALSE(t.start(bad_quote, 1));
  EXPECT_EQ(WEXITSTATUS(bad_quote.exit_status), 127);
  EXPECT_NE(notice.find("unterminated"), std::string::npos);
  ManagedCommand s2 = spec("/no/such/program");
  s2.sheriff_id = 2;
  auto& missing = t.add(s2);
  ASSERT_TRUE(t.start(missing, 1));
  ASSERT_TRUE(poll_until(t, 5, [&] { return !missing.running(); }));
  EXPECT_EQ(WEXITSTATUS(missing.exit_status), 127);
  EXPECT_NE(out.find("cannot execute /no/such/program"), std::string::npos) << out;
}

TEST(ProcmanProcess, RespawnsWithBackoffOnlyWhenAutoRespawn) {
  ProcessTable t;
  auto& once = t.add(spec("true", false));
  ManagedCommand r = spec("true", true);
  r.sheriff_id = 2;
  auto& again = t.add(r);
  ASSERT_TRUE(t.start(once, 1));
  ASSERT_TRUE(t.start(again, 1));
  std::vector<double> starts;
  int seen = 0;
  const double t0 = ProcessTable::now_s();
  while (ProcessTable::now_s() - t0 < 2.5) {
    t.poll(5);
    if (again.starts != seen) {
      seen = again.starts;
      starts.push_back(ProcessTable::now_s());
    }
  }
  EXPECT_EQ(once.starts, 1);
  EXPECT_FALSE(once.running());
  // 10 ms doubling up to 1 s: 20, 40, ..., 640, 1000 ms => about 7-8 starts in 2.5 s,
  // far fewer than a tight loop would make
  EXPECT_GE(again.starts, 5);
  EXPECT_LE(again.starts, 10);
  ASSERT_GE(starts.size(), 4u);
  const double gap_early = starts[1] - starts[0];
  const double gap_late = starts[starts.size() - 1] - starts[starts.size() - 2];
  EXPECT_GT(gap_late, 2 * gap_early) << "the delay grows";
  EXPECT_EQ(again.actual_runid, 1) << "respawns keep the run id";
  // a stop ends the respawning
  t.stop(again);
  ASSERT_TRUE(poll_until(t, 3, [&] { return !again.running(); }));
  const int n = again.starts;
  poll_until(t, 1.2, [] { return false; });
  EXPECT_EQ(again.starts, n);
}

TEST(ProcmanProcess, StopEscalatesToSigkillAndKillsTheTree) {
  ProcessTable t;
  const std::string pids = tmp_path("pids");
  // ignores SIGTERM; a child in its group and a grandchild that escaped into
  // a session of its own (setsid) both ignore it too
  auto& c = t.add(spec("sh -c 'trap \"\" TERM; sleep 60 & echo $! > " + pids +
                       ".1; setsid sh -c \"trap \\\"\\\" TERM; echo \\$\\$ > " + pids +
                       ".2; sleep 60\" & sleep 60; wait'"));
  c.stop_signal = SIGTERM;
  c.stop_time_allowed = 1.0;
  ASSERT_TRUE(t.start(c, 1));
  pid_t child = 0, escaped = 0;
  ASSERT_TRUE(poll_until(t, 5, [&] {
    std::ifstream a(pids + ".1"), b(pids + ".2");
    return (a >> child) && (b >> escaped) && child > 0 && escaped > 0;
  }));
  poll_until(t, 0.3, [] { return false; });
  ASSERT_TRUE(alive(child));
  ASSERT_TRUE(alive(escaped));
  EXPECT_NE(getpgid(escaped), c.pid);
  const pid_t leader = c.pid;
  const double t0 = ProcessTable::now_s();
  t.stop(c);
  poll_until(t, 0.6, [] { return false; });
  EXPECT_TRUE(c.running()) << "SIGTERM is ignored";
  ASSERT_TRUE(poll_until(t, 4, [&] { return !c.running(); }));
  const double took = ProcessTable::now_s() - t0;
  EXPECT_GE(took, 0.95);
  EXPECT_LT(took, 2.5);
  EXPECT_TRUE(WIFSIGNALED(c.exit_status));
  EXPECT_EQ(WTERMSIG(c.exit_status), SIGKILL);
  EXPECT_TRUE(c.sigkill_sent);
  // the whole tree is gone (give init a moment to reap the orphans)
  EXPECT_TRUE(poll_until(t, 2, [&] {
    auto gone = [](pid_t p) { auto s = read_proc_stats(p); return !s || kill(p, 0) != 0; };
    return gone(child) && gone(escaped) && gone(leader);
  })) << "child " << child << " escaped " << escaped;
  std::remove((pids + ".1").c_str());
  std::remove((pids + ".2").c_str());
}

TEST(ProcmanProcess, ProcessThatHonoursTheStopSignalStopsAtOnce) {
  ProcessTable t;
  auto& c = t.add(spec("sleep 60"));
  c.stop_signal = SIGINT;
  ASSERT_TRUE(t.start(c, 1));
  poll_until(t, 0.2, [] { return false; });
  const double t0 = ProcessTable::now_s();
  t.stop(c);
  ASSERT_TRUE(poll_until(t, 3, [&] { return !c.running(); }));
  EXPECT_LT(ProcessTable::now_s() - t0, 0.8);
  EXPECT_EQ(WTERMSIG(c.exit_status), SIGINT);
  EXPECT_FALSE(c.sigkill_sent);
}

TEST(ProcmanProcess, ReportsCpuAndMemory) {
  ProcessTable t;
  auto& c = t.add(spec("sh -c 'while :; do :; done'"));
  ASSERT_TRUE(t.start(c, 1));
  t.update_usage();
  poll_until(t, 1.0, [] { return false; });
  t.update_usage();
  EXPECT_GT(c.mem_rss, 0);
  EXPECT_GT(c.mem_vsize, c.mem_rss);
  EXPECT_GT(c.cpu_usage, 0.05f);  // a busy loop on one of the host's cores
  EXPECT_LE(c.cpu_usage, 1.0f);
  t.stop(c);
  ASSERT_TRUE(poll_until(t, 3, [&] { return !c.running(); }));
  const auto h = read_host_stats();
  ASSERT_TRUE(h.has_value());
  EXPECT_GT(h->mem_total, 0);
}
