// vsgrasp_process (common/process): the one child-process helper of the tree
// (trials, fault campaign, hostile battery, load bench, network namespaces,
// the tests' Subprocess) and its shell quoting.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "vsgrasp/process/child_process.hpp"
#include "vsgrasp/process/command_as_typed.hpp"
#include "vsgrasp/process/shell_quote.hpp"

using namespace vsgrasp::process;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {
std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
bool process_exists(pid_t pid) { return ::kill(pid, 0) == 0; }
}  // namespace

TEST(ChildProcess, PipeCarriesStdoutAndStderrLineByLineAndTheExitCode) {
  ChildOptions o;
  o.output = ChildOptions::Output::Pipe;
  ChildProcess c({"/bin/sh", "-c", "echo one; echo two >&2; printf last; exit 3"}, o);
  EXPECT_EQ(c.name(), "sh");
  ASSERT_TRUE(c.start());
  std::string line;
  ASSERT_TRUE(c.read_line(line, 10s));
  EXPECT_EQ(line, "one");
  ASSERT_TRUE(c.wait_for_output("tw", 10s, &line));
  EXPECT_EQ(line, "two");
  EXPECT_EQ(c.wait(10s), 3);
  ASSERT_TRUE(c.read_line(line, 0ms));  // the last line, without its newline
  EXPECT_EQ(line, "last");
  EXPECT_FALSE(c.read_line(line, 0ms));
  EXPECT_EQ(c.output(), "one\ntwo\nlast");
  EXPECT_EQ(c.status_text(), "exited with 3");
}

TEST(ChildProcess, StderrKeptOutOfThePipeWhenAsked) {
  ChildOptions o;
  o.output = ChildOptions::Output::Pipe;
  o.merge_stderr = false;
  ChildProcess c({"/bin/sh", "-c", "echo out; echo err >&2"}, o);
  ASSERT_TRUE(c.start());
  EXPECT_EQ(c.wait(10s), 0);
  EXPECT_EQ(c.output(), "out\n");
}

TEST(ChildProcess, LogFileGetsTheCommandLineThenTheOutputAppended) {
  const fs::path log = fs::path(::testing::TempDir()) / ("child_" + std::to_string(getpid()) + ".log");
  fs::remove(log);
  std::ofstream(log) << "before\n";
  ChildProcess c({"/bin/echo", "a b"}, ChildOptions::logged_to(log.string()));
  ASSERT_TRUE(c.start());
  EXPECT_EQ(c.wait(10s), 0);
  EXPECT_EQ(read_file(log), "before\n=== /bin/echo 'a b'\na b\n");
  EXPECT_EQ(run_logged({"/bin/echo", "again"}, log.string()), 0);  // run_logged replaces the file
  EXPECT_EQ(read_file(log), "again\n");
  fs::remove(log);
}

TEST(ChildProcess, EnvironmentEntriesReplaceOurs) {
  ::setenv("VSGRASP_CHILD_TEST", "ours", 1);
  ChildOptions o;
  o.output = ChildOptions::Output::Pipe;
  o.env = {"VSGRASP_CHILD_TEST=theirs", "VSGRASP_CHILD_NEW=1"};
  ChildProcess c({"/bin/sh", "-c", "echo $VSGRASP_CHILD_TEST $VSGRASP_CHILD_NEW"}, o);
  ASSERT_TRUE(c.start());
  EXPECT_EQ(c.wait(10s), 0);
  EXPECT_EQ(c.output(), "theirs 1\n");
  ::unsetenv("VSGRASP_CHILD_TEST");
}

TEST(ChildProcess, StopEndsTheWholeGroupAndSigkillsWhatIgnoresSigterm) {
  ChildOptions o;
  o.output = ChildOptions::Output::Pipe;
  // A shell that ignores SIGTERM, with a grandchild in its group.
  ChildProcess c({"/bin/sh", "-c", "trap '' TERM; sleep 60 & echo $!; wait"}, o);
  ASSERT_TRUE(c.start());
  std::string line;
  ASSERT_TRUE(c.read_line(line, 10s));
  const pid_t grandchild = static_cast<pid_t>(std::stol(line));
  EXPECT_TRUE(process_exists(grandchild));
  EXPECT_TRUE(c.running());
  const auto t0 = std::chrono::steady_clock::now();
  c.stop(0.3);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(c.running());
  EXPECT_EQ(c.exit_code(), 128 + SIGKILL);  // SIGTERM was ignored: the grace ran out
  EXPECT_GE(took, 0.25);
  EXPECT_LT(took, 5.0);
  // The grandchild ignores SIGTERM too (inherited): the group's SIGKILL ended it.
  for (int i = 0; i < 100 && process_exists(grandchild); ++i) std::this_thread::sleep_for(20ms);
  EXPECT_FALSE(process_exists(grandchild));
}

TEST(ChildProcess, SignalReachesTheChildAloneAndWaitTimesOut) {
  ChildProcess c({"/bin/sleep", "60"});
  ASSERT_TRUE(c.start());
  EXPECT_EQ(c.wait(50ms), -1);
  EXPECT_EQ(c.status_text(), "running");
  c.signal(SIGINT);
  EXPECT_EQ(c.wait(10s), 128 + SIGINT);
}

