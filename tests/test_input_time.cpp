// Times from the network are untrusted: the clock refuses far-future and
// invalid utimes before any state sees them, follows a simulator that
// restarted, and the servo and the trackers keep working after one hostile
// utime. Teach orders cannot name a path. Each case failed on the code before
// these checks: one far-future utime left every later input stale.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sys/stat.h>
#include <thread>

#include "servo_world.hpp"
#include "support/test_support.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/joint_command_t.hpp"
#include "vsgrasp/lcm/handle_until.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/servo/servo_state_machine.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;
using namespace std::chrono_literals;
using V = Clock::Verdict;
using S = servo_status_t;

namespace {
constexpr int64_t kSecond = 1000000;

template <class Pred>
bool pump(LcmNode& node, Pred done, double timeout_s = 10.0) {
  return handle_until(node, done, timeout_s);
}
}  // namespace

TEST(ClockBoundary, SimClockRefusesAFarFutureUtimeAndTimeGoesOn) {
  Clock c(Clock::Source::Sim);
  EXPECT_EQ(c.observe(10 * kSecond), V::Accepted);
  EXPECT_EQ(c.observe(10 * kSecond + 1000 * kSecond), V::FarFuture);  // 1000 s ahead in one step
  EXPECT_EQ(c.now(), 10 * kSecond);
  EXPECT_EQ(c.observe(10 * kSecond + 66667), V::Accepted);
  EXPECT_EQ(c.now(), 10 * kSecond + 66667);
  EXPECT_EQ(c.observe(10 * kSecond), V::Old);  // late: usable, the clock stays
  EXPECT_EQ(c.now(), 10 * kSecond + 66667);
  EXPECT_EQ(c.refused(), 1u);
  // check() says the same without moving the clock.
  EXPECT_EQ(c.check(11 * kSecond), V::Accepted);
  EXPECT_EQ(c.now(), 10 * kSecond + 66667);
}

TEST(ClockBoundary, InvalidUtimesAreRefusedOnBothClocks) {
  for (Clock c : {Clock(Clock::Source::Sim), Clock(Clock::Source::Wall)}) {
    EXPECT_EQ(c.observe(0), V::Invalid);
    EXPECT_EQ(c.observe(-5), V::Invalid);
    EXPECT_EQ(c.observe(INT64_MAX), V::Invalid);
    EXPECT_EQ(c.observe(wall_utime() + 2 * Clock::kPlausibleSlack), V::Invalid);
    EXPECT_FALSE(usable(V::Invalid));
  }
  Clock w;
  EXPECT_EQ(w.observe(wall_utime() + 30 * kSecond), V::FarFuture);
  EXPECT_EQ(w.observe(wall_utime() - 30 * kSecond), V::Accepted);  // old inputs are the servo's to judge
}

TEST(ClockBoundary, SimClockFollowsARestartedSimulatorOnlyAfterARunOfConsistentTimes) {
  Clock c(Clock::Source::Sim);
  ASSERT_EQ(c.observe(100 * kSecond), V::Accepted);
  // One far-past message is a late one, not a restart.
  EXPECT_EQ(c.observe(1 * kSecond), V::Old);
  EXPECT_EQ(c.observe(100 * kSecond + 20000), V::Accepted);
  // A run interrupted by a current time starts over.
  for (int i = 0; i < Clock::kRestartConfirmations - 1; ++i) EXPECT_EQ(c.observe(kSecond + i * 20000), V::Old);
  EXPECT_EQ(c.observe(100 * kSecond + 40000), V::Accepted);
  EXPECT_EQ(c.now(), 100 * kSecond + 40000);
  // The simulator started again at 1 s: after the run, the clock follows it.
  V last = V::Old;
  int n = 0;
  for (; n < 2 * Clock::kRestartConfirmations && last != V::Restarted; ++n) last = c.observe(kSecond + n * 20000);
  EXPECT_EQ(last, V::Restarted);
  EXPECT_EQ(n, Clock::kRestartConfirmations);
  EXPECT_EQ(c.now(), kSecond + (n - 1) * 20000);
  EXPECT_EQ(c.restarts(), 1u);
  EXPECT_EQ(c.observe(kSecond + n * 20000), V::Accepted);
}

