// The servo's state machine on the kinematic world: a whole grasp, HOLD on
// LOST and stale inputs within one cycle and resume, safe stops on every
// failure path, refusal of malformed and contradictory inputs, teach mode.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "servo_world.hpp"
#include "vsgrasp/files/config.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;
using S = servo_status_t;

namespace {

struct Fixture {
  test::ServoWorld world;
  GraspOffset offset;
  std::unique_ptr<ServoStateMachine> sm;
  std::vector<std::string> transitions;

  explicit Fixture(ServoMode mode = ServoMode::Pbvs, ServoConfig cfg = {}) {
    offset = test::taught_offset_in(world);
    // The robot starts 0.3 m back and 0.15 m left of the taught pose, turned a little; the arm at rest.
    test::ServoWorld fresh;
    fresh.wMo = world.wMo;
    fresh.base << -0.30, 0.12, 0.15;
    world = fresh;
    cfg.mode = mode;
    sm = std::make_unique<ServoStateMachine>(test::pepper_model(), cfg, offset);
  }
  void start() {
    servo_control_t c{};
    c.command = servo_control_t::COMMAND_START;
    ASSERT_EQ(sm->on_control(c, world.utime), "");
  }
  ServoCycle cycle(bool object = true, bool hand = true) {
    ServoCycle cy = world.cycle(*sm, object, hand);
    if (cy.transitioned) transitions.push_back(cy.status.state_name + ": " + cy.status.transition_reason);
    return cy;
  }
  // Cycles until the state is `s` (true) or max cycles pass (false).
  bool run_until(State s, int max_cycles) {
    for (int i = 0; i < max_cycles; ++i) {
      if (sm->state() == s) return true;
      cycle();
    }
    return sm->state() == s;
  }
  // Cycles in ARM_SERVO until its Descent has the hand within `below` (m) of
  // its target and more than `above` (m) over it, or max_cycles pass; the last cycle.
  ServoCycle descend_until(double below, double above, int max_cycles) {
    ServoCycle cy = cycle();
    for (int i = 0; i < max_cycles && sm->state() == S::STATE_ARM_SERVO &&
                    !(sm->servo_state().phase() == Phase::Descent && cy.status.error_translation < below &&
                      cy.status.error[2] > above);
         ++i)
      cy = cycle();
    return cy;
  }
  std::string log() const {
    std::string out;
    for (const auto& t : transitions) out += "  " + t + "\n";
    return out;
  }
};

bool zero(const ServoCommands& c) { return c.arm.isZero() && c.head.isZero() && c.base.isZero(); }

}  // namespace

TEST(ServoStateMachine, WholeGraspInTheKinematicWorld) {
  Fixture f;
  f.world.arm_offset << 0.035, -0.035, 0.035, -0.035, 0.035;  // 2 deg
  f.world.head_offset << 0.035, -0.035;
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_DONE, 15 * 120)) << "stuck in " << state_name(f.sm->state()) << "\n" << f.log();
  EXPECT_TRUE(f.world.grasped);
  EXPECT_LT(f.world.grasp_miss(), 0.02);
  // Every stage visited in order.
  std::vector<std::string> order = {"ACQUIRE", "BASE_APPROACH", "ARM_PREPARE", "ARM_SERVO", "GRASP", "LIFT", "DONE"};
  std::size_t k = 0;
  for (const auto& t : f.transitions)
    if (k < order.size() && t.rfind(order[k], 0) == 0) ++k;
  EXPECT_EQ(k, order.size()) << f.log();
}

TEST(ServoStateMachine, OpenLoopMissesWithOffsetsThatPbvsAbsorbs) {
  // 2 deg on every joint: the open-loop grasp lands off the box; PBVS does not.
  double miss[2];
  for (int m = 0; m < 2; ++m) {
    Fixture f(m == 0 ? ServoMode::OpenLoop : ServoMode::Pbvs);
    f.world.arm_offset << 0.035, 0.035, -0.035, 0.035, 0.035;
    f.world.head_offset << -0.035, 0.035;
    f.start();
    ASSERT_TRUE(f.run_until(S::STATE_GRASP, 15 * 120)) << state_name(f.sm->state()) << "\n" << f.log();
    miss[m] = f.world.grasp_miss();
  }
  EXPECT_GT(miss[0], 0.01) << "open-loop miss " << miss[0];
  Fixture f(ServoMode::OpenLoop);
  f.start();
  EXPECT_EQ(f.cycle().status.mode, "open-loop");
  EXPECT_LT(miss[1], 0.005) << "PBVS miss " << miss[1];
}

