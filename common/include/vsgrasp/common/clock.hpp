#pragma once
// The clock a process reasons with. In simulation every time is the
// simulator's (the utime of the messages it publishes); on hardware it is the
// wall clock. Staleness of an input is always measured on this clock.
#include <cstdint>

namespace vsgrasp {

// Wall clock, microseconds since the epoch.
int64_t wall_utime();

class Clock {
 public:
  enum class Source { Wall, Sim };
  explicit Clock(Source source = Source::Wall) : source_(source) {}

  Source source() const { return source_; }
  bool is_sim() const { return source_ == Source::Sim; }

  // Sim: the latest sim utime observed (0 before any); wall: wall_utime().
  int64_t now() const;
  // Feeds a sim utime seen in a message; time never goes backwards, except
  // through reset() (the simulator was reset).
  void observe(int64_t sim_utime);
  void reset() { sim_now_ = 0; }
  // now() - utime, in seconds.
  double age(int64_t utime) const { return static_cast<double>(now() - utime) * 1e-6; }

 private:
  Source source_;
  int64_t sim_now_ = 0;
};

}  // namespace vsgrasp