TEST(ClockBoundary, AHostileFirstUtimeIsOutlivedByTheRealStream) {
  Clock c(Clock::Source::Sim);
  ASSERT_EQ(c.observe(3000000 * kSecond), V::Accepted);  // nothing to compare the very first time with
  V v = V::Old;
  for (int i = 0; i < Clock::kRestartConfirmations; ++i) v = c.observe(kSecond + i * 20000);
  EXPECT_EQ(v, V::Restarted);
  EXPECT_LT(c.now(), 2 * kSecond);
}

TEST(ServoBoundary, AFarFutureRobotStateIsRefusedAndRealOnesStillArrive) {
  test::ServoWorld w;
  ServoStateMachine sm(test::pepper_model(), ServoConfig{}, test::taught_offset_in(w));
  ASSERT_EQ(sm.on_robot_state(w.state(), w.utime), "");
  joint_state_t future = w.state();
  future.utime = w.utime + 3600 * kSecond;
  EXPECT_NE(sm.on_robot_state(future, w.utime), "");
  EXPECT_EQ(sm.refusals().robot, 1u);
  w.utime += 20000;
  EXPECT_EQ(sm.on_robot_state(w.state(), w.utime), "");  // before: "older than the last robot state"
  EXPECT_EQ(sm.robot().utime, w.utime);
  tracked_pose_t pose = w.object_pose();
  pose.source_utime = w.utime + 3600 * kSecond;
  EXPECT_NE(sm.on_object_pose(pose, w.utime), "");
  EXPECT_EQ(sm.on_object_pose(w.object_pose(), w.utime), "");
}

TEST(ServoBoundary, AClockRestartFailsARunningGraspAndForgetsTheInputs) {
  test::ServoWorld w;
  ServoStateMachine sm(test::pepper_model(), ServoConfig{}, test::taught_offset_in(w));
  w.cycle(sm);
  servo_control_t go{};
  go.command = servo_control_t::COMMAND_START;
  ASSERT_EQ(sm.on_control(go, w.utime), "");
  w.cycle(sm);
  ASSERT_NE(sm.state(), S::STATE_IDLE);
  sm.on_clock_restart(kSecond);
  EXPECT_EQ(sm.state(), S::STATE_FAILED);
  EXPECT_FALSE(sm.robot().received);
  EXPECT_FALSE(sm.object().received);
  // The restarted robot's state (earlier utime) is accepted again.
  joint_state_t s = w.state();
  s.utime = kSecond + 20000;
  EXPECT_EQ(sm.on_robot_state(s, s.utime), "");
}

TEST(ServoBoundary, ATeachOrderCannotNameAPath) {
  for (const std::string& bad : std::vector<std::string>{"/tmp/grasp.yaml", "../grasp.yaml", "models/grasp.yaml", ".hidden.yaml", "grasp.txt",
                                "grasp .yaml", std::string(70, 'a') + ".yaml", std::string("a\0b.yaml", 8)})
    EXPECT_NE(teach_file_problem(bad), "") << bad;
  EXPECT_EQ(teach_file_problem("grasp_offset.yaml"), "");
  EXPECT_EQ(teach_file_problem("box-2.v1.yaml"), "");
  EXPECT_EQ(teach_path("/opt/vsgrasp/models/grasp_offset.yaml", "other.yaml"), "/opt/vsgrasp/models/other.yaml");

  test::ServoWorld w;
  test::taught_offset_in(w);  // the hand placed at the grasp, both poses in view
  char dir[] = "/tmp/vsgrasp-teach-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  ServoConfig cfg;
  cfg.grasp_offset_file = std::string(dir) + "/grasp_offset.yaml";
  ServoStateMachine sm(test::pepper_model(), cfg, std::nullopt);
  servo_control_t t{};
  t.command = servo_control_t::COMMAND_TEACH;
  const std::string outside = std::string(dir) + "-outside.yaml";
  t.teach_file = outside;
  EXPECT_NE(sm.on_control(t, w.utime), "");
  EXPECT_EQ(sm.refusals().control, 1u);
  w.cycle(sm);
  struct stat st {};
  EXPECT_NE(stat(outside.c_str(), &st), 0) << "the servo wrote where a message told it";
  // A bare name is written beside the configured file.
  t.teach_file = "taught_here.yaml";
  ASSERT_EQ(sm.on_control(t, w.utime), "");
  w.cycle(sm);
  const std::string inside = std::string(dir) + "/taught_here.yaml";
  EXPECT_EQ(stat(inside.c_str(), &st), 0) << sm.teach_result();
  std::remove(inside.c_str());
  rmdir(dir);
}