TEST(ServoStateMachine, EveryStartSearchesFromTheCentre) {
  // ACQUIRE's scratch is made afresh by START: the head search starts at its
  // first look direction (straight ahead at the search pitch) wherever the
  // last grasp's search had got to.
  Fixture f;
  const ServoConfig& k = f.sm->config();
  f.start();
  ServoCycle cy = f.cycle(false, false);  // no object pose: search
  ASSERT_EQ(cy.status.state, S::STATE_ACQUIRE);
  EXPECT_DOUBLE_EQ(cy.commands.head[0], 0.0);
  EXPECT_LT(cy.commands.head[1], 0.0) << "the head pitches up to the search pitch";
  for (int i = 0; i < 15 * 20 && cy.commands.head[0] <= 0; ++i) cy = f.cycle(false, false);
  ASSERT_GT(cy.commands.head[0], 0.0) << "the search never went on to its next direction";
  servo_control_t c{};
  c.command = servo_control_t::COMMAND_STOP;
  ASSERT_EQ(f.sm->on_control(c, f.world.utime), "");
  c.command = servo_control_t::COMMAND_RESET;
  ASSERT_EQ(f.sm->on_control(c, f.world.utime), "");
  f.start();
  cy = f.cycle(false, false);
  ASSERT_EQ(cy.status.state, S::STATE_ACQUIRE);
  EXPECT_LT(cy.commands.head[0], 0.0) << "back towards the centre";
  EXPECT_LE(std::abs(cy.commands.head[0]), k.search_head_speed + 1e-12);
}

TEST(ServoStateMachine, HoldKeepsTheStagesPhaseAndAResumeGoesOnFromIt) {
  Fixture f;
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_ARM_PREPARE, 15 * 60)) << f.log();
  for (int i = 0; i < 15 * 20 && f.sm->servo_state().phase() != Phase::Rise; ++i) f.cycle();
  ASSERT_EQ(f.sm->servo_state().phase(), Phase::Rise) << f.log();
  ASSERT_TRUE(f.sm->servo_state().run.plan.has_value());
  // The robot state goes stale: HOLD, with ARM_PREPARE's scratch kept.
  ServoCycle cy = f.sm->step(f.world.utime, f.world.utime);
  for (int i = 0; i < 10 && cy.status.state != S::STATE_HOLD; ++i) {
    f.world.apply(cy.commands);
    cy = f.sm->step(f.world.utime, f.world.utime);
  }
  f.world.apply(cy.commands);
  ASSERT_EQ(cy.status.state, S::STATE_HOLD) << f.log();
  EXPECT_EQ(cy.status.stage, S::STAGE_ARM);
  EXPECT_EQ(f.sm->servo_state().hold.resume, S::STATE_ARM_PREPARE);
  EXPECT_EQ(f.sm->servo_state().phase(), Phase::Rise);
  // Back: ARM_PREPARE goes on rising, not from the head move again.
  cy = f.cycle();
  EXPECT_EQ(cy.status.state, S::STATE_ARM_PREPARE) << cy.status.transition_reason;
  EXPECT_NE(f.sm->servo_state().phase(), Phase::HeadToTaught);
  EXPECT_NE(f.sm->servo_state().phase(), Phase::Look);
  EXPECT_TRUE(f.run_until(S::STATE_DONE, 15 * 90)) << f.log();
}

