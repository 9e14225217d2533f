// The simulator library (no LCM): actuation limits, watchdog, rejection of
// bad commands, determinism, inaccurate joint sensing, the grasp criterion.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "sim_fixtures.hpp"
#include "vsgrasp/sim_app/simulator.hpp"

using namespace vsgrasp;
using namespace vsgrasp::sim;

namespace {
SimulatorOptions options(bool camera) {
  SimulatorOptions o = options_for_models(test::source_path("models"), true);
  o.camera = camera;
  return o;
}
joint_command_t arm_command(const std::map<std::string, double>& v, int64_t source = 0) {
  joint_command_t c;
  c.utime = source;
  c.source_utime = source;
  for (const auto& [n, x] : v) {
    c.name.push_back(n);
    c.velocity.push_back(x);
  }
  c.num_joints = static_cast<int32_t>(c.name.size());
  return c;
}
void run(Simulator& sim, double seconds) {
  for (int i = 0; i < static_cast<int>(seconds / sim.world().dt()); ++i) sim.step();
}
}  // namespace

TEST(Simulator, VelocityAndAccelerationLimitsAreRespected) {
  Simulator sim(options(false), {});
  const double vmax = sim.world().model().joint("RWristYaw").max_velocity;
  double peak = 0, first = 0;
  for (int i = 0; i < 60; ++i) {
    sim.on_arm_command(arm_command({{"RWristYaw", 100.0}}, sim.utime()));  // far above the limit
    sim.step();
    const double v = std::abs(sim.world().joint_velocity("RWristYaw"));
    if (i == 0) first = v;
    peak = std::max(peak, v);
  }
  EXPECT_LE(peak, vmax * 1.05);
  EXPECT_LT(first, 0.2);  // 12 rad/s^2: one step cannot reach full speed
  // Base: 5 m/s asked, 0.55 m/s is Pepper's limit.
  base_command_t b;
  b.vx = 5;
  b.vy = 0;
  b.wz = 0;
  b.source_utime = 0;
  for (int i = 0; i < 480; ++i) {
    b.utime = sim.utime();
    sim.on_base_command(b);
    sim.step();
  }
  EXPECT_NEAR(sim.world().base_velocity().x(), 0.55, 0.02);
}

TEST(Simulator, WatchdogStopsTheArm) {
  Simulator sim(options(false), {});
  const double q0 = sim.world().joint_position("RElbowRoll");
  sim.on_arm_command(arm_command({{"RElbowRoll", 0.5}}, sim.utime()));
  run(sim, 0.15);
  EXPECT_GT(sim.world().joint_velocity("RElbowRoll"), 0.3);  // moving under a fresh command
  run(sim, 0.45);
  EXPECT_LT(std::abs(sim.world().joint_velocity("RElbowRoll")), 0.02);  // stale: stopped
  EXPECT_EQ(sim.watchdog_stops(), 1u);
  const double moved = sim.world().joint_position("RElbowRoll") - q0;
  EXPECT_GT(moved, 0.05);
  EXPECT_LT(moved, 0.14);  // about 0.5 rad/s for 0.2 s, plus the ramps
}

TEST(Simulator, BadCommandsAreRejectedWholeAndTheRobotHolds) {
  Simulator sim(options(false), {});
  const double q0 = sim.world().joint_position("RShoulderPitch");
  auto unknown = arm_command({{"RShoulderPitch", 0.5}, {"LElbowRoll", 0.1}});
  auto nan = arm_command({{"RShoulderPitch", std::numeric_limits<double>::quiet_NaN()}});
  auto inf = arm_command({{"RShoulderPitch", std::numeric_limits<double>::infinity()}});
  auto wrong = arm_command({{"RShoulderPitch", 0.5}, {"RElbowRoll", 0.5}});
  wrong.velocity.pop_back();
  auto twice = arm_command({{"RShoulderPitch", 0.5}});
  twice.name.push_back("RShoulderPitch");
  twice.velocity.push_back(0.5);
  twice.num_joints = 2;
  for (const auto& c : {unknown, nan, inf, wrong, twice}) EXPECT_FALSE(sim.on_arm_command(c));
  base_command_t b{};
  b.vx = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sim.on_base_command(b));
  hand_command_t h{};
  h.mode = 9;
  EXPECT_FALSE(sim.on_hand_command(h));
  EXPECT_EQ(sim.rejected_commands(), 7u);
  run(sim, 0.5);
  EXPECT_NEAR(sim.world().joint_position("RShoulderPitch"), q0, 1e-3);
  EXPECT_LT(sim.world().base_velocity().norm(), 1e-9);
}

