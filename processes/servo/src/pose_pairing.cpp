#include "vsgrasp/servo/pose_pairing.hpp"

#include <algorithm>

namespace vsgrasp::servo {

namespace {
PosePairing::Clock::duration seconds(double s) {
  return std::chrono::duration_cast<PosePairing::Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

PosePairing::PosePairing(double pair_wait, double idle_cycle_period, Clock::time_point start)
    : pair_wait_(seconds(pair_wait)), idle_period_(seconds(idle_cycle_period)), last_cycle_(start) {}

std::optional<int64_t> PosePairing::on_pose(int64_t source, int64_t object_source, int64_t hand_source,
                                            Clock::time_point now) {
  latest_source_ = std::max(latest_source_, source);
  if (source <= last_cycle_source_) return std::nullopt;
  if (object_source == source && hand_source == source) return source;
  if (pending_source_ == 0) pending_deadline_ = now + pair_wait_;
  pending_source_ = std::max(pending_source_, source);
  return std::nullopt;
}

std::optional<int64_t> PosePairing::due(Clock::time_point now, bool robot_known) const {
  if (pending_source_ != 0 && now >= pending_deadline_) return pending_source_;
  if (now - last_cycle_ > idle_period_ && robot_known) return latest_source_;
  return std::nullopt;
}

void PosePairing::ran(int64_t source, Clock::time_point now) {
  last_cycle_source_ = source;
  last_cycle_ = now;
  pending_source_ = 0;
}

void PosePairing::forget() { last_cycle_source_ = latest_source_ = pending_source_ = 0; }

}  // namespace vsgrasp::servo