TEST(ServoStateMachine, LostObjectHoldsWithinOneCycleAndResumes) {
  Fixture f;
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_BASE_APPROACH, 300)) << f.log();
  for (int i = 0; i < 5; ++i) f.cycle();
  ASSERT_EQ(f.sm->state(), S::STATE_BASE_APPROACH);
  // The object tracker reports LOST: the very same cycle commands zero.
  tracked_pose_t lost = f.world.object_pose();
  lost.status = tracked_pose_t::STATUS_LOST;
  lost.reason = "test: lighting";
  lost.pose = identity_pose();
  f.sm->on_robot_state(f.world.state(), f.world.utime);
  ASSERT_EQ(f.sm->on_object_pose(lost, f.world.utime), "");
  ServoCycle cy = f.sm->step(f.world.utime, f.world.utime);
  f.world.apply(cy.commands);
  EXPECT_EQ(cy.status.state, S::STATE_HOLD);
  EXPECT_TRUE(zero(cy.commands));
  EXPECT_NE(cy.status.transition_reason.find("LOST"), std::string::npos) << cy.status.transition_reason;
  // Back: resumes the stage it left.
  cy = f.cycle();
  EXPECT_EQ(cy.status.state, S::STATE_BASE_APPROACH) << cy.status.transition_reason;
}

TEST(ServoStateMachine, StaleInputsHoldThenGiveUp) {
  ServoConfig cfg;
  cfg.hold_timeout = 1.0;
  Fixture f(ServoMode::Pbvs, cfg);
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_BASE_APPROACH, 300));
  // The object tracker stops publishing: within 0.2 s the object is stale.
  int cycles_to_hold = 0;
  while (f.sm->state() != S::STATE_HOLD && cycles_to_hold < 20) {
    const ServoCycle cy = f.cycle(false, true);
    ++cycles_to_hold;
    if (cy.status.state == S::STATE_HOLD) {
      EXPECT_TRUE(zero(cy.commands));
    }
  }
  EXPECT_LE(cycles_to_hold, 4);  // 0.2 s at 15 Hz: the first cycle past the bound
  EXPECT_NE(f.transitions.back().find("stale"), std::string::npos) << f.log();
  // Stale robot state as well, then the time-out: FAILED, a safe stop with the reason.
  for (int i = 0; i < 30 && f.sm->state() == S::STATE_HOLD; ++i) {
    ServoCycle cy = f.sm->step(f.world.utime, f.world.utime);
    EXPECT_TRUE(zero(cy.commands));
    f.world.apply(cy.commands);
  }
  EXPECT_EQ(f.sm->state(), S::STATE_FAILED);
  const ServoCycle last = f.cycle();
  EXPECT_TRUE(zero(last.commands));
  EXPECT_NE(last.status.failure_reason.find("gave up"), std::string::npos) << last.status.failure_reason;
}

TEST(ServoStateMachine, LostHandInArmServoHoldsAndResumes) {
  Fixture f;
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << state_name(f.sm->state()) << "\n" << f.log();
  for (int i = 0; i < 3; ++i) f.cycle();
  tracked_pose_t lost = f.world.hand_pose();
  lost.status = tracked_pose_t::STATUS_LOST;
  lost.pose = identity_pose();
  f.sm->on_robot_state(f.world.state(), f.world.utime);
  f.sm->on_object_pose(f.world.object_pose(), f.world.utime);
  f.sm->on_hand_pose(lost, f.world.utime);
  ServoCycle cy = f.sm->step(f.world.utime, f.world.utime);
  f.world.apply(cy.commands);
  EXPECT_EQ(cy.status.state, S::STATE_HOLD);
  EXPECT_TRUE(zero(cy.commands));
  EXPECT_EQ(f.cycle().status.state, S::STATE_ARM_SERVO);
  EXPECT_TRUE(f.run_until(S::STATE_DONE, 15 * 60)) << f.log();
}

