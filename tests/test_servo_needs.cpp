// What the servo needs in each state (stage_needs.hpp): the table has a row
// for every state, mode and phase the machine reaches, says what the paper's
// stages use, and unmet_need names the first unmet input as HOLD reports it.
#include <gtest/gtest.h>

#include <stdexcept>

#include "vsgrasp/servo/stage_needs.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;
using S = servo_status_t;

namespace {

struct Reached {
  State state;
  std::vector<Phase> pbvs, open_loop;
};

// The phases each stage goes through (enter_stage and the stage files).
const std::vector<Reached> kReached = {
    {S::STATE_ACQUIRE, {Phase::None}, {Phase::None}},
    {S::STATE_BASE_APPROACH, {Phase::Measure}, {Phase::LookOnce, Phase::OnOdometry}},
    {S::STATE_ARM_PREPARE,
     {Phase::HeadToTaught, Phase::Look, Phase::Rise, Phase::Across},
     {Phase::HeadToTaught, Phase::Look, Phase::Rise, Phase::Across}},
    {S::STATE_ARM_SERVO, {Phase::Approach, Phase::Descent}, {Phase::None}},
    {S::STATE_GRASP, {Phase::None}, {Phase::None}},
    {S::STATE_LIFT, {Phase::None}, {Phase::None}},
};

PoseInput tracking(int64_t utime) {
  PoseInput p;
  p.received = true;
  p.status = tracked_pose_t::STATUS_TRACKING;
  p.source_utime = utime;
  return p;
}

}  // namespace

TEST(StageNeeds, EveryReachedStateModeAndPhaseHasARow) {
  for (const Reached& r : kReached) {
    for (Phase p : r.pbvs) EXPECT_NO_THROW(stage_needs(r.state, ServoMode::Pbvs, p)) << state_name(r.state);
    for (Phase p : r.open_loop) EXPECT_NO_THROW(stage_needs(r.state, ServoMode::OpenLoop, p)) << state_name(r.state);
  }
  EXPECT_THROW(stage_needs(S::STATE_HOLD, ServoMode::Pbvs, Phase::None), std::logic_error);
  EXPECT_THROW(stage_needs(S::STATE_ARM_SERVO, ServoMode::Pbvs, Phase::None), std::logic_error);
  // The entry phase of each stage, as enter_stage makes it, is in the table.
  for (ServoMode m : {ServoMode::Pbvs, ServoMode::OpenLoop})
    for (const Reached& r : kReached) {
      ServoState s;
      s.state = r.state;
      s.scratch = enter_stage(r.state, m, 0, 0.0);
      EXPECT_NO_THROW(stage_needs(r.state, m, s.phase())) << state_name(r.state) << " " << mode_name(m);
    }
}

TEST(StageNeeds, TheTablesStages) {
  // Stage 1 measures the object in every image (PBVS), the open loop only for its one look.
  EXPECT_EQ(stage_needs(S::STATE_BASE_APPROACH, ServoMode::Pbvs, Phase::Measure).object, Need::Yes);
  EXPECT_EQ(stage_needs(S::STATE_BASE_APPROACH, ServoMode::OpenLoop, Phase::LookOnce).object, Need::Yes);
  EXPECT_EQ(stage_needs(S::STATE_BASE_APPROACH, ServoMode::OpenLoop, Phase::OnOdometry).object, Need::No);
  // ARM_PREPARE needs the object until the look is latched.
  EXPECT_EQ(stage_needs(S::STATE_ARM_PREPARE, ServoMode::Pbvs, Phase::Look).object, Need::Yes);
  EXPECT_EQ(stage_needs(S::STATE_ARM_PREPARE, ServoMode::Pbvs, Phase::Rise).object, Need::No);
  // Stage 2 needs the hand, with an object pose of the same image; the object itself only without the latch.
  for (Phase p : {Phase::Approach, Phase::Descent}) {
    const StageNeeds n = stage_needs(S::STATE_ARM_SERVO, ServoMode::Pbvs, p);
    EXPECT_TRUE(n.hand);
    EXPECT_TRUE(n.same_image);
    EXPECT_EQ(n.object, Need::UnlessLatched);
  }
  // The open loop never needs the hand; GRASP and LIFT need the robot state alone.
  for (const Reached& r : kReached)
    for (Phase p : r.open_loop) EXPECT_FALSE(stage_needs(r.state, ServoMode::OpenLoop, p).hand);
  for (State s : {S::STATE_ACQUIRE, S::STATE_GRASP, S::STATE_LIFT}) {
    const StageNeeds n = stage_needs(s, ServoMode::Pbvs, Phase::None);
    EXPECT_EQ(n.object, Need::No);
    EXPECT_FALSE(n.hand);
  }
}

TEST(StageNeeds, UnmetNeedNamesTheFirstOneAsHoldReportsIt) {
  ServoConfig c;
  const int64_t now = 10000000;
  ServoInputs in;
  const StageNeeds stage2 = stage_needs(S::STATE_ARM_SERVO, ServoMode::Pbvs, Phase::Descent);
  EXPECT_EQ(unmet_need(stage2, in, c, now), "no robot state yet");
  in.robot.received = true;
  in.robot.utime = now - 250000;
  EXPECT_EQ(unmet_need(stage2, in, c, now), "robot state stale (250 ms old)");
  in.robot.utime = now;
  EXPECT_EQ(unmet_need(stage2, in, c, now), "no hand pose yet");
  in.hand = tracking(now);
  in.object = tracking(now - 133333);
  in.object.status = tracked_pose_t::STATUS_LOST;
  // Latched: the object need not be TRACKING, but its image must be the hand's.
  EXPECT_EQ(unmet_need(stage2, in, c, now), "hand and object poses come from images 133 ms apart (bound 100 ms)");
  in.object.source_utime = now;
  EXPECT_EQ(unmet_need(stage2, in, c, now), "");
  c.latch_object = false;
  in.object.reason = "projection error";
  EXPECT_EQ(unmet_need(stage2, in, c, now), "object LOST: projection error");
  in.hand.status = tracked_pose_t::STATUS_INITIALISING;
  in.object = tracking(now);
  EXPECT_EQ(unmet_need(stage2, in, c, now), "hand INITIALISING");
  in.hand = tracking(now - 300000);
  EXPECT_EQ(unmet_need(stage2, in, c, now), "hand pose stale (300 ms old)");
  // GRASP does not look at the trackers at all.
  EXPECT_EQ(unmet_need(stage_needs(S::STATE_GRASP, ServoMode::Pbvs, Phase::None), in, c, now), "");
}
