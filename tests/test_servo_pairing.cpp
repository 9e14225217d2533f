// PosePairing: when the servo process runs a cycle. Both poses of an image:
// at once; one of them: after the pair wait; none: every idle period, once a
// robot state is known; a clock restart forgets every image.
#include <gtest/gtest.h>

#include "vsgrasp/servo/pose_pairing.hpp"

using namespace vsgrasp::servo;
using namespace std::chrono_literals;
using Clock = PosePairing::Clock;

namespace {
const Clock::time_point t0 = Clock::time_point(10s);
}  // namespace

TEST(PosePairing, BothPosesOfAnImageRunItsCycleAtOnce) {
  PosePairing p(0.15, 0.2, t0);
  EXPECT_FALSE(p.on_pose(100, 100, 0, t0).has_value());  // the object's pose: wait for the hand's
  EXPECT_TRUE(p.waiting());
  EXPECT_EQ(p.on_pose(100, 100, 100, t0 + 5ms), std::optional<int64_t>(100));  // the hand's: now
  p.ran(100, t0 + 6ms);
  EXPECT_FALSE(p.waiting());
  EXPECT_EQ(p.last_cycle_source(), 100);
  EXPECT_FALSE(p.due(t0 + 100ms, true).has_value());
}

TEST(PosePairing, ALonePoseRunsItsCycleAfterThePairWaitAndNotBefore) {
  PosePairing p(0.15, 0.2, t0);
  EXPECT_FALSE(p.on_pose(200, 200, 133, t0).has_value());  // the hand tracker is one image behind
  EXPECT_FALSE(p.due(t0 + 149ms, true).has_value());
  EXPECT_EQ(p.due(t0 + 150ms, true), std::optional<int64_t>(200));
  // A newer image while waiting: the cycle is for the newest, the deadline the first one's.
  PosePairing q(0.15, 0.2, t0);
  q.on_pose(200, 200, 133, t0);
  EXPECT_FALSE(q.on_pose(266, 266, 133, t0 + 60ms).has_value());
  EXPECT_EQ(q.due(t0 + 150ms, false), std::optional<int64_t>(266));
}

TEST(PosePairing, ImagesNotNewerThanTheLastCycleAreOnlyRemembered) {
  PosePairing p(0.15, 0.2, t0);
  ASSERT_TRUE(p.on_pose(300, 300, 300, t0).has_value());
  p.ran(300, t0);
  EXPECT_FALSE(p.on_pose(300, 300, 300, t0 + 1ms).has_value());  // the same image again
  EXPECT_FALSE(p.on_pose(250, 300, 300, t0 + 2ms).has_value());  // an older one
  EXPECT_FALSE(p.waiting());
  EXPECT_EQ(p.latest_source(), 300);
}

TEST(PosePairing, WithoutPosesACycleRunsEveryIdlePeriodOnceARobotStateIsKnown) {
  PosePairing p(0.15, 0.2, t0);
  EXPECT_FALSE(p.due(t0 + 200ms, true).has_value());  // not more than the period yet
  EXPECT_FALSE(p.due(t0 + 201ms, false).has_value());  // no robot state: nothing to stop
  EXPECT_EQ(p.due(t0 + 201ms, true), std::optional<int64_t>(0));
  p.on_pose(400, 400, 400, t0 + 300ms);
  p.ran(400, t0 + 300ms);
  EXPECT_FALSE(p.due(t0 + 450ms, true).has_value());
  EXPECT_EQ(p.due(t0 + 501ms, true), std::optional<int64_t>(400));  // the newest image
}

TEST(PosePairing, AClockRestartForgetsEveryImage) {
  PosePairing p(0.15, 0.2, t0);
  p.on_pose(500, 500, 500, t0);
  p.ran(500, t0);
  p.on_pose(566, 566, 500, t0 + 10ms);
  ASSERT_TRUE(p.waiting());
  p.forget();
  EXPECT_FALSE(p.waiting());
  EXPECT_EQ(p.last_cycle_source(), 0);
  EXPECT_EQ(p.latest_source(), 0);
  // The restarted robot's images are earlier, and run again.
  EXPECT_EQ(p.on_pose(50, 50, 50, t0 + 20ms), std::optional<int64_t>(50));
}
