#include "vsgrasp/procman/status_table.hpp"

#include <algorithm>
#include <cstdio>

#include "vsgrasp/procman/process_table.hpp"

namespace vsgrasp::procman {

std::vector<std::string> format_status_table(Sheriff& sheriff) {
  auto cmds = sheriff.all_commands();
  std::sort(cmds.begin(), cmds.end(), [](const SheriffCommand* a, const SheriffCommand* b) {
    return a->group != b->group ? a->group < b->group : a->id < b->id;
  });
  std::vector<std::string> rows;
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-22s %-12s %-12s %-25s %7s %6s %8s  %s", "COMMAND", "GROUP", "DEPUTY", "STATUS", "PID",
                "CPU%", "RSS MB", "LAST EXIT");
  rows.emplace_back(buf);
  for (const auto* c : cmds) {
    const CommandStatus s = c->status();
    const std::string pid = c->pid > 0 ? std::to_string(c->pid) : "-";
    const std::string last = c->actual_runid > 0 && c->pid == 0 ? describe_wait_status(c->exit_code) : "";
    std::snprintf(buf, sizeof buf, "%-22s %-12s %-12s %-25s %7s %6.1f %8.1f  %s", c->id.c_str(), c->group.c_str(),
                  c->deputy.c_str(), status_name(s), pid.c_str(), c->cpu_usage * 100.0, c->mem_rss / 1048576.0,
                  last.c_str());
    rows.emplace_back(buf);
  }
  return rows;
}

void TerminalView::erase() {
  if (!live_ || drawn_ == 0) return;
  std::fprintf(out_, "\x1b[%dA\r\x1b[J", drawn_);
  drawn_ = 0;
}

void TerminalView::draw() {
  if (!live_) return;
  for (const auto& r : rows_) std::fprintf(out_, "\x1b[7m%s\x1b[0m\n", r.c_str());
  drawn_ = static_cast<int>(rows_.size());
  std::fflush(out_);
}

void TerminalView::line(const std::string& text) {
  erase();
  std::fprintf(out_, "%s\n", text.c_str());
  draw();
  std::fflush(out_);
}

void TerminalView::table(const std::vector<std::string>& rows) {
  if (!live_) return;
  if (rows == rows_ && drawn_ > 0) return;
  erase();
  rows_ = rows;
  draw();
}

void TerminalView::finish() {
  if (!live_) return;
  erase();
  for (const auto& r : rows_) std::fprintf(out_, "%s\n", r.c_str());
  rows_.clear();
  std::fflush(out_);
}

}  // namespace vsgrasp::procman