TEST(Simulator, SameSeedSameCommandsSameTruth) {
  auto trace = [] {
    Simulator sim(options(true), {});
    sim_control_t c;
    c.command = sim_control_t::COMMAND_RESET;
    c.seed = 1234;
    c.scenario = unset_scenario_message(true);
    EXPECT_TRUE(sim.on_control(c));
    std::vector<double> out;
    for (int f = 0; f < 30; ++f) {
      const int64_t t = sim.advance_frame();
      sim.on_arm_command(arm_command({{"RShoulderPitch", -0.3 * std::sin(f * 0.2)}, {"RElbowRoll", 0.2}}, t));
      const sim_truth_t tr = sim.truth();
      for (double v : tr.wMh.translation) out.push_back(v);
      for (double v : tr.wMo.translation) out.push_back(v);
      const joint_state_t js = sim.robot_state();
      out.insert(out.end(), js.position.begin(), js.position.end());
    }
    return out;
  };
  const auto a = trace(), b = trace();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "diverged at " << i;
}

TEST(Simulator, ReportedJointsMissTheTrueHandByCentimetres) {
  // Nominal model + reported joints vs the true hand, arm stretched out.
  Simulator sim(options(false), {});
  const RobotModel& m = *test::pepper_model();
  const KinematicChain arm = m.chain("torso", "r_gripper");
  std::vector<double> errors;
  for (int seed = 1; seed <= 20; ++seed) {
    sim_control_t c;
    c.command = sim_control_t::COMMAND_RESET;
    c.seed = seed;
    c.scenario = unset_scenario_message(false);
    c.scenario.num_start_joints = 5;
    c.scenario.start_joint_name = arm.joint_names();
    c.scenario.start_joint_position = {0.2, -0.3, 0.5, 0.05, 0.0};  // nearly straight, forward
    ASSERT_TRUE(sim.on_control(c));
    run(sim, 0.05);
    const joint_state_t js = sim.robot_state();
    Eigen::VectorXd q(5);
    for (int i = 0; i < 5; ++i) q[i] = js.position[static_cast<std::size_t>(i)];
    const Eigen::Isometry3d wMt = sim.world().link_pose("torso");
    const Eigen::Vector3d nominal = (wMt * arm.fk(q)).translation();
    const Eigen::Vector3d truth = sim.world().link_pose("r_gripper").translation();
    errors.push_back((nominal - truth).norm());
  }
  double mean = 0, mx = 0;
  for (double e : errors) {
    mean += e / errors.size();
    mx = std::max(mx, e);
  }
  std::printf("nominal model + reported joints vs true hand at full reach, 20 seeds, sigma 2 deg: mean %.1f mm, max %.1f mm\n",
              mean * 1000, mx * 1000);
  EXPECT_GT(mean, 0.01);  // centimetres
  EXPECT_LT(mean, 0.06);
}

TEST(Simulator, GraspCriterionLiftedFiveCentimetresHeldTwoSeconds) {
  // The default lab: the robot placed so that the box is 0.28 m ahead and
  // 0.22 m to the right of its torso, the hand over the box.
  Scenario s = test::hand_over_box(0.0);
  s.start_joints["RHand"] = 1.0;
  Simulator sim(options(false), {});
  ASSERT_TRUE(sim.on_control(test::reset_message(s, 3)));
  hand_command_t close{};
  close.mode = hand_command_t::MODE_CLOSE;
  sim.on_hand_command(close);
  run(sim, 1.5);
  EXPECT_EQ(sim.outcome(), GraspMonitor::Outcome::None);
  for (int i = 0; i < static_cast<int>(0.8 / sim.world().dt()); ++i) {
    if (i % 10 == 0) sim.on_arm_command(arm_command({{"RShoulderPitch", -0.25}}, sim.utime()));
    sim.step();
  }
  sim.on_arm_command(arm_command({}, sim.utime()));
  run(sim, 1.0);
  EXPECT_EQ(sim.outcome(), GraspMonitor::Outcome::Lifting);
  run(sim, 1.2);
  EXPECT_EQ(sim.outcome(), GraspMonitor::Outcome::Success);
  EXPECT_GE(sim.status().box_lift, 0.05);
}

TEST(Simulator, InvalidResetIsRefusedAndTheWorldKept) {
  Simulator sim(options(false), {});
  sim_control_t c;
  c.command = sim_control_t::COMMAND_RESET;
  c.seed = 1;
  c.scenario = unset_scenario_message(false);
  c.scenario.box_mass = -1;
  std::string why;
  EXPECT_FALSE(sim.on_control(c, &why));
  EXPECT_NE(why.find("mass"), std::string::npos);
  c.scenario = unset_scenario_message(false);
  c.scenario.box_xy_yaw[0] = 5.0;  // not on the table
  EXPECT_FALSE(sim.on_control(c, &why));
  c.command = 42;
  EXPECT_FALSE(sim.on_control(c, &why));
}