TEST(ChildProcess, AMissingProgramIsExit127WithTheReason) {
  std::string out;
  EXPECT_EQ(run({"/nonexistent/vsgrasp-no-such-program"}, &out), 127);
  EXPECT_NE(out.find("exec /nonexistent/vsgrasp-no-such-program failed"), std::string::npos) << out;
  ChildProcess empty(std::vector<std::string>{});
  std::string why;
  EXPECT_FALSE(empty.start(&why));
  EXPECT_FALSE(why.empty());
  ChildProcess bad_log({"/bin/true"}, ChildOptions::logged_to("/nonexistent/dir/x.log"));
  EXPECT_FALSE(bad_log.start(&why));
  EXPECT_NE(why.find("/nonexistent/dir/x.log"), std::string::npos) << why;
}

TEST(ChildProcess, RunFindsNamesInPathAndTrimsTheOutput) {
  std::string out;
  EXPECT_EQ(run({"sh", "-c", "echo ' x  '; echo; echo"}, &out), 0);
  EXPECT_EQ(out, " x");
  EXPECT_EQ(run({"sh", "-c", "kill -TERM $$"}, &out), 128 + SIGTERM);
}

TEST(ChildProcess, KillAllChildrenEndsEveryRegisteredOne) {
  ChildProcess a({"/bin/sleep", "60"}), b({"/bin/sleep", "60"});
  ASSERT_TRUE(a.start());
  ASSERT_TRUE(b.start());
  kill_all_children();
  EXPECT_EQ(a.wait(10s), 128 + SIGKILL);
  EXPECT_EQ(b.wait(10s), 128 + SIGKILL);
}

TEST(ChildProcess, StartsAgainAfterItEnded) {
  ChildOptions o;
  o.output = ChildOptions::Output::Pipe;
  ChildProcess c({"/bin/echo", "first"}, o);
  ASSERT_TRUE(c.start());
  EXPECT_EQ(c.wait(10s), 0);
  ASSERT_TRUE(c.start({"/bin/echo", "second"}, o));
  EXPECT_EQ(c.wait(10s), 0);
  EXPECT_EQ(c.output(), "second\n");
  ChildProcess s({"/bin/sleep", "60"});
  ASSERT_TRUE(s.start());
  std::string why;
  EXPECT_FALSE(s.start(&why));  // still running
  EXPECT_NE(why.find("already running"), std::string::npos) << why;
}

TEST(ShellQuote, PlainWordsAsTheyAreTheRestInSingleQuotes) {
  EXPECT_EQ(shell_quote("build/bin/vsgrasp-trials"), "build/bin/vsgrasp-trials");
  EXPECT_EQ(shell_quote("--cases=a,b"), "'--cases=a,b'");  // '=' quoted: never read as an assignment
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("udpm://239.255.76.67:7667?ttl=0"), "'udpm://239.255.76.67:7667?ttl=0'");
  for (const char* special : {"$HOME", "a;b", "a|b", "a>b", "~", "a*", "(x)", "`x`", "a\nb", "#x", "!x"})
    EXPECT_EQ(shell_quote(special).front(), '\'') << special;
  EXPECT_EQ(join_command({"/bin/echo", "a b", "c"}), "/bin/echo 'a b' c");
}

TEST(CommandAsTyped, PathsInsideTheWorkingFolderAreWrittenRelativeToIt) {
  const std::string cwd = "/home/me/vsgrasp";
  EXPECT_EQ(relative_word("/home/me/vsgrasp/build/bin/vsgrasp-trials", cwd), "build/bin/vsgrasp-trials");
  EXPECT_EQ(relative_word("--out=/home/me/vsgrasp/build/runs/x", cwd), "--out=build/runs/x");
  EXPECT_EQ(relative_word("/home/me/vsgrasp", cwd), ".");
  EXPECT_EQ(relative_word("/home/me/vsgrasp/", cwd), "/home/me/vsgrasp/");  // the folder itself, as typed
  EXPECT_EQ(relative_word("/home/me/vsgrasp-old/build", cwd), "/home/me/vsgrasp-old/build");  // not inside it
  EXPECT_EQ(relative_word("/tmp/run", cwd), "/tmp/run");
  EXPECT_EQ(relative_word("--trials", cwd), "--trials");
  EXPECT_EQ(relative_word("--seed=11", cwd), "--seed=11");
  EXPECT_EQ(relative_word("build/bin/x", cwd), "build/bin/x");
  EXPECT_EQ(relative_word("/home/me/vsgrasp/x", "relative/cwd"), "/home/me/vsgrasp/x");  // no base: unchanged
  EXPECT_EQ(command_as_typed({"/home/me/vsgrasp/build/bin/vsgrasp-fault-campaign", "--report-md",
                              "/home/me/vsgrasp/docs/reliability/kill.md", "--out", "/tmp/a b"},
                             cwd),
            "build/bin/vsgrasp-fault-campaign --report-md docs/reliability/kill.md --out '/tmp/a b'");
}

TEST(ShellQuote, TheShellReadsTheQuotedWordsBack) {
  const std::vector<std::string> words = {"plain", "two words", "it's", "$HOME", "a\"b", "x;y", "", "tab\there"};
  std::string script = "for w in " + join_command(words) + "; do printf '%s|' \"$w\"; done";
  std::string out;
  ASSERT_EQ(run({"/bin/sh", "-c", script}, &out), 0);
  std::string expect;
  for (const auto& w : words) expect += w + "|";
  EXPECT_EQ(out, expect);
}