// The process: one far-future ROBOT_STATE and OBJECT_POSE on the sim clock,
// then the real stream: the servo still answers each image.
TEST(ServoBoundary, TheServoProcessOutlivesFarFutureUtimes) {
  const std::string url = test::private_lcm_url();
  test::Subprocess servo({test::binary_path("vsgrasp-servo"), "--lcm-url", url, "--sim-time", "--grasp-offset",
                          test::source_path("models/grasp_offset.yaml")});
  LcmNode node(url);
  std::vector<joint_command_t> arm;
  node.subscribe<joint_command_t>("ARM_COMMAND", [&](const joint_command_t& m, const MessageInfo&) { arm.push_back(m); });
  ASSERT_TRUE(servo.wait_for_output("mode pbvs", 20s)) << servo.output();
  test::ServoWorld w;
  auto one_image = [&] {
    w.utime += 66667;
    node.publish("ROBOT_STATE", w.state());
    std::this_thread::sleep_for(10ms);  // paced on purpose: the state ahead of the poses, as the trackers answer later
    node.publish("OBJECT_POSE", w.object_pose());
    node.publish("HAND_POSE", w.hand_pose());
    const int64_t u = w.utime;
    return pump(node, [&] { return !arm.empty() && arm.back().source_utime == u; });
  };
  ASSERT_TRUE(one_image()) << servo.output();
  joint_state_t future = w.state();
  future.utime = w.utime + 3600 * kSecond;
  node.publish("ROBOT_STATE", future);
  tracked_pose_t far = w.object_pose();
  far.source_utime = w.utime + 3600 * kSecond;
  node.publish("OBJECT_POSE", far);
  ASSERT_TRUE(servo.wait_for_output("far future", 10s)) << servo.output();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(one_image()) << "image " << i << "\n" << servo.output();
  servo.signal(SIGTERM);
  EXPECT_EQ(servo.wait(10s), 0) << servo.output();
}

// The hand tracker on the sim clock: a far-future image is dropped, and the
// poses of the real images that follow carry their own times.
TEST(TrackerBoundary, AFarFutureImageDoesNotMoveTheTrackersClock) {
  const std::string url = test::private_lcm_url();
  test::Subprocess tracker({test::binary_path("vsgrasp-hand-tracker"), "--lcm-url", url, "--sim-time"});
  LcmNode node(url);
  std::vector<tracked_pose_t> poses;
  node.subscribe<tracked_pose_t>("HAND_POSE", [&](const tracked_pose_t& m, const MessageInfo&) { poses.push_back(m); });
  camera_info_t info{};
  info.width = 64;
  info.height = 48;
  const double K[9] = {60, 0, 32, 0, 60, 24, 0, 0, 1};
  std::copy(std::begin(K), std::end(K), std::begin(info.K));
  info.distortion_model = "none";
  info.frame_id = "CameraBottom_optical_frame";
  image_t img{};
  img.width = 64;
  img.height = 48;
  img.row_stride = 64;
  img.pixelformat = image_t::PIXEL_FORMAT_GRAY;
  img.data.assign(64 * 48, 128);
  img.size = static_cast<int32_t>(img.data.size());
  int64_t t = 5 * kSecond;
  auto send = [&](int64_t utime) {
    info.utime = img.utime = utime;
    node.publish("CAMERA_BOTTOM_INFO", info);
    node.publish("CAMERA_BOTTOM", img);
  };
  // Wait until the tracker is up and answering.
  const int64_t give_up = wall_utime() + 30 * kSecond;
  while (poses.empty() && wall_utime() < give_up) {
    t += 66667;
    send(t);
    pump(node, [&] { return !poses.empty(); }, 0.3);
  }
  ASSERT_FALSE(poses.empty()) << tracker.output();
  send(t + 3600 * kSecond);
  ASSERT_TRUE(tracker.wait_for_output("far future", 10s)) << tracker.output();
  for (int i = 0; i < 3; ++i) {
    t += 66667;
    send(t);
    const int64_t u = t;
    ASSERT_TRUE(pump(node, [&] { return poses.back().source_utime == u; })) << tracker.output();
    EXPECT_EQ(poses.back().utime, u) << "the pose carries the hostile time";
  }
  for (const auto& p : poses) EXPECT_LT(p.source_utime, t + kSecond);
  tracker.signal(SIGTERM);
  EXPECT_EQ(tracker.wait(10s), 0) << tracker.output();
}