// The kinematic world has no box top to rest on, so a "resting on the
// object's top" grasp there is a false contact. Time in HOLD (the hand pose
// stale, as a loaded machine makes it) and cycles without a new hand image are
// no evidence of a stalled descent: after a resume the descent goes on and
// ends converged.
TEST(ServoStateMachine, HoldInTheDescentIsNotAContact) {
  Fixture f;
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << state_name(f.sm->state()) << "\n" << f.log();
  ServoCycle cy = f.descend_until(0.010, 0.001, 15 * 30);
  ASSERT_EQ(f.sm->state(), S::STATE_ARM_SERVO) << f.log();
  ASSERT_EQ(f.sm->servo_state().phase(), Phase::Descent) << f.log();
  // The arm stops (the robot's watchdog: the commands came late), then the
  // hand pose stops coming: HOLD for 0.8 s with the hand where it was.
  for (int i = 0; i < 14; ++i) {
    f.sm->on_robot_state(f.world.state(), f.world.utime);
    f.sm->on_object_pose(f.world.object_pose(), f.world.utime);
    if (i < 2) f.sm->on_hand_pose(f.world.hand_pose(), f.world.utime);
    cy = f.sm->step(f.world.utime, f.world.utime);
    if (cy.transitioned) f.transitions.push_back(cy.status.state_name + ": " + cy.status.transition_reason);
    f.world.apply(ServoCommands{});
  }
  EXPECT_EQ(f.sm->servo_state().hold.resume, S::STATE_ARM_SERVO) << f.log();
  ASSERT_TRUE(f.run_until(S::STATE_GRASP, 15 * 30)) << f.log();
  EXPECT_EQ(f.transitions.back().find("resting"), std::string::npos) << f.log();
  EXPECT_NE(f.transitions.back().find("stage 2 converged"), std::string::npos) << f.log();
}

// The paper's gains (l0 0.06, l0' 3, linf 0.1) descend at about 1 mm/s at
// 12 mm of error: slower than descent_progress (0.5 mm) per contact_time
// (0.4 s). That steady descent is not the palm resting on the box; an arm
// that the law commands down and that does not move is, once the law has
// commanded stall_margin times descent_progress in vain. Without that
// margin (stall_margin 0: contact_time alone) the slow descent reads as a
// contact 12 mm above its target.
TEST(ServoStateMachine, ASlowLawDescendingSteadilyIsNotAContactAndABlockedOneIs) {
  for (const double margin : {0.0, ServoConfig{}.stall_margin}) {
    SCOPED_TRACE("stall_margin " + std::to_string(margin));
    ServoConfig cfg;
    cfg.arm_gain = AdaptiveGainParams{0.06, 0.1, 3.0};
    cfg.handover_distance = 0;   // ARM_PREPARE's moves to the pre-grasp pose: a short Approach
    cfg.approach_height = 0.02;  // a short descent to 12 mm
    cfg.arm_timeout = 200;
    cfg.stall_margin = margin;
    Fixture f(ServoMode::Pbvs, cfg);
    f.start();
    ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << state_name(f.sm->state()) << "\n" << f.log();
    ServoCycle cy = f.descend_until(0.0125, 0.005, 15 * 120);
    ASSERT_EQ(f.sm->servo_state().phase(), Phase::Descent) << f.log();
    ASSERT_GT(cy.status.error[2], 0.005) << "the hand above its target";
    ASSERT_LT(cy.status.gain, 0.1) << "the paper's gain";
    // The free descent from 12.5 mm to 6 mm takes about 8 s, within stall_translation from 12 mm.
    const int64_t t0 = f.world.utime;
    for (int i = 0; i < 15 * 30 && f.sm->state() == S::STATE_ARM_SERVO && cy.status.error_translation > 0.006; ++i)
      cy = f.cycle();
    if (margin == 0) {
      EXPECT_EQ(f.sm->state(), S::STATE_GRASP) << f.log();
      EXPECT_NE(f.transitions.back().find("resting on the object's top"), std::string::npos) << f.log();
      EXPECT_GT(cy.status.error_translation, 0.010) << f.log();
      continue;
    }
    EXPECT_EQ(f.sm->state(), S::STATE_ARM_SERVO) << f.log();
    EXPECT_LE(cy.status.error_translation, 0.006) << f.log();
    EXPECT_GT(static_cast<double>(f.world.utime - t0) * 1e-6, 3.0) << "a slow law";
    ASSERT_EQ(f.sm->servo_state().phase(), Phase::Descent) << f.log();
    // The arm blocked (the palm on the box's top): the law commands descent, none comes.
    const int64_t blocked = f.world.utime;
    for (int i = 0; i < 15 * 20 && f.sm->state() == S::STATE_ARM_SERVO; ++i) {
      f.sm->on_robot_state(f.world.state(), f.world.utime);
      f.sm->on_object_pose(f.world.object_pose(), f.world.utime);
      f.sm->on_hand_pose(f.world.hand_pose(), f.world.utime);
      cy = f.sm->step(f.world.utime, f.world.utime);
      if (cy.transitioned) f.transitions.push_back(cy.status.state_name + ": " + cy.status.transition_reason);
      ServoCommands stopped = cy.commands;
      stopped.arm.setZero();
      f.world.apply(stopped);
    }
    ASSERT_EQ(f.sm->state(), S::STATE_GRASP) << f.log();
    EXPECT_NE(f.transitions.back().find("resting on the object's top"), std::string::npos) << f.log();
    // At 6 mm and lambda 0.075 the law needs about 1.2 s per descent_progress:
    // the contact is read after stall_margin of them (3.5 s), not after
    // contact_time; GRASP follows once aligned (or after contact_settle_time).
    const double to_grasp = static_cast<double>(f.world.utime - blocked) * 1e-6;
    EXPECT_GT(to_grasp, 2.5) << f.log();
    EXPECT_LT(to_grasp, 3.5 + cfg.contact_settle_time + 1.0) << f.log();
  }
}

