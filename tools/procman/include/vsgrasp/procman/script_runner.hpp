#pragma once
// Runs a config script against a Sheriff, one action after the other, as
// libbot2's sheriff does: start / stop / restart act at once (and may wait for
// a status), wait ms sleeps, wait cmd|group ... status waits until every
// named command has that status, run_script runs another script inline.
//
// Commands a `wait ... status "stopped"` waited for that this sheriff had not
// asked to stop have finished on their own (a one-shot client, a trial run):
// their exit statuses are kept, for the summary and the exit code.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "vsgrasp/procman/config.hpp"
#include "vsgrasp/procman/sheriff.hpp"

namespace vsgrasp::procman {

struct FinishedCommand {
  std::string id;
  std::string deputy;
  int32_t exit_status = 0;  // raw wait status
  int32_t runid = 0;
};

class ScriptRunner {
 public:
  enum class State { Idle, Running, Done };

  ScriptRunner(Sheriff& sheriff, const Config& config) : sheriff_(sheriff), config_(config) {}

  // Starts the named script. Throws ConfigError if it (or a script it runs)
  // names an unknown command, group or script.
  void start(const std::string& script);
  // Executes every action that can run at time now_s (seconds, any steady
  // clock). Returns the state after it.
  State step(double now_s);
  State state() const { return state_; }
  void abort();

  // The action being executed or waited on ("" when none).
  std::string current_action() const;
  const std::vector<FinishedCommand>& finished_on_their_own() const { return finished_; }
  // Called before each action runs.
  std::function<void(const ScriptAction&)> on_action;

 private:
  struct Frame {
    const Script* script;
    std::size_t next;
  };
  const ScriptAction* next_action();

  Sheriff& sheriff_;
  const Config& config_;
  std::vector<Frame> stack_;
  State state_ = State::Idle;
  const ScriptAction* current_ = nullptr;
  double wait_until_s_ = -1;
  std::vector<std::pair<std::string, std::string>> waiting_on_;  // (deputy, command id)
  WaitFor waiting_for_ = WaitFor::None;
  std::vector<FinishedCommand> finished_;
};

}  // namespace vsgrasp::procman
