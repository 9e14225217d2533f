#include "vsgrasp/procman/script_runner.hpp"

namespace vsgrasp::procman {

void ScriptRunner::start(const std::string& name) {
  const Script* s = config_.find_script(name);
  if (!s) throw ConfigError(SourceLocation{"<command line>", 0, 0}, "no script named \"" + name + "\"");
  // the checks libbot2 makes before running a script
  check_scripts(config_);
  stack_.clear();
  stack_.push_back(Frame{s, 0});
  state_ = State::Running;
  current_ = nullptr;
  wait_until_s_ = -1;
  waiting_on_.clear();
  waiting_for_ = WaitFor::None;
}

void ScriptRunner::abort() {
  stack_.clear();
  state_ = State::Idle;
  current_ = nullptr;
  waiting_on_.clear();
}

std::string ScriptRunner::current_action() const { return current_ ? current_->str() : ""; }

const ScriptAction* ScriptRunner::next_action() {
  while (!stack_.empty()) {
    Frame& f = stack_.back();
    if (f.next >= f.script->actions.size()) {
      stack_.pop_back();
      continue;
    }
    const ScriptAction* a = &f.script->actions[f.next++];
    if (a->type == ActionType::RunScript) {
      if (on_action) on_action(*a);
      stack_.push_back(Frame{config_.find_script(a->ident), 0});
      continue;
    }
    return a;
  }
  return nullptr;
}

ScriptRunner::State ScriptRunner::step(double now) {
  while (state_ == State::Running) {
    // finish the current wait first
    if (wait_until_s_ >= 0) {
      if (now < wait_until_s_) return state_;
      wait_until_s_ = -1;
    }
    if (waiting_for_ != WaitFor::None) {
      std::vector<SheriffCommand*> cmds;
      for (auto* c : sheriff_.all_commands())
        for (const auto& [deputy, id] : waiting_on_)
          if (c->deputy == deputy && c->id == id) cmds.push_back(c);
      for (auto* c : cmds) {
        const CommandStatus s = c->status();
        const bool ok = waiting_for_ == WaitFor::Running ? s == CommandStatus::Running : is_stopped(s);
        if (!ok) return state_;
      }
      if (waiting_for_ == WaitFor::Stopped) {
        for (auto* c : cmds) {
          if (c->stop_ordered || c->actual_runid <= 0) continue;
          bool known = false;  // one record per run
          for (const auto& f : finished_) known = known || (f.id == c->id && f.deputy == c->deputy && f.runid == c->actual_runid);
          if (!known) finished_.push_back(FinishedCommand{c->id, c->deputy, c->exit_code, c->actual_runid});
        }
      }
      waiting_for_ = WaitFor::None;
      waiting_on_.clear();
    }
    const ScriptAction* a = next_action();
    current_ = a;
    if (!a) {
      state_ = State::Done;
      return state_;
    }
    if (on_action) on_action(*a);
    if (a->type == ActionType::WaitMs) {
      wait_until_s_ = now + a->delay_ms / 1000.0;
      continue;
    }
    const auto cmds = sheriff_.resolve(a->ident_type, a->ident);
    for (auto* c : cmds) {
      if (a->type == ActionType::Start) sheriff_.start(*c);
      else if (a->type == ActionType::Stop) sheriff_.stop(*c);
      else if (a->type == ActionType::Restart) sheriff_.restart(*c);
    }
    if (a->wait != WaitFor::None) {
      waiting_for_ = a->wait;
      waiting_on_.clear();
      for (auto* c : cmds) waiting_on_.emplace_back(c->deputy, c->id);
    }
  }
  return state_;
}

}  // namespace vsgrasp::procman
