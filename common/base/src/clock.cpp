#include "vsgrasp/base/clock.hpp"

#include <algorithm>
#include <chrono>

namespace vsgrasp {

int64_t wall_utime() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

const char* verdict_name(Clock::Verdict v) {
  switch (v) {
    case Clock::Verdict::Accepted: return "accepted";
    case Clock::Verdict::Old: return "old";
    case Clock::Verdict::FarFuture: return "far future";
    case Clock::Verdict::Invalid: return "invalid";
    case Clock::Verdict::Restarted: return "restarted";
  }
  return "?";
}

int64_t Clock::now() const { return source_ == Source::Sim ? sim_now_ : wall_utime(); }

void Clock::reset() {
  sim_now_ = 0;
  last_accept_wall_ = 0;
  restart_candidate_ = 0;
  restart_count_ = 0;
}

Clock::Verdict Clock::check(int64_t utime) const {
  Clock copy = *this;  // observe() on a copy: the same rules, no side effect
  return copy.observe(utime);
}

Clock::Verdict Clock::observe(int64_t utime) {
  const int64_t wall = wall_utime();
  if (utime <= 0 || utime > wall + kPlausibleSlack) {
    ++refused_;
    return Verdict::Invalid;
  }
  if (source_ == Source::Wall) {
    if (utime > wall + kWallFutureBound) {
      ++refused_;
      return Verdict::FarFuture;
    }
    return Verdict::Accepted;
  }
  if (sim_now_ == 0) {
    sim_now_ = utime;
    last_accept_wall_ = wall;
    return Verdict::Accepted;
  }
  const double wall_since = static_cast<double>(std::max<int64_t>(0, wall - last_accept_wall_));
  const int64_t max_advance = std::max<int64_t>(kMaxSimAdvance, static_cast<int64_t>(kMaxSpeedup * wall_since));
  if (utime > sim_now_ + max_advance) {
    ++refused_;
    return Verdict::FarFuture;
  }
  if (utime < sim_now_ - kRestartGap) {
    // Far in the past: a late message, or a simulator that started again.
    // Only a run of consistent far-past times moves the clock back.
    if (restart_count_ > 0 && std::llabs(utime - restart_candidate_) <= kMaxSimAdvance) {
      restart_candidate_ = std::max(restart_candidate_, utime);
      ++restart_count_;
    } else {
      restart_candidate_ = utime;
      restart_count_ = 1;
    }
    if (restart_count_ < kRestartConfirmations) return Verdict::Old;
    sim_now_ = restart_candidate_;
    last_accept_wall_ = wall;
    restart_count_ = 0;
    ++restarts_;
    return Verdict::Restarted;
  }
  restart_count_ = 0;
  if (utime <= sim_now_) return Verdict::Old;
  sim_now_ = utime;
  last_accept_wall_ = wall;
  return Verdict::Accepted;
}

}  // namespace vsgrasp
