// Stage 1 from afar on the kinematic world: ACQUIRE's head search (within the
// joint limits, stops once the box is found, the base turned towards it, a
// base turn when the box is behind) and BASE_APPROACH from 1.5 m and 30 deg
// (converges, fast; the open loop too), the lab's short approach well
// under 3 s, and HOLD's head turning back to a box lost in BASE_APPROACH.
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
  std::vector<std::pair<double, std::string>> transitions;  // sim s since START, "STATE: reason"
  int64_t start_utime = 0;

  // The robot at (x, y, yaw) relative to the taught base pose, the head ahead.
  Stage1Run(double x, double y, double yaw, ServoMode mode = ServoMode::Pbvs, ServoConfig cfg = {}) {
    offset = test::taught_offset_in(world);
    test::ServoWorld fresh;
    fresh.wMo = world.wMo;
    fresh.base << x, y, yaw;
    world = fresh;
    cfg.mode = mode;
    sm = std::make_unique<ServoStateMachine>(test::pepper_model(), cfg, offset);
    servo_control_t c{};
    c.command = servo_control_t::COMMAND_START;
    EXPECT_EQ(sm->on_control(c, world.utime), "");
    start_utime = world.utime;
  }
  double t() const { return (world.utime - start_utime) * 1e-6; }
  ServoCycle cycle() {
    ServoCycle cy = world.cycle(*sm);
    if (cy.transitioned) transitions.emplace_back(t(), cy.status.state_name + ": " + cy.status.transition_reason);
    return cy;
  }
  bool run_until(State s, double seconds) {
    while (t() < seconds && sm->state() != s && is_running(sm->state())) cycle();
    return sm->state() == s;
  }
  double entered(const std::string& state) const {
    for (const auto& [t, what] : transitions)
      if (what.rfind(state + ":", 0) == 0) return t;
    return -1;
  }
  std::string log() const {
    std::string out;
    for (const auto& [t, what] : transitions) out += "  " + std::to_string(t) + " s " + what + "\n";
    return out;
  }
  // Where the true box is in the base frame, against where the taught pose wants it (m).
  double base_miss() const {
    const vpHomogeneousMatrix bMo = world.wMb().inverse() * world.wMo;
    const vpHomogeneousMatrix bMo_taught = world.kin.bMc(Eigen::Vector2d(offset.head_yaw, offset.head_pitch)) * offset.cMdBox;
    return std::hypot(bMo[0][3] - bMo_taught[0][3], bMo[1][3] - bMo_taught[1][3]);
  }
};

}  // namespace

TEST(ServoSearch, HeadSweepStaysWithinTheLimitsAndStopsOnceTheBoxIsFound) {
  // The box 70 deg to the left of the robot's heading, 1.3 m away: outside
  // the camera's 57 deg at the start.
  Stage1Run r(0, 0, 0);
  const vpHomogeneousMatrix bMo0 = r.world.wMb().inverse() * r.world.wMo;
  const double b0 = std::atan2(bMo0[1][3], bMo0[0][3]);
  const double yaw = b0 - 70 * M_PI / 180;
  r.world.base << r.world.wMo[0][3] - 1.3 * std::cos(yaw + 70 * M_PI / 180), r.world.wMo[1][3] - 1.3 * std::sin(yaw + 70 * M_PI / 180), yaw;
  ASSERT_FALSE(test::ServoWorld::in_image(r.world.cMo())) << "the box must start out of view";
  const KinematicChain& head = r.world.kin.head();
  const ServoConfig& k = r.sm->config();
  bool seen = false;
  int commands_after_seen = 0;
  double max_yaw = 0;
  while (r.t() < 30 && r.sm->state() == S::STATE_ACQUIRE) {
    const bool visible = test::ServoWorld::in_image(r.world.cMo());
    const ServoCycle cy = r.cycle();
    max_yaw = std::max(max_yaw, std::abs(r.world.head[0]));
    // Every head command within the search speed, and the head inside its limits with margin.
    EXPECT_LE(cy.commands.head.cwiseAbs().maxCoeff(), k.search_head_speed + 1e-9);
    EXPECT_GT(r.world.head[0], head.lower()[0] + 0.04);
    EXPECT_LT(r.world.head[0], head.upper()[0] - 0.04);
    EXPECT_GT(r.world.head[1], head.lower()[1] + 0.04);
    EXPECT_LT(r.world.head[1], head.upper()[1] - 0.04);
    if (seen) {
      ++commands_after_seen;
      // Found, the sweep stops: the box stays in view from then on.
      EXPECT_TRUE(visible) << "the box left the view at " << r.t() << " s";
    }
    seen = seen || visible;
  }
  ASSERT_EQ(r.sm->state(), S::STATE_BASE_APPROACH) << r.log();
  EXPECT_LE(max_yaw, std::max(std::abs(k.search_yaw_min), k.search_yaw_max) + 0.03);
  // The base turned towards the box: its bearing is now within the turn's threshold.
  const vpHomogeneousMatrix bMo = r.world.wMb().inverse() * r.world.wMo;
  EXPECT_LT(std::abs(std::atan2(bMo[1][3], bMo[0][3])), k.acquire_turn_threshold) << r.log();
  EXPECT_LT(r.t(), 12.0) << "the search took too long\n" << r.log();
  std::printf("found at 70 deg in %.1f s (%d cycles after first in view)\n", r.t(), commands_after_seen);
}

