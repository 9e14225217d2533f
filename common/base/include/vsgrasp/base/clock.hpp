#pragma once
// The clock a process reasons with. In simulation every time is the
// simulator's (the utime of the messages it publishes); on hardware it is the
// wall clock. Staleness of an input is always measured on this clock.
//
// Every utime that arrives over the network is untrusted: a process checks it
// with check() before any state sees it, and feeds only accepted ones to
// observe(). A sim clock refuses far-future jumps (one bad datagram must not
// make every later input stale) and follows a simulator that restarted
// (time went back by more than kRestartGap for kRestartConfirmations
// consecutive observations, each consistent with the previous one).
#include <cstdint>
#include <string>

namespace vsgrasp {

// Wall clock, microseconds since the epoch.
int64_t wall_utime();

class Clock {
 public:
  enum class Source { Wall, Sim };
  enum class Verdict {
    Accepted,   // a plausible utime; the sim clock moved to it if it was newer
    Old,        // older than now (late or reordered): usable, the clock stays
    FarFuture,  // beyond now + the future bound: refuse the message
    Invalid,    // not positive, or beyond any plausible time
    Restarted,  // sim only: the simulator restarted, the clock went back to it
  };

  // How far ahead of now() an input may be. On the wall clock this is the
  // clock skew allowed between hosts; on the sim clock, the simulator may run
  // ahead of this process by up to kMaxSimAdvance or kMaxSpeedup times the
  // wall time since the last accepted observation, whichever is larger.
  static constexpr int64_t kWallFutureBound = 1000000;       // 1 s
  static constexpr int64_t kMaxSimAdvance = 5000000;         // 5 s
  static constexpr double kMaxSpeedup = 100.0;               // sim seconds per wall second
  static constexpr int64_t kRestartGap = 2000000;            // 2 s back
  static constexpr int kRestartConfirmations = 5;
  // Sim utimes count from the simulator's start; wall utimes from the epoch.
  // Anything beyond a day past the wall clock is neither.
  static constexpr int64_t kPlausibleSlack = 86400LL * 1000000;

  explicit Clock(Source source = Source::Wall) : source_(source) {}

  Source source() const { return source_; }
  bool is_sim() const { return source_ == Source::Sim; }

  // Sim: the latest sim utime accepted (0 before any); wall: wall_utime().
  int64_t now() const;
  // What observe(utime) would say, without changing the clock.
  Verdict check(int64_t utime) const;
  // Checks utime and, on the sim clock, moves time forward to it (Accepted)
  // or back to a restarted simulator (Restarted). Wall: only checks.
  Verdict observe(int64_t utime);
  void reset();
  // now() - utime, in seconds.
  double age(int64_t utime) const { return static_cast<double>(now() - utime) * 1e-6; }

  // Inputs refused so far (FarFuture or Invalid) and restarts followed.
  uint64_t refused() const { return refused_; }
  uint64_t restarts() const { return restarts_; }

 private:
  Source source_;
  int64_t sim_now_ = 0;
  int64_t last_accept_wall_ = 0;
  int64_t restart_candidate_ = 0;  // the newest of the consecutive far-past utimes
  int restart_count_ = 0;
  uint64_t refused_ = 0, restarts_ = 0;
};

// "accepted", "old", "far future", "invalid", "restarted".
const char* verdict_name(Clock::Verdict v);
// True for the verdicts whose message may be used (Accepted, Old, Restarted).
inline bool usable(Clock::Verdict v) { return v != Clock::Verdict::FarFuture && v != Clock::Verdict::Invalid; }

}  // namespace vsgrasp
