// Follow mode (latch_object false): ObjectFollow's gate, filter and
// re-anchor, and the machine on the kinematic world: a box pushed in stage 2
// is grasped where it is, a tracker jump holds the arm still instead of
// moving it to a wrong target, a box pushed out of the arm's reach sends the
// servo back to BASE_APPROACH and is then grasped.
#include <gtest/gtest.h>

#include <cmath>

#include "servo_world.hpp"
#include "vsgrasp/servo/object_follow.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;
using S = servo_status_t;

namespace {

constexpr int64_t kFrame = 66667;  // us, 15 fps

vpHomogeneousMatrix at(double x, double y, double z, double yaw = 0) { return vpHomogeneousMatrix(x, y, z, 0, 0, yaw); }

TEST(ServoObjectFollow, ABoxSlidingAtPushSpeedIsFollowedAndTheFilterSettlesOnIt) {
  ObjectFollow f;
  EXPECT_EQ(f.update(at(0.3, -0.2, 0.1), 0), ObjectFollow::Verdict::Anchored);
  // 4 cm at 0.10 m/s (the simulator's push), then still for a second.
  int64_t t = 0;
  double x = 0.3;
  for (int i = 0; i < 30; ++i) {
    t += kFrame;
    if (x < 0.34) x = std::min(0.34, x + 0.10 * kFrame * 1e-6);
    ASSERT_EQ(f.update(at(x, -0.2, 0.1), t), ObjectFollow::Verdict::Accepted) << "image " << i;
    EXPECT_FALSE(f.contradicted());
  }
  EXPECT_NEAR(f.tMo()[0][3], 0.34, 0.001);
  EXPECT_NEAR(f.tMo()[1][3], -0.2, 1e-9);
  // The filter: a pose 5 mm off for one image moves the followed one by less than 5 mm.
  t += kFrame;
  ASSERT_EQ(f.update(at(0.345, -0.2, 0.1), t), ObjectFollow::Verdict::Accepted);
  EXPECT_GT(f.tMo()[0][3], 0.3401);
  EXPECT_LT(f.tMo()[0][3], 0.344);
}

TEST(ServoObjectFollow, AJumpContradictsAndIsNotUsedUntilItPersists) {
  ObjectFollowOptions o;
  o.reanchor_images = 4;
  ObjectFollow f(o);
  f.update(at(0.3, -0.2, 0.1), 0);
  // 4 cm in one image: beyond 12 mm + 0.15 m/s x 67 ms = 22 mm.
  EXPECT_EQ(f.update(at(0.34, -0.2, 0.1), kFrame), ObjectFollow::Verdict::Contradicted);
  EXPECT_TRUE(f.contradicted());
  EXPECT_NE(f.contradiction().find("contradicts"), std::string::npos) << f.contradiction();
  EXPECT_NEAR(f.tMo()[0][3], 0.3, 1e-12);  // not used
  // Back where it was: accepted again.
  EXPECT_EQ(f.update(at(0.301, -0.2, 0.1), 2 * kFrame), ObjectFollow::Verdict::Accepted);
  EXPECT_FALSE(f.contradicted());
  EXPECT_TRUE(f.contradiction().empty());
  // A rotation jump of 20 deg contradicts too.
  EXPECT_EQ(f.update(at(0.301, -0.2, 0.1, 0.35), 3 * kFrame), ObjectFollow::Verdict::Contradicted);
  // Four contradicting poses in a row that agree among themselves: the box is there now.
  int64_t t = 3 * kFrame;
  ObjectFollow::Verdict v = ObjectFollow::Verdict::Contradicted;
  for (int i = 0; i < 4; ++i) {
    t += kFrame;
    v = f.update(at(0.40, -0.2 + 0.001 * i, 0.1), t);
    if (i < 3) EXPECT_EQ(v, ObjectFollow::Verdict::Contradicted) << i;
  }
  EXPECT_EQ(v, ObjectFollow::Verdict::Reanchored);
  EXPECT_FALSE(f.contradicted());
  EXPECT_NEAR(f.tMo()[0][3], 0.40, 1e-12);
  EXPECT_NEAR(f.tMo()[1][3], -0.197, 1e-12);
}

TEST(ServoObjectFollow, ContradictingPosesThatDisagreeNeverReanchor) {
  ObjectFollow f;
  f.update(at(0.3, -0.2, 0.1), 0);
  for (int i = 1; i <= 20; ++i)  // a tracker flickering between two wrong places
    EXPECT_EQ(f.update(at(0.3 + (i % 2 ? 0.05 : -0.05), -0.2, 0.1), i * kFrame), ObjectFollow::Verdict::Contradicted)
        << i;
  EXPECT_NEAR(f.tMo()[0][3], 0.3, 1e-12);
}

TEST(ServoObjectFollow, TheBoundGrowsWithTheTimeSinceTheLastAcceptedImage) {
  ObjectFollow f;
  f.update(at(0.3, -0.2, 0.1), 0);
  // LOST for a second (no images), then 10 cm further: 12 mm + 0.15 m/s x 1 s = 162 mm.
  EXPECT_EQ(f.update(at(0.4, -0.2, 0.1), 1000000), ObjectFollow::Verdict::Accepted);
  f.clear();
  EXPECT_FALSE(f.anchored());
  EXPECT_EQ(f.update(at(0.9, 0, 0), 1100000), ObjectFollow::Verdict::Anchored);
}

TEST(ServoObjectFollow, OptionsAreChecked) {
  ObjectFollowOptions o;
  EXPECT_NO_THROW(o.validate());
  o.gate_translation = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.reanchor_images = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.max_speed = NAN;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// The machine on the kinematic world, the box moved by the test.
struct Follow {
  test::ServoWorld world;
  std::unique_ptr<ServoStateMachine> sm;
  std::vector<std::string> transitions;
  int commands_on_contradicted = 0;

  explicit Follow(bool latch, ServoConfig cfg = {}) {
    const GraspOffset offset = test::taught_offset_in(world);
    test::ServoWorld fresh;
    fresh.wMo = world.wMo;
    fresh.base << -0.30, 0.12, 0.15;
    world = fresh;
    cfg.latch_object = latch;
    sm = std::make_unique<ServoStateMachine>(test::pepper_model(), cfg, offset);
    servo_control_t c{};
    c.command = servo_control_t::COMMAND_START;
    EXPECT_EQ(sm->on_control(c, world.utime), "");
  }
  // One cycle; `seen` replaces the tracker's object pose (the camera frame).
  // arm_blocked: the arm does not move whatever the law commands (a joint held off its limit).
  bool arm_blocked = false;
  ServoCycle cycle(const vpHomogeneousMatrix* seen = nullptr) {
    sm->on_robot_state(world.state(), world.utime);
    sm->on_object_pose(seen ? world.pose_msg(*seen, "o", true) : world.object_pose(), world.utime);
    sm->on_hand_pose(world.hand_pose(), world.utime);
    ServoCycle cy = sm->step(world.utime, world.utime);
    ServoCommands applied = cy.commands;
    if (arm_blocked) applied.arm.setZero();
    world.apply(applied);
    if (cy.transitioned) transitions.push_back(cy.status.state_name + ": " + cy.status.transition_reason);
    return cy;
  }
  bool run_until(State s, int max_cycles) {
    for (int i = 0; i < max_cycles && sm->state() != s; ++i) cycle();
    return sm->state() == s;
  }
  // Moves the box by (dx, dy) on the table at `speed` (m/s), one step per cycle.
  void push(double dx, double dy, double speed) {
    const double d = std::hypot(dx, dy);
    const int n = static_cast<int>(std::ceil(d / (speed * world.dt)));
    for (int i = 0; i < n; ++i) {
      world.wMo[0][3] += dx / n;
      world.wMo[1][3] += dy / n;
      cycle();
    }
  }
  std::string log() const {
    std::string out;
    for (const auto& t : transitions) out += "  " + t + "\n";
    return out;
  }
};

bool zero(const ServoCommands& c) { return c.arm.isZero() && c.head.isZero() && c.base.isZero(); }

TEST(ServoFollow, ABoxPushedInStage2IsGraspedWhereItIsNotWhereItWas) {
  double miss[2];
  for (int latch = 0; latch < 2; ++latch) {
    Follow f(latch == 1);
    ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << state_name(f.sm->state()) << "\n" << f.log();
    for (int i = 0; i < 5; ++i) f.cycle();
    f.push(0.0, -0.03, 0.10);  // 3 cm to the right, at the simulator's push speed
    ASSERT_TRUE(f.run_until(S::STATE_GRASP, 15 * 60)) << state_name(f.sm->state()) << "\n" << f.log();
    miss[latch] = f.world.grasp_miss();
    if (latch == 0) {
      const FollowCounts& n = f.sm->servo_state().run.follow;
      EXPECT_EQ(n.contradicted, 0u) << f.log();
      EXPECT_EQ(n.bad_pose_commands, 0u);
      EXPECT_EQ(n.reapproaches, 0u) << f.log();
    }
  }
  EXPECT_LT(miss[0], 0.005) << "follow";
  EXPECT_GT(miss[1], 0.02) << "latched";
}

TEST(ServoFollow, ATrackerJumpHoldsTheArmStillAndTheGraspGoesOnWhenItIsGone) {
  Follow f(false);
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << f.log();
  for (int i = 0; i < 3; ++i) f.cycle();
  // Three images with the box seen 4 cm off (the tracker on the hand's outline); the box has not moved.
  for (int i = 0; i < 3; ++i) {
    const vpHomogeneousMatrix wrong = f.world.cMo() * vpHomogeneousMatrix(0.04, 0.0, 0.0, 0, 0, 0);
    const ServoCycle cy = f.cycle(&wrong);
    EXPECT_EQ(cy.status.state, S::STATE_HOLD) << i << ": " << cy.status.transition_reason;
    EXPECT_TRUE(zero(cy.commands)) << i;
    EXPECT_NE(cy.status.transition_reason.find("contradicts"), std::string::npos) << cy.status.transition_reason;
  }
  EXPECT_EQ(f.sm->servo_state().hold.resume, S::STATE_ARM_SERVO);
  // The tracker back on the box: ARM_SERVO resumes, and the grasp lands on the box.
  EXPECT_EQ(f.cycle().status.state, S::STATE_ARM_SERVO);
  ASSERT_TRUE(f.run_until(S::STATE_GRASP, 15 * 60)) << f.log();
  EXPECT_LT(f.world.grasp_miss(), 0.005);
  const FollowCounts& n = f.sm->servo_state().run.follow;
  EXPECT_EQ(n.contradicted, 3u);
  EXPECT_EQ(n.held_cycles, 3u);
  EXPECT_EQ(n.reanchors, 0u);
  EXPECT_EQ(n.bad_pose_commands, 0u);
}

TEST(ServoFollow, ALostObjectInStage2HoldsInFollowModeAndNothingMovesOnIt) {
  Follow f(false);
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << f.log();
  tracked_pose_t lost = f.world.object_pose();
  lost.status = tracked_pose_t::STATUS_LOST;
  lost.pose = identity_pose();
  for (int i = 0; i < 4; ++i) {
    lost.utime = lost.source_utime = f.world.utime;
    f.sm->on_robot_state(f.world.state(), f.world.utime);
    f.sm->on_object_pose(lost, f.world.utime);
    f.sm->on_hand_pose(f.world.hand_pose(), f.world.utime);
    const ServoCycle cy = f.sm->step(f.world.utime, f.world.utime);
    f.world.apply(cy.commands);
    EXPECT_EQ(cy.status.state, S::STATE_HOLD);
    EXPECT_TRUE(zero(cy.commands));
  }
  ASSERT_TRUE(f.run_until(S::STATE_DONE, 15 * 90)) << f.log();
  EXPECT_EQ(f.sm->servo_state().run.follow.bad_pose_commands, 0u);
}

TEST(ServoFollow, ABoxPushedOutOfTheArmsReachIsApproachedAgainAndGrasped) {
  Follow f(false);
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << f.log();
  for (int i = 0; i < 3; ++i) f.cycle();
  // 15 cm away from the robot, at push speed: beyond the arm's reach from where the base stands.
  bool reapproach = false;
  const double dx = 0.15 * std::cos(f.world.base[2]), dy = 0.15 * std::sin(f.world.base[2]);
  const int n = static_cast<int>(std::ceil(0.15 / (0.10 * f.world.dt)));
  double z0 = NAN;  // the hand's height when the re-approach begins
  Eigen::Vector3d base0 = f.world.base;
  for (int i = 0; i < n; ++i) {
    f.world.wMo[0][3] += dx / n;
    f.world.wMo[1][3] += dy / n;
    base0 = f.world.base;
    z0 = f.world.wMh()[2][3];
    reapproach = reapproach || f.cycle().status.state == S::STATE_BASE_APPROACH;
  }
  for (int i = 0; i < 15 * 5 && !reapproach; ++i) {
    base0 = f.world.base;
    z0 = f.world.wMh()[2][3];
    reapproach = f.cycle().status.state == S::STATE_BASE_APPROACH;
  }
  ASSERT_TRUE(reapproach) << state_name(f.sm->state()) << "\n" << f.log();
  EXPECT_NE(f.transitions.back().find("re-approach"), std::string::npos) << f.log();
  // The retreat: the base still until the hand has risen from over the box.
  double highest = f.world.wMh()[2][3];
  bool base_moved = false;
  for (int i = 0; i < 15 * 10 && !base_moved; ++i) {
    f.cycle();
    base_moved = (f.world.base - base0).norm() > 1e-9;
    if (!base_moved) highest = std::max(highest, f.world.wMh()[2][3]);
  }
  EXPECT_TRUE(base_moved) << f.log();
  EXPECT_GT(highest, z0 + 0.06) << f.log();
  ASSERT_TRUE(f.run_until(S::STATE_DONE, 15 * 120)) << state_name(f.sm->state()) << "\n" << f.log();
  EXPECT_TRUE(f.world.grasped);
  EXPECT_EQ(f.sm->servo_state().run.follow.reapproaches, 1u);
  EXPECT_EQ(f.sm->servo_state().run.follow.bad_pose_commands, 0u);
}

TEST(ServoFollow, ABoxPushedUnderTheDescendingHandRestartsTheDescentFromAbove) {
  Follow f(false);
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << f.log();
  for (int i = 0; i < 15 * 30 && f.sm->servo_state().phase() != Phase::Descent; ++i) f.cycle();
  ASSERT_EQ(f.sm->servo_state().phase(), Phase::Descent) << f.log();
  for (int i = 0; i < 5; ++i) f.cycle();
  const double z_push = f.world.wMh()[2][3];
  f.push(-0.03, 0.0, 0.10);  // 3 cm towards the robot, under the hand
  // The descent starts again from above: the hand rises before it comes down on the box where it is.
  double highest = f.world.wMh()[2][3];
  for (int i = 0; i < 15 * 3 && f.sm->state() == S::STATE_ARM_SERVO; ++i) {
    f.cycle();
    highest = std::max(highest, f.world.wMh()[2][3]);
  }
  EXPECT_GE(f.sm->servo_state().run.follow.redescents, 1u) << f.log();
  EXPECT_GT(highest, z_push + 0.01) << f.log();
  ASSERT_TRUE(f.run_until(S::STATE_GRASP, 15 * 60)) << state_name(f.sm->state()) << "\n" << f.log();
  EXPECT_LT(f.world.grasp_miss(), 0.005);
  EXPECT_EQ(f.sm->servo_state().run.follow.bad_pose_commands, 0u);
}

TEST(ServoFollow, AnUndisturbedGraspNeverRestartsItsDescent) {
  Follow f(false);
  ASSERT_TRUE(f.run_until(S::STATE_GRASP, 15 * 120)) << state_name(f.sm->state()) << "\n" << f.log();
  EXPECT_EQ(f.sm->servo_state().run.follow.redescents, 0u) << f.log();
  EXPECT_EQ(f.sm->servo_state().run.follow.contradicted, 0u) << f.log();
}

TEST(ServoFollow, ADepthErrorOfTheTrackerIsTakenBackOntoTheTable) {
  // From ARM_SERVO on, every image places the box 2.5 cm too far along the
  // camera's ray (the model-based tracker's error after a push): the followed
  // object, put back at the look's height along that ray, is where the box is.
  Follow f(false);
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << f.log();
  for (int i = 0; i < 15 * 60 && f.sm->state() != S::STATE_GRASP; ++i) {
    vpHomogeneousMatrix seen = f.world.cMo();
    const double r = seen.getTranslationVector().frobeniusNorm();
    for (int k = 0; k < 3; ++k) seen[k][3] *= 1.0 + 0.025 / r;
    f.cycle(&seen);
  }
  ASSERT_EQ(f.sm->state(), S::STATE_GRASP) << f.log();
  EXPECT_LT(f.world.grasp_miss(), 0.005);
}

TEST(ServoFollow, ATrackerJumpInStage1HoldsTheBaseInFollowModeOnly) {
  for (int latch = 0; latch < 2; ++latch) {
    Follow f(latch == 1);
    ASSERT_TRUE(f.run_until(S::STATE_BASE_APPROACH, 15 * 30)) << f.log();
    for (int i = 0; i < 5; ++i) f.cycle();
    ASSERT_EQ(f.sm->state(), S::STATE_BASE_APPROACH) << f.log();
    // Three images with the box seen 6 cm off; it has not moved.
    for (int i = 0; i < 3; ++i) {
      const vpHomogeneousMatrix wrong = f.world.cMo() * vpHomogeneousMatrix(0.06, 0.0, 0.0, 0, 0, 0);
      const ServoCycle cy = f.cycle(&wrong);
      if (latch == 0) {
        EXPECT_EQ(cy.status.state, S::STATE_HOLD) << i << ": " << cy.status.transition_reason;
        EXPECT_TRUE(zero(cy.commands)) << i;
        EXPECT_NE(cy.status.transition_reason.find("contradicts"), std::string::npos) << cy.status.transition_reason;
      } else {
        EXPECT_EQ(cy.status.state, S::STATE_BASE_APPROACH) << "latched: stage 1 as before";
      }
    }
    if (latch == 0) {
      EXPECT_EQ(f.sm->servo_state().hold.resume, S::STATE_BASE_APPROACH);
      EXPECT_EQ(f.cycle().status.state, S::STATE_BASE_APPROACH) << "the tracker back on the box";
      EXPECT_EQ(f.sm->servo_state().run.follow.held_cycles, 3u);
      EXPECT_EQ(f.sm->servo_state().run.follow.reanchors, 0u);
    }
    ASSERT_TRUE(f.run_until(S::STATE_DONE, 15 * 120)) << state_name(f.sm->state()) << "\n" << f.log();
    EXPECT_TRUE(f.world.grasped);
    EXPECT_EQ(f.sm->servo_state().run.follow.bad_pose_commands, 0u);
  }
}

TEST(ServoFollow, ABoxPushedInStage1IsFollowedWithoutHold) {
  Follow f(false);
  ASSERT_TRUE(f.run_until(S::STATE_BASE_APPROACH, 15 * 30)) << f.log();
  for (int i = 0; i < 3; ++i) f.cycle();
  f.push(0.02, -0.02, 0.10);
  ASSERT_TRUE(f.run_until(S::STATE_DONE, 15 * 120)) << state_name(f.sm->state()) << "\n" << f.log();
  EXPECT_TRUE(f.world.grasped);
  EXPECT_EQ(f.sm->servo_state().run.follow.contradicted, 0u) << f.log();
}

}  // namespace

// An Approach whose law gets no motion (the arm blocked: in the simulator,
// RShoulderRoll held in the joint-limit avoidance's zone after a push towards
// the body) stops within about approach_stall_time, not at ARM_SERVO's 60 s
// time-out: a re-approach when the followed box has moved since the look,
// FAILED with the reason when nothing can be gained (the box latched, or
// where it was looked at).
TEST(ServoFollow, AnApproachWithoutProgressIsApproachedAgainOrFailsAtOnce) {
  const ServoConfig k;
  for (int which = 0; which < 3; ++which) {
    const bool latch = which == 0, pushed = which == 2;
    Follow f(latch);
    ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << which << "\n" << f.log();
    ASSERT_EQ(f.sm->servo_state().phase(), Phase::Approach);
    f.cycle();
    f.arm_blocked = true;
    const int64_t t0 = f.world.utime;
    if (pushed) f.push(0.0, 0.02, 0.10);  // 2 cm towards the body: within the arm's reach
    ServoCycle cy = f.cycle();
    for (int i = 0; i < 15 * 10 && f.sm->state() == S::STATE_ARM_SERVO; ++i) cy = f.cycle();
    const double t = static_cast<double>(f.world.utime - t0) * 1e-6;
    EXPECT_GT(t, k.approach_stall_time - 0.1) << which << "\n" << f.log();
    EXPECT_LT(t, k.approach_stall_time + 2.5) << which << "\n" << f.log();
    EXPECT_TRUE(zero(cy.commands)) << which;
    const std::string& last = f.transitions.back();
    EXPECT_NE(last.find("no progress in Approach"), std::string::npos) << which << "\n" << f.log();
    EXPECT_NE(last.find("deg from its limit"), std::string::npos) << last;
    if (!pushed) {
      EXPECT_EQ(f.sm->state(), S::STATE_FAILED) << which << "\n" << f.log();
      EXPECT_NE(last.find(latch ? "latched" : "since the look"), std::string::npos) << last;
      EXPECT_NE(f.sm->servo_state().failure_reason.find("no progress in Approach"), std::string::npos);
      continue;
    }
    ASSERT_EQ(f.sm->state(), S::STATE_BASE_APPROACH) << f.log();
    EXPECT_NE(last.find("re-approach 1"), std::string::npos) << last;
    // The arm free again: the re-approach grasps the box where it is.
    f.arm_blocked = false;
    ASSERT_TRUE(f.run_until(S::STATE_DONE, 15 * 120)) << state_name(f.sm->state()) << "\n" << f.log();
    EXPECT_TRUE(f.world.grasped);
    EXPECT_EQ(f.sm->servo_state().run.follow.reapproaches, 1u);
  }
}
