#include "vsgrasp/common/clock.hpp"

#include <chrono>

namespace vsgrasp {

int64_t wall_utime() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

int64_t Clock::now() const { return source_ == Source::Sim ? sim_now_ : wall_utime(); }

void Clock::observe(int64_t sim_utime) {
  if (sim_utime > sim_now_) sim_now_ = sim_utime;
}

}  // namespace vsgrasp