// The kinematic world with the servo's own schedule: an arm blocked in the
// descent reads as a contact within contact_time, as before the slow law's
// rule (the window the law needs is far shorter there).
TEST(ServoStateMachine, TheServosScheduleReadsABlockedDescentAsAContactAtOnce) {
  Fixture f;
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << state_name(f.sm->state()) << "\n" << f.log();
  ServoCycle cy = f.descend_until(0.008, 0.003, 15 * 30);
  ASSERT_EQ(f.sm->servo_state().phase(), Phase::Descent) << f.log();
  const int64_t blocked = f.world.utime;
  int64_t contact = 0;
  for (int i = 0; i < 15 * 5 && f.sm->state() == S::STATE_ARM_SERVO; ++i) {
    f.sm->on_robot_state(f.world.state(), f.world.utime);
    f.sm->on_object_pose(f.world.object_pose(), f.world.utime);
    f.sm->on_hand_pose(f.world.hand_pose(), f.world.utime);
    cy = f.sm->step(f.world.utime, f.world.utime);
    if (cy.transitioned) f.transitions.push_back(cy.status.state_name + ": " + cy.status.transition_reason);
    if (contact == 0 && std::get<ArmServoScratch>(f.sm->servo_state().scratch).contact_since != 0) contact = f.world.utime;
    ServoCommands stopped = cy.commands;
    stopped.arm.setZero();
    f.world.apply(stopped);
  }
  ASSERT_NE(contact, 0) << f.log();
  const double to_contact = static_cast<double>(contact - blocked) * 1e-6;
  EXPECT_GT(to_contact, ServoConfig{}.contact_time - 0.1) << f.log();
  EXPECT_LT(to_contact, ServoConfig{}.contact_time + 0.15) << f.log();
}

TEST(ServoStateMachine, EveryFailurePathEndsInASafeStop) {
  // STOP and ABORT from any running state; per-state time-out; missing grasp offset.
  for (int which = 0; which < 3; ++which) {
    ServoConfig cfg;
    cfg.base_timeout = 1.0;
    Fixture f(ServoMode::Pbvs, cfg);
    f.start();
    ASSERT_TRUE(f.run_until(S::STATE_BASE_APPROACH, 300));
    f.cycle();
    if (which < 2) {
      servo_control_t c{};
      c.command = which == 0 ? servo_control_t::COMMAND_STOP : servo_control_t::COMMAND_ABORT;
      ASSERT_EQ(f.sm->on_control(c, f.world.utime), "");
    } else {
      for (int i = 0; i < 40 && f.sm->state() == S::STATE_BASE_APPROACH; ++i) f.cycle();
    }
    const ServoCycle cy = f.cycle();
    EXPECT_EQ(cy.status.state, which == 0 ? S::STATE_STOPPED : S::STATE_FAILED) << which << "\n" << f.log();
    EXPECT_TRUE(zero(cy.commands));
    EXPECT_FALSE(cy.status.failure_reason.empty());
  }
  ServoStateMachine no_offset(test::pepper_model(), ServoConfig{}, std::nullopt);
  servo_control_t c{};
  c.command = servo_control_t::COMMAND_START;
  no_offset.on_control(c, 1);
  EXPECT_EQ(no_offset.state(), S::STATE_FAILED);
}

