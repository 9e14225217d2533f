// ACQUIRE's far approach on the kinematic world: an object tracker that finds
// a pose only within 1.15 m of the camera (the model-based initialiser's
// reach on a 25 px box) and beyond it only a far fix (INITIALISING, a coarse
// cMo whose range is 12 % off). From 1.5-1.7 m the base drives towards the
// fixes until the pose is found, then BASE_APPROACH; a far fix where no box
// is (a distractor) is driven to, abandoned after the dwell, never TRACKING;
// and the far fix is read only from INITIALISING far-keypoints messages.
#include <gtest/gtest.h>

#include "servo_world.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;
using S = servo_status_t;

namespace {

constexpr double kPoseReach = 1.15;  // m, camera to box

struct FarRun {
  test::ServoWorld world;
  GraspOffset offset;
  std::unique_ptr<ServoStateMachine> sm;
  int64_t start_utime = 0;
  std::optional<vpHomogeneousMatrix> wMfake;  // a far fix where no box is
  double range_scale = 1.12;                  // the far fix's range error
  double nearest_base_to_fake = 1e9, nearest_camera_to_box_tracked = 1e9, farthest_tracked = 0;
  std::vector<std::string> transitions;

  FarRun(double x, double y, double yaw) {
    offset = test::taught_offset_in(world);
    test::ServoWorld fresh;
    fresh.wMo = world.wMo;
    fresh.base << x, y, yaw;
    world = fresh;
    sm = std::make_unique<ServoStateMachine>(test::pepper_model(), ServoConfig{}, offset);
    servo_control_t c{};
    c.command = servo_control_t::COMMAND_START;
    EXPECT_EQ(sm->on_control(c, world.utime), "");
    start_utime = world.utime;
  }
  double t() const { return (world.utime - start_utime) * 1e-6; }
  // The observer: TRACKING within reach, else a far fix (the box, or the fake, in view).
  tracked_pose_t object_pose() {
    const vpHomogeneousMatrix cMo = world.cMo();
    const double d = cMo.getTranslationVector().frobeniusNorm();
    if (!wMfake && test::ServoWorld::in_image(cMo) && d <= kPoseReach) {
      farthest_tracked = std::max(farthest_tracked, d);
      return world.pose_msg(cMo, "o", true);
    }
    tracked_pose_t m = world.pose_msg(cMo, "o", false);
    m.status = tracked_pose_t::STATUS_INITIALISING;
    m.reason = "looking for the object";
    const vpHomogeneousMatrix cMx = wMfake ? world.wMc().inverse() * *wMfake : cMo;
    if (test::ServoWorld::in_image(cMx) && cMx.getTranslationVector().frobeniusNorm() > 0.9) {
      vpHomogeneousMatrix coarse = cMx;
      for (unsigned i = 0; i < 3; ++i) coarse[i][3] *= range_scale;
      m.pose = to_pose(coarse);
      m.detector = "far-keypoints";
      m.reason = "far fix";
    }
    return m;
  }
  void cycle() {
    sm->on_robot_state(world.state(), world.utime);
    sm->on_object_pose(object_pose(), world.utime);
    sm->on_hand_pose(world.hand_pose(), world.utime);
    ServoCycle cy = sm->step(world.utime, world.utime);
    if (cy.transitioned) transitions.push_back(std::to_string(t()) + " s " + cy.status.state_name + ": " + cy.status.transition_reason);
    world.apply(cy.commands);
    if (wMfake)
      nearest_base_to_fake = std::min(nearest_base_to_fake, std::hypot((*wMfake)[0][3] - world.base[0], (*wMfake)[1][3] - world.base[1]));
  }
  bool run_until(State s, double seconds) {
    while (t() < seconds && sm->state() != s && is_running(sm->state())) cycle();
    return sm->state() == s;
  }
  double base_to_box() const { return std::hypot(world.wMo[0][3] - world.base[0], world.wMo[1][3] - world.base[1]); }
  std::string log() const {
    std::string out;
    for (const std::string& s : transitions) out += "  " + s + "\n";
    return out;
  }
};

}  // namespace

