#pragma once
// The sheriff's status table, and a terminal view that keeps it live at the
// bottom of the screen while command output scrolls above it.
#include <cstdio>
#include <string>
#include <vector>

#include "vsgrasp/procman/sheriff.hpp"

namespace vsgrasp::procman {

// Header and one row per command: id, group, deputy, status, pid, cpu, rss, last exit.
std::vector<std::string> format_status_table(Sheriff& sheriff);

class TerminalView {
 public:
  // live: redraw the table in place with ANSI escapes (stdout is a terminal).
  explicit TerminalView(std::FILE* out, bool live) : out_(out), live_(live) {}
  bool live() const { return live_; }
  // A line of output (printed above the table).
  void line(const std::string& text);
  // Replaces the table (live mode only; otherwise ignored).
  void table(const std::vector<std::string>& rows);
  // Leaves the last table on screen, as ordinary text.
  void finish();

 private:
  void erase();
  void draw();
  std::FILE* out_;
  bool live_;
  std::vector<std::string> rows_;
  int drawn_ = 0;
};

}  // namespace vsgrasp::procman
