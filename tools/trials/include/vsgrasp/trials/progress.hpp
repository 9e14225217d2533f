#pragma once
// Progress on stderr: a bar redrawn in place on a terminal, else one line
// per finished trial (for logs and CI).
#include <chrono>
#include <cstdio>
#include <string>

#include "vsgrasp/trials/trial_record.hpp"

namespace vsgrasp::trials {

// The line printed for a finished trial when stderr is not a terminal.
std::string trial_line(const TrialRecord& r, int done, int total);
// The bar: "[#####-----] 5/10 trials, 3 successes, 1m20s elapsed, about 1m20s left".
std::string progress_bar(int done, int total, int successes, double elapsed_s, int width = 30);

class Progress {
 public:
  Progress(int total, bool terminal, std::FILE* out = stderr);
  void trial_done(const TrialRecord& r);
  void finish();

 private:
  int total_, done_ = 0, successes_ = 0;
  bool terminal_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace vsgrasp::trials
