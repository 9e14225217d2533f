#pragma once
// When the servo process runs a cycle: once per camera image, as soon as the
// hand and the object pose of that image are both in, or pair_wait after the
// first of them (the other is then missing or older, and the state machine
// decides whether it may go on); without any pose, every idle_cycle_period,
// so that stale inputs stop the robot. Wall time is passed in: no clock inside.
#include <chrono>
#include <cstdint>
#include <optional>

namespace vsgrasp::servo {

class PosePairing {
 public:
  using Clock = std::chrono::steady_clock;
  // Seconds; the idle period counts from `start` until the first cycle.
  PosePairing(double pair_wait, double idle_cycle_period, Clock::time_point start);

  // A pose of image `source` was accepted; object_source and hand_source are
  // the images of the newest object and hand poses the servo holds. Returns
  // `source` when its cycle is to run now (both poses of that image are in),
  // else nothing: the wait for the other pose starts or goes on. Images not
  // newer than the last cycle's are only remembered as the newest.
  std::optional<int64_t> on_pose(int64_t source, int64_t object_source, int64_t hand_source, Clock::time_point now);
  // The image whose cycle is due at `now` without a new pose: the waited-for
  // one once pair_wait is over, else, when no cycle has run for
  // idle_cycle_period and a robot state is known, the newest image.
  std::optional<int64_t> due(Clock::time_point now, bool robot_known) const;
  // A cycle ran for image `source` (also one run for a control message).
  void ran(int64_t source, Clock::time_point now);
  // The clock went back (the simulator or the robot restarted): images forgotten.
  void forget();

  int64_t last_cycle_source() const { return last_cycle_source_; }
  int64_t latest_source() const { return latest_source_; }
  bool waiting() const { return pending_source_ != 0; }

 private:
  Clock::duration pair_wait_, idle_period_;
  int64_t last_cycle_source_ = 0, latest_source_ = 0, pending_source_ = 0;
  Clock::time_point pending_deadline_{}, last_cycle_{};
};

}  // namespace vsgrasp::servo