TEST(ServoSearch, BoxBehindTheRobotTurnsTheBaseForANewScan) {
  Stage1Run r(0, 0, 0);
  // The robot faces away from the box, 1.0 m from it.
  r.world.base << r.world.wMo[0][3] - 1.0, r.world.wMo[1][3], M_PI;
  ASSERT_TRUE(r.run_until(S::STATE_BASE_APPROACH, 40)) << state_name(r.sm->state()) << "\n" << r.log();
  double turned = std::abs(std::atan2(std::sin(r.world.base[2] - M_PI), std::cos(r.world.base[2] - M_PI)));
  EXPECT_GT(turned, 2.0) << "the base should have turned round";
}

TEST(ServoSearch, BaseStageFromOneAndAHalfMetresAndThirtyDegreesConverges) {
  for (ServoMode mode : {ServoMode::Pbvs, ServoMode::OpenLoop}) {
    // 1.5 m behind the taught base pose and turned 30 deg.
    Stage1Run r(-1.5, 0.3, 30 * M_PI / 180, mode);
    ASSERT_TRUE(r.run_until(S::STATE_ARM_PREPARE, 40)) << mode_name(mode) << ": " << state_name(r.sm->state()) << "\n" << r.log();
    const double base_s = r.t() - r.entered("BASE_APPROACH");
    EXPECT_LT(r.base_miss(), 0.02) << mode_name(mode) << "\n" << r.log();
    // About 1.5 m at 0.35 m/s and the last centimetres: well under 10 s.
    EXPECT_LT(base_s, 9.0) << mode_name(mode) << "\n" << r.log();
    std::printf("%s from 1.5 m, 30 deg: ACQUIRE %.1f s, BASE_APPROACH %.1f s, %.1f mm off the taught base pose\n",
                mode_name(mode), r.entered("BASE_APPROACH"), base_s, 1000 * r.base_miss());
  }
}

TEST(ServoSearch, ShortApproachOfTheLabIsWellUnderThreeSeconds) {
  // The lab's start: a few centimetres from the taught base pose.
  Stage1Run r(-0.06, 0.05, 0.1);
  ASSERT_TRUE(r.run_until(S::STATE_ARM_PREPARE, 20)) << r.log();
  const double base_s = r.t() - r.entered("BASE_APPROACH");
  EXPECT_LT(base_s, 2.0) << r.log();
  EXPECT_LT(r.base_miss(), 0.012);
  std::printf("lab-like start: BASE_APPROACH %.2f s, %.1f mm off\n", base_s, 1000 * r.base_miss());
}

// A guard of stage 1 from the paper profile's failures: a HOLD of BASE_APPROACH
// without the object turns the head back to where it was last tracked (a knock
// of the head took the box out of view, and the head stood still for the whole
// hold_timeout).
TEST(ServoSearch, HoldInBaseApproachTurnsTheHeadBackToTheLastTrackedBox) {
  Stage1Run r(-0.45, 0.05, 0.1);
  r.world.head << -0.4, -0.1;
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