TEST(ServoStateMachine, JointLimitDangerStops) {
  ServoConfig cfg;
  cfg.joint_danger_margin = 1.0;  // any arm joint within 1 rad of a limit is "danger"
  Fixture f(ServoMode::Pbvs, cfg);
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_FAILED, 15 * 90)) << f.log();
  EXPECT_NE(f.transitions.back().find("joint-limit"), std::string::npos) << f.log();
}

TEST(ServoStateMachine, RefusesMalformedAndContradictoryInputs) {
  Fixture f;
  auto visible = [&] {
    tracked_pose_t m = f.world.pose_msg(f.world.cMo(), "o", true);
    return m;
  };
  tracked_pose_t p = visible();
  p.pose.translation[0] = NAN;
  EXPECT_NE(f.sm->on_object_pose(p, f.world.utime), "");
  p = visible();
  p.pose.quaternion[0] = 3.0;
  EXPECT_NE(f.sm->on_object_pose(p, f.world.utime), "");
  p = f.world.object_pose();
  p.child_frame = "h";
  EXPECT_NE(f.sm->on_object_pose(p, f.world.utime), "");
  p = f.world.object_pose();
  p.status = 7;
  EXPECT_NE(f.sm->on_object_pose(p, f.world.utime), "");
  joint_state_t s = f.world.state();
  s.name[0] = "LeftToe";
  EXPECT_NE(f.sm->on_robot_state(s, f.world.utime), "");
  s = f.world.state();
  s.position[2] = INFINITY;
  EXPECT_NE(f.sm->on_robot_state(s, f.world.utime), "");
  s = f.world.state();
  s.num_joints += 1;
  EXPECT_NE(f.sm->on_robot_state(s, f.world.utime), "");
  EXPECT_EQ(f.sm->refusals().object, 4u);
  EXPECT_EQ(f.sm->refusals().robot, 3u);
  servo_control_t c{};
  c.command = servo_control_t::COMMAND_SET_GAIN;
  c.arm_gain[0] = 0.1;
  c.arm_gain[1] = -0.5;  // a negative linf
  c.arm_gain[2] = 3;
  c.base_gain[0] = 0.6;
  c.base_gain[1] = 0.07;
  c.base_gain[2] = 3;
  EXPECT_NE(f.sm->on_control(c, 1), "");
  c.command = 42;
  EXPECT_NE(f.sm->on_control(c, 1), "");

  // A hand pose from an image older than the object pose by more than the
  // bound: not used together; ARM_SERVO holds.
  f.start();
  ASSERT_TRUE(f.run_until(S::STATE_ARM_SERVO, 15 * 90)) << f.log();
  f.cycle();
  const tracked_pose_t old_hand = f.world.hand_pose();
  for (int i = 0; i < 2; ++i) f.world.apply(ServoCommands{});  // 2 frames = 133 ms later
  f.sm->on_robot_state(f.world.state(), f.world.utime);
  f.sm->on_object_pose(f.world.object_pose(), f.world.utime);
  f.sm->on_hand_pose(old_hand, f.world.utime);
  const ServoCycle cy = f.sm->step(f.world.utime, f.world.utime);
  EXPECT_EQ(cy.status.state, S::STATE_HOLD);
  EXPECT_TRUE(zero(cy.commands));
  EXPECT_NE(cy.status.transition_reason.find("apart"), std::string::npos) << cy.status.transition_reason;
  // The same message again is not newer than the last hand pose: refused outright.
  EXPECT_NE(f.sm->on_hand_pose(old_hand, f.world.utime), "");
}

