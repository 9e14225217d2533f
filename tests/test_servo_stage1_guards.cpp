// A guard of stage 1 (BASE_APPROACH) on the kinematic world, from the paper
// profile's failures: a HOLD without the object turns the head back to where
// it was last tracked (a knock of the head took the box out of view, and the
// head stood still for the whole hold_timeout).
#include <gtest/gtest.h>

#include "servo_world.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;
using S = servo_status_t;

namespace {

struct Stage1Run {
  test::ServoWorld world;
  GraspOffset offset;
  std::unique_ptr<ServoStateMachine> sm;
  int64_t start_utime = 0;
  std::vector<std::string> transitions;

  // The base at (x, y, yaw) in the world of the teach (box at 0.26, -0.20 of the base origin), arm at rest.
  Stage1Run(double x, double y, double yaw) {
    offset = test::taught_offset_in(world);
    test::ServoWorld fresh;
    fresh.wMo = world.wMo;
    fresh.base << x, y, yaw;
    fresh.head << -0.4, -0.1;
    world = fresh;
    sm = std::make_unique<ServoStateMachine>(test::pepper_model(), ServoConfig{}, offset);
    servo_control_t c{};
    c.command = servo_control_t::COMMAND_START;
    EXPECT_EQ(sm->on_control(c, world.utime), "");
    start_utime = world.utime;
  }
  double t() const { return (world.utime - start_utime) * 1e-6; }
  double base_to_box() const { return std::hypot(world.wMo[0][3] - world.base[0], world.wMo[1][3] - world.base[1]); }
  ServoCycle cycle() {
    sm->on_robot_state(world.state(), world.utime);
    sm->on_object_pose(world.object_pose(), world.utime);
    sm->on_hand_pose(world.hand_pose(), world.utime);
    ServoCycle cy = sm->step(world.utime, world.utime);
    if (cy.transitioned) transitions.push_back(std::to_string(t()) + " s " + cy.status.state_name + ": " + cy.status.transition_reason);
    world.apply(cy.commands);
    return cy;
  }
  bool run_until(State s, double seconds) {
    while (t() < seconds && sm->state() != s && is_running(sm->state())) cycle();
    return sm->state() == s;
  }
  std::string log() const {
    std::string out;
    for (const std::string& s : transitions) out += "  " + s + "\n";
    return out;
  }
};

}  // namespace

TEST(ServoStage1Guards, HoldInBaseApproachTurnsTheHeadBackToTheLastTrackedBox) {
  Stage1Run r(-0.45, 0.05, 0.1);
  ASSERT_TRUE(r.run_until(S::STATE_BASE_APPROACH, 10)) << r.log();
  for (int i = 0; i < 10 && r.sm->state() == S::STATE_BASE_APPROACH; ++i) r.cycle();
  ASSERT_EQ(r.sm->state(), S::STATE_BASE_APPROACH) << r.log();
  // The head knocked down and aside: the box out of view.
  r.world.head << 0.9, 0.6;
  ASSERT_FALSE(test::ServoWorld::in_image(r.world.cMo()));
  const Eigen::Vector3d base_at_knock = r.world.base;
  ASSERT_TRUE(r.run_until(S::STATE_HOLD, r.t() + 1)) << r.log();
  // In HOLD: the base stands, the head turns until the box is in view again, then BASE_APPROACH resumes.
  bool back_in_view = false;
  int hold_cycles = 0;
  while (r.t() < 30 && r.sm->state() == S::STATE_HOLD) {
    const ServoCycle cy = r.cycle();
    if (r.sm->state() != S::STATE_HOLD) break;  // resumed in this cycle: BASE_APPROACH's motion
    EXPECT_TRUE(cy.commands.base.isZero());
    EXPECT_TRUE(cy.commands.arm.isZero());
    ++hold_cycles;
    back_in_view = back_in_view || test::ServoWorld::in_image(r.world.cMo());
  }
  EXPECT_TRUE(back_in_view);
  EXPECT_GT(hold_cycles, 2);
  EXPECT_LT((r.world.base - base_at_knock).norm(), 0.05);
  EXPECT_TRUE(r.run_until(S::STATE_ARM_PREPARE, 40)) << state_name(r.sm->state()) << "\n" << r.log();
}