TEST(FarApproach, FromOneAndAHalfMetresTheFarFixesBringTheBaseWithinReachOfThePose) {
  const double starts[][3] = {{-1.45, 0.0, 0.0}, {-1.35, 0.25, 0.35}, {-1.40, -0.25, -0.5}};
  for (const auto& st : starts) {
    FarRun r(st[0], st[1], st[2]);
    const double start_range = r.base_to_box();
    ASSERT_GT(start_range, 1.4);
    ASSERT_TRUE(r.run_until(S::STATE_BASE_APPROACH, 40)) << state_name(r.sm->state()) << "\n" << r.log();
    // Driven on the fixes to where the pose is found (the camera within
    // 1.15 m: the base about as far), not onto the table.
    EXPECT_LT(r.base_to_box(), 1.20) << r.log();
    EXPECT_GT(r.base_to_box(), 0.80) << r.log();
    EXPECT_LE(r.farthest_tracked, kPoseReach);
    std::printf("far approach from %.2f m (yaw %.0f deg): BASE_APPROACH at %.1f s, %.2f m from the box\n", start_range,
                st[2] * 180 / M_PI, r.t(), r.base_to_box());
    ASSERT_TRUE(r.run_until(S::STATE_ARM_PREPARE, 60)) << state_name(r.sm->state()) << "\n" << r.log();
  }
}

TEST(FarApproach, WithoutFarFixesTheSameStartStaysInAcquire) {
  // The same world, the far fixes withheld: the box is never within reach of the pose.
  FarRun r(-1.45, 0.0, 0.0);
  ServoCycle cy;
  while (r.t() < 15 && r.sm->state() == S::STATE_ACQUIRE) {
    r.sm->on_robot_state(r.world.state(), r.world.utime);
    tracked_pose_t m = r.world.pose_msg(r.world.cMo(), "o", false);
    m.status = tracked_pose_t::STATUS_INITIALISING;
    m.reason = "looking for the object";
    r.sm->on_object_pose(m, r.world.utime);
    r.sm->on_hand_pose(r.world.hand_pose(), r.world.utime);
    cy = r.sm->step(r.world.utime, r.world.utime);
    r.world.apply(cy.commands);
  }
  EXPECT_EQ(r.sm->state(), S::STATE_ACQUIRE);
  EXPECT_GT(r.base_to_box(), 1.4) << "the base moved without a fix";
}

TEST(FarApproach, AFixWhereNoBoxIsIsDrivenToThenAbandonedNeverTracking) {
  FarRun r(-1.45, 0.0, 0.0);
  // A distractor 1.6 m ahead on the table, 0.3 m left of the box; the box itself never found.
  r.wMfake = vpHomogeneousMatrix(r.world.wMo[0][3], r.world.wMo[1][3] + 0.3, r.world.wMo[2][3], 0, 0, 0);
  std::vector<double> base_speed;
  double drove_until = 0;
  Eigen::Vector3d last = r.world.base;
  while (r.t() < 25 && r.sm->state() == S::STATE_ACQUIRE) {
    r.cycle();
    if ((r.world.base - last).head<2>().norm() > 1e-4) drove_until = r.t();
    last = r.world.base;
  }
  EXPECT_EQ(r.sm->state(), S::STATE_ACQUIRE) << r.log();
  // Stopped short of it (0.95 m on the floor, a few cm of overshoot at most) and then given up on.
  EXPECT_GT(r.nearest_base_to_fake, 0.88);
  EXPECT_LT(r.nearest_base_to_fake, 1.05);
  EXPECT_LT(drove_until, 20.0) << "the base kept driving towards the abandoned fix";
  std::printf("distractor fix: nearest %.2f m, base still from %.1f s\n", r.nearest_base_to_fake, drove_until);
}