// Each image carries the wall instants of its capture and of its hand-over to
// LCM (vsgrasp-trials --latency splits its camera stage there), in that order.
TEST(Simulator, ImagesCarryTheirCaptureAndPublishWallStamps) {
  std::vector<image_t> images;
  SimOutputs out;
  out.camera = [&](const image_t& img, const camera_info_t&) { images.push_back(img); };
  Simulator sim(options(true), out);
  const int64_t frame = sim.advance_frame();
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0].utime, frame);
  std::map<std::string, int64_t> stamp;
  for (const auto& m : images[0].metadata) stamp[m.key] = std::stoll(std::string(m.value.begin(), m.value.end()));
  EXPECT_EQ(images[0].nmetadata, static_cast<int32_t>(images[0].metadata.size()));
  ASSERT_EQ(stamp.count("capture_wall_utime"), 1u);
  ASSERT_EQ(stamp.count("publish_wall_utime"), 1u);
  EXPECT_GT(stamp["capture_wall_utime"], 0);
  // The render lies between the two: the hand-over is after the capture.
  EXPECT_GT(stamp["publish_wall_utime"], stamp["capture_wall_utime"]);
}

// Real time renders the next capture in the wait before its step: the image
// is the one the step would have rendered (same pixels, same noise draw), with
// the step's wall instant as its capture stamp.
TEST(Simulator, ImageRenderedAheadIsTheImageOfItsStep) {
  // Instants an hour from now (system clock, us): the simulator is ahead of them.
  const int64_t now = std::chrono::duration_cast<std::chrono::microseconds>(
                          std::chrono::system_clock::now().time_since_epoch()).count();
  static int64_t kLater = 0;
  kLater = now + 3'600'000'000LL;
  auto frames = [](bool ahead) {
    std::vector<image_t> images;
    SimOutputs out;
    out.camera = [&](const image_t& img, const camera_info_t&) { images.push_back(img); };
    Simulator sim(options(true), out);
    sim_control_t reset;
    reset.command = sim_control_t::COMMAND_RESET;
    reset.seed = 7;
    reset.scenario = unset_scenario_message(false);
    EXPECT_TRUE(sim.on_control(reset));
    const std::map<std::string, double> v = {{"RShoulderPitch", -0.4}, {"RElbowRoll", 0.5}};
    for (int i = 0; i < 40 && images.size() < 3; ++i) {
      sim.on_arm_command(arm_command(v, sim.utime()));
      if (ahead) sim.render_ahead(kLater + i);
      sim.step();
    }
    return images;
  };
  const std::vector<image_t> plain = frames(false), ahead = frames(true);
  ASSERT_EQ(plain.size(), 3u);
  ASSERT_EQ(ahead.size(), 3u);
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(ahead[i].utime, plain[i].utime);
    EXPECT_TRUE(ahead[i].data == plain[i].data) << "image " << i;
  }
  EXPECT_NE(plain[1].data, plain[2].data);  // the arm moved between them
  auto capture_stamp = [](const image_t& img) {
    for (const auto& m : img.metadata)
      if (m.key == "capture_wall_utime") return std::stoll(std::string(m.value.begin(), m.value.end()));
    return 0LL;
  };
  // Captured at steps 0, 16 and 32 (15 fps, 240 Hz), each stamped with the instant given before its step.
  EXPECT_EQ(capture_stamp(ahead[0]), kLater);
  EXPECT_EQ(capture_stamp(ahead[1]), kLater + 16);
  EXPECT_EQ(capture_stamp(ahead[2]), kLater + 32);
  EXPECT_GE(capture_stamp(plain[1]), now);  // not rendered ahead: stamped at the capture
  EXPECT_LT(capture_stamp(plain[1]), kLater);
}

// An instant already past (the simulator behind the wall clock) is not
// stamped: the capture is when the render starts, as without rendering ahead.
TEST(Simulator, ImageRenderedAheadOfAPastInstantIsStampedAtItsRender) {
  std::vector<image_t> images;
  SimOutputs out;
  out.camera = [&](const image_t& img, const camera_info_t&) { images.push_back(img); };
  Simulator sim(options(true), out);
  const int64_t before = std::chrono::duration_cast<std::chrono::microseconds>(
                             std::chrono::system_clock::now().time_since_epoch()).count();
  sim.render_ahead(before - 500'000);
  sim.step();
  ASSERT_EQ(images.size(), 1u);
  int64_t stamp = 0;
  for (const auto& m : images[0].metadata)
    if (m.key == "capture_wall_utime") stamp = std::stoll(std::string(m.value.begin(), m.value.end()));
  EXPECT_GE(stamp, before);
}
