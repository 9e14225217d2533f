#include "vsgrasp/trials/progress.hpp"

#include <cmath>

namespace vsgrasp::trials {

namespace {

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

}  // namespace

std::string trial_line(const TrialRecord& r, int done, int total) {
  char head[160];
  std::snprintf(head, sizeof head, "[%d/%d] trial %d (%s, seed %lld): ", done, total, r.spec.index,
                r.spec.group.c_str(), static_cast<long long>(r.spec.seed));
  std::string s = head;
  char buf[160];
  if (r.success) {
    std::snprintf(buf, sizeof buf, "SUCCESS, %.1f s to grasp, final error %.1f mm %.1f deg", r.time_to_grasp,
                  r.final_error_translation * 1e3, r.final_error_rotation * 180.0 / M_PI);
    s += buf;
  } else {
    s += (r.harness_error ? "NOT RUN: " : "failed: ") + r.failure_cause;
  }
  if (std::isfinite(r.total_time)) {
    std::snprintf(buf, sizeof buf, " (%.1f s sim)", r.total_time);
    s += buf;
  }
  return s;
}

std::string progress_bar(int done, int total, int successes, double elapsed_s, int width) {
  const int filled = total > 0 ? done * width / total : 0;
  std::string bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                    std::string(static_cast<std::size_t>(width - filled), '-') + "] ";
  bar += std::to_string(done) + "/" + std::to_string(total) + " trials, " + std::to_string(successes) +
         " successes, " + duration(elapsed_s) + " elapsed";
  if (done > 0 && done < total) bar += ", about " + duration(elapsed_s / done * (total - done)) + " left";
  return bar;
}

Progress::Progress(int total, bool terminal, std::FILE* out)
    : total_(total), terminal_(terminal), out_(out), t0_(std::chrono::steady_clock::now()) {
  if (terminal_) {
    std::fprintf(out_, "\r%s\033[K", progress_bar(0, total_, 0, 0).c_str());
    std::fflush(out_);
  }
}

void Progress::trial_done(const TrialRecord& r) {
  ++done_;
  if (r.success) ++successes_;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  if (terminal_) {
    // The finished trial above the bar, then the bar again.
    std::fprintf(out_, "\r\033[K%s\n%s", trial_line(r, done_, total_).c_str(),
                 progress_bar(done_, total_, successes_, el).c_str());
  } else {
    std::fprintf(out_, "%s\n", trial_line(r, done_, total_).c_str());
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (terminal_) std::fprintf(out_, "\n");
  std::fflush(out_);
}

}  // namespace vsgrasp::trials