// Both far detectors (the keypoints' coarse fix and the texture search) are read alike.
TEST(FarApproach, TheFarFixIsReadOnlyFromInitialisingFarDetectorMessages) {
  for (const char* detector : {"far-keypoints", "far-texture"}) {
    test::ServoWorld w;
    w.wMo = vpHomogeneousMatrix(1.5, 0, 0.75, 0, 0, 0);
    PoseInput p;
    tracked_pose_t m = w.pose_msg(w.cMo(), "o", false);
    m.status = tracked_pose_t::STATUS_INITIALISING;
    m.pose = to_pose(w.cMo());
    m.detector = detector;
    ASSERT_EQ(accept_tracked_pose(m, "o", "object", w.utime, 1000000, &p), "") << detector;
    ASSERT_TRUE(p.far.has_value()) << detector;
    EXPECT_FALSE(p.tracking());
    EXPECT_NEAR((*p.far)[2][3], w.cMo()[2][3], 1e-9);
    // Another detector, or LOST, or TRACKING: no far fix.
    for (int k = 0; k < 3; ++k) {
      tracked_pose_t n = m;
      n.source_utime = m.source_utime + 1000 * (k + 1);
      if (k == 0) n.detector = "mbt-edge+klt";
      if (k == 1) n.status = tracked_pose_t::STATUS_LOST;
      if (k == 2) n.status = tracked_pose_t::STATUS_TRACKING;
      ASSERT_EQ(accept_tracked_pose(n, "o", "object", w.utime, 1000000, &p), "");
      EXPECT_FALSE(p.far.has_value()) << detector << " " << k;
    }
  }
}

TEST(FarApproach, AFixOffTheTablesPlaneOrAtTheWrongRangeIsNotDrivenTo) {
  // A textured patch 0.6 m above the box (on the wall behind it: its ray goes
  // up, it never meets the box's plane), and the box's own direction with a
  // range half the true one (the ray meets the plane at twice the fix's
  // range): neither is on the box, the base does not move.
  for (int k = 0; k < 2; ++k) {
    FarRun r(-1.45, 0.0, 0.0);
    if (k == 0) r.wMfake = vpHomogeneousMatrix(r.world.wMo[0][3] + 0.3, r.world.wMo[1][3], r.world.wMo[2][3] + 0.6, 0, 0, 0);
    else r.range_scale = 0.5;
    while (r.t() < 15 && r.sm->state() == S::STATE_ACQUIRE) r.cycle();
    EXPECT_EQ(r.sm->state(), S::STATE_ACQUIRE) << k << "\n" << r.log();
    EXPECT_GT(r.base_to_box(), 1.4) << k << ": the base drove towards a fix off the box's plane";
  }
}

namespace {
int refused(const FarRun& r, FarRefusal why) {
  return std::get<AcquireScratch>(r.sm->servo_state().scratch).far_refused[static_cast<std::size_t>(why)];
}
}  // namespace

TEST(FarApproach, AFixBeyondWhatTheStartGivesOrUnderTheFloorIsRefusedAndCounted) {
  // A textured patch on the box's plane 2.5 m ahead of the base (farther than
  // the paper's start puts the box: beyond 2.2 m), and the box's own
  // direction at a range that puts the fix's point 10 cm under the floor:
  // neither is driven to, and each is counted under its reason.
  for (int k = 0; k < 2; ++k) {
    // (The second with the camera 1.25 m from the box, beyond the pose's
    // reach: the fix's range, about 4 times that, stays under the 5 m the
    // servo reads a far fix within.)
    FarRun r(k == 0 ? -1.45 : -0.98, 0.0, 0.0);
    const double start = r.base_to_box();
    if (k == 0) {
      r.wMfake = vpHomogeneousMatrix(r.world.base[0] + 2.5, r.world.wMo[1][3], r.world.wMo[2][3], 0, 0, 0);
    } else {
      const double cam_z = r.world.wMc()[2][3], box_z = r.world.wMo[2][3];
      ASSERT_GT(cam_z, box_z);
      r.range_scale = (cam_z + 0.03) / (cam_z - box_z);
      const double d = r.world.cMo().getTranslationVector().frobeniusNorm();
      ASSERT_GT(d, kPoseReach);
      ASSERT_LT(r.range_scale * d, 4.9);
    }
    while (r.t() < 12 && r.sm->state() == S::STATE_ACQUIRE) r.cycle();
    const AcquireScratch& s = std::get<AcquireScratch>(r.sm->servo_state().scratch);
    EXPECT_EQ(r.sm->state(), S::STATE_ACQUIRE) << k << "\n" << r.log();
    EXPECT_NEAR(r.base_to_box(), start, 0.02) << k << ": the base drove towards a refused fix";
    EXPECT_FALSE(s.far_goal.has_value()) << k;
    ASSERT_GT(s.far_fixes, 0) << k << ": no far fix was read";
    const FarRefusal why = k == 0 ? FarRefusal::BeyondReach : FarRefusal::BelowFloor;
    EXPECT_EQ(refused(r, why), s.far_fixes) << k;
    std::printf("%s: %d far fixes read, %d refused\n", k == 0 ? "beyond 2.2 m" : "under the floor", s.far_fixes, refused(r, why));
  }
}