TEST(ServoStateMachine, TeachSavesTheGraspOffsetAndItLoadsBack) {
  test::ServoWorld w;
  const GraspOffset expected = test::taught_offset_in(w);
  char dir[] = "/tmp/vsgrasp-teach-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string file = std::string(dir) + "/grasp_offset.yaml";
  ServoConfig config;
  config.grasp_offset_file = file;  // a teach writes here ("" teach_file) or beside it
  ServoStateMachine sm(test::pepper_model(), config, std::nullopt);
  servo_control_t c{};
  c.command = servo_control_t::COMMAND_TEACH;
  ASSERT_EQ(sm.on_control(c, w.utime), "");
  w.cycle(sm);
  ASSERT_TRUE(sm.grasp_offset().has_value()) << sm.teach_result();
  const GraspOffset g = load_grasp_offset(file);
  EXPECT_LT(translation_distance(g.oMh_star, expected.oMh_star), 1e-6);
  EXPECT_LT(rotation_distance(g.oMh_star, expected.oMh_star), 1e-6);
  EXPECT_LT(translation_distance(g.cMdBox, expected.cMdBox), 1e-6);
  EXPECT_NEAR(g.head_yaw, -0.55, 1e-9);
  // Broken files: the file and the line in the error.
  std::ofstream(file) << "oMh: {t: [0, 0], thetau: [0, 0, 0]}\ncMdBox: {t: [0,0,0.5], thetau: [0,0,0]}\nhead: {HeadYaw: 0, HeadPitch: 0}\n";
  try {
    load_grasp_offset(file);
    FAIL() << "a 2-number translation was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(file + ":1"), std::string::npos) << e.what();
  }
  std::ofstream(file) << "oMh: {t: [0, 0, 0], thetau: [0, 0, 0]}\nbogus: 1\n";
  EXPECT_THROW(load_grasp_offset(file), ConfigError);
  std::remove(file.c_str());
  rmdir(dir);
}

TEST(ServoConfig, FileOverridesAndErrorsNameTheLine) {
  char path[] = "/tmp/vsgrasp-servo-cfg-XXXXXX.yaml";
  int fd = mkstemps(path, 5);
  ASSERT_GE(fd, 0);
  close(fd);
  std::ofstream(path) << "arm_gain: [0.7, 0.08, 3]\nmode: open-loop\n";
  ServoConfig c = load_servo_config(path);
  EXPECT_DOUBLE_EQ(c.arm_gain.l0, 0.7);
  EXPECT_EQ(c.mode, ServoMode::OpenLoop);
  std::ofstream(path) << "arm_gain: [0.7, 0.08, 3]\nstale_bund: 0.3\n";
  try {
    load_servo_config(path);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(":2"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "arm_gain: [0.05, 0, 3]\n";
  EXPECT_THROW(load_servo_config(path), ConfigError);
  // A rising schedule (the paper's Fig. 5 sweep) is a schedule; the servo's own keys load.
  std::ofstream(path) << "arm_gain: [0.06, 0.1, 3]\npredict_hand: false\nhandover_distance: 0\nprepare_head_gain: 2\n"
                         "cartesian_angular_speed: 0.3\n";
  c = load_servo_config(path);
  EXPECT_DOUBLE_EQ(c.arm_gain.linf, 0.1);
  EXPECT_FALSE(c.predict_hand);
  EXPECT_DOUBLE_EQ(c.handover_distance, 0.0);
  EXPECT_DOUBLE_EQ(c.prepare_head_gain, 2.0);
  EXPECT_DOUBLE_EQ(c.cartesian_angular_speed, 0.3);
  // The mode by its name, the arrays by their length; an unknown mode names its line.
  std::ofstream(path) << "mode: pbvs\narm_ik_seed: [0.2, -0.3, 0.1, 0.5, 0.0]\nvia_point_tolerance: 0.02\n";
  c = load_servo_config(path);
  EXPECT_EQ(c.mode, ServoMode::Pbvs);
  EXPECT_DOUBLE_EQ(c.arm_ik_seed[0], 0.2);
  EXPECT_DOUBLE_EQ(c.via_point_tolerance, 0.02);
  std::ofstream(path) << "stale_bound: 0.2\nmode: sideways\n";
  try {
    load_servo_config(path);
    FAIL() << "an unknown mode was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(":2"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "hand_move_weights: [1, 1, 1, 0.3]\n";
  EXPECT_THROW(load_servo_config(path), ConfigError);
  std::remove(path);
  EXPECT_NO_THROW(load_servo_config(test::source_path("processes/servo/servo.yaml")));
}