TEST(FarApproach, OnlyFixesThatAgreeOnTheFloorWithinAFewCentimetresAreDrivenTo) {
  // Fixes that jump by 12 cm from image to image on the box's plane, 1.6 m
  // ahead (five points in turn across 0.48 m: textured patches, or a fix
  // that wanders): no two consecutive ones agree, the base stays. Fixes
  // alternating between two points 3 cm apart: the base drives towards them.
  for (int k = 0; k < 2; ++k) {
    FarRun r(-1.45, 0.0, 0.0);
    const vpHomogeneousMatrix a(r.world.base[0] + 1.6, r.world.wMo[1][3], r.world.wMo[2][3], 0, 0, 0);
    const double step = k == 0 ? 0.12 : 0.03;
    const double start_to_a = std::hypot(a[0][3] - r.world.base[0], a[1][3] - r.world.base[1]);
    // The point changes from one fix the servo reads to the next.
    while (r.t() < 8 && r.sm->state() == S::STATE_ACQUIRE) {
      const int image = std::get<AcquireScratch>(r.sm->servo_state().scratch).far_fixes;
      const double dy = k == 0 ? (image % 5 - 2) * step : (image % 2) * step;
      r.wMfake = vpHomogeneousMatrix(a[0][3], a[1][3] + dy, a[2][3], 0, 0, 0);
      r.cycle();
    }
    EXPECT_EQ(r.sm->state(), S::STATE_ACQUIRE) << k << "\n" << r.log();
    if (k == 0) {
      EXPECT_GT(r.nearest_base_to_fake, start_to_a - 0.05) << "the base drove on fixes that do not agree";
      EXPECT_FALSE(std::get<AcquireScratch>(r.sm->servo_state().scratch).far_goal.has_value());
    } else {
      EXPECT_LT(r.nearest_base_to_fake, start_to_a - 0.3) << "fixes within 3 cm did not make the base drive";
    }
    std::printf("fixes %.0f cm apart: the base came to %.2f m of them (from %.2f m)\n", step * 100, r.nearest_base_to_fake, start_to_a);
  }
}

TEST(FarApproach, TheAcquireTransitionNamesTheFarFixesReadAndRefused) {
  // The far approach from 1.45 m with one patch beyond 2.2 m seen first: the
  // transition to BASE_APPROACH reports the fixes read and the refusals.
  FarRun r(-1.45, 0.0, 0.0);
  r.wMfake = vpHomogeneousMatrix(r.world.base[0] + 2.5, r.world.wMo[1][3], r.world.wMo[2][3], 0, 0, 0);
  for (int i = 0; i < 20; ++i) r.cycle();
  r.wMfake.reset();
  ASSERT_TRUE(r.run_until(S::STATE_BASE_APPROACH, 40)) << r.log();
  const std::string& why = r.sm->servo_state().transition_reason;
  EXPECT_NE(why.find("far fixes: "), std::string::npos) << why;
  EXPECT_NE(why.find("beyond 2.2 m"), std::string::npos) << why;
  std::printf("%s\n", why.c_str());
}
