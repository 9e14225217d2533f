// vsgrasp-sim as a process on a private LCM URL: lockstep determinism,
// rates in real time, paused stepping, and clear failures on broken models.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "support/test_support.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/joint_command_t.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/lcm/handle_until.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/sim_truth_t.hpp"

using namespace vsgrasp;
using namespace vsgrasp::test;
using namespace std::chrono_literals;

namespace {
std::vector<std::string> sim_argv(const std::string& url, std::vector<std::string> extra) {
  std::vector<std::string> a = {binary_path("vsgrasp-sim"), "--lcm-url", url, "--models", source_path("models")};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// Plays a servo: answers every image with an arm command that depends only
// on the frame index, and records the true hand position of every frame.
std::vector<double> lockstep_trace(int frames) {
  const std::string url = private_lcm_url();
  LcmNode node(url);
  std::vector<double> trace;
  int answered = 0;
  node.subscribe<image_t>("CAMERA_BOTTOM", [&](const image_t& img, const MessageInfo&) {
    joint_command_t c;
    c.utime = img.utime;
    c.source_utime = img.utime;
    c.name = {"RShoulderPitch", "RElbowRoll", "RWristYaw"};
    c.velocity = {-0.4 * std::sin(answered * 0.3), 0.3, 0.5 * std::cos(answered * 0.1)};
    c.num_joints = 3;
    node.publish("ARM_COMMAND", c);
    ++answered;
  });
  node.subscribe<sim_truth_t>("SIM_TRUTH", [&](const sim_truth_t& t, const MessageInfo&) {
    for (double v : t.wMh.translation) trace.push_back(v);
    trace.insert(trace.end(), t.position.begin(), t.position.end());
  });
  Subprocess sim(sim_argv(url, {"--lockstep", "--seed", "7", "--randomise", "--format", "gray",
                                "--duration", std::to_string(frames / 15.0 + 0.01)}));
  const int64_t end = wall_utime() + 60000000;
  while (sim.running() && wall_utime() < end) node.handle(0.02);
  EXPECT_EQ(sim.wait(10s), 0) << sim.output();
  while (node.handle(0.05) > 0) {
  }
  EXPECT_NE(sim.output().find(" 0 lockstep time-outs"), std::string::npos) << sim.output();
  return trace;
}
}  // namespace

TEST(SimProcess, LockstepSameSeedGivesIdenticalTruthTrace) {
  const auto a = lockstep_trace(45), b = lockstep_trace(45);
  ASSERT_GE(a.size(), 45u * 11);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "traces diverge at value " << i;
}

TEST(SimProcess, RealtimeRatesAndPausedStepping) {
  const std::string url = private_lcm_url();
  LcmNode node(url);
  int images = 0, infos = 0, states = 0;
  int64_t first_state = 0, last_state = 0;
  node.subscribe<image_t>("CAMERA_BOTTOM", [&](const image_t& img, const MessageInfo&) {
    ++images;
    EXPECT_EQ(img.width, 640);
    EXPECT_EQ(img.height, 480);
  });
  node.subscribe<camera_info_t>("CAMERA_BOTTOM_INFO", [&](const camera_info_t& i, const MessageInfo&) {
    ++infos;
    EXPECT_DOUBLE_EQ(i.K[0], 617.42);
    EXPECT_EQ(i.distortion_model, "plumb_bob");
  });
  node.subscribe<joint_state_t>("ROBOT_STATE", [&](const joint_state_t& s, const MessageInfo&) {
    if (!states++) first_state = s.utime;
    last_state = s.utime;
  });
  Subprocess sim(sim_argv(url, {"--realtime", "--duration", "2.0"}));
  const int64_t end = wall_utime() + 30000000;
  while (sim.running() && wall_utime() < end) node.handle(0.02);
  ASSERT_EQ(sim.wait(10s), 0) << sim.output();
  while (node.handle(0.05) > 0) {
  }
  EXPECT_NEAR(images, 30, 2);  // 15 fps for 2 s
  EXPECT_EQ(infos, images);
  const double span = (last_state - first_state) * 1e-6;
  EXPECT_NEAR(states / span, 50.0, 3.0);

  // Paused, then three camera periods on order. Ready once the paused
  // simulator's SIM_STATUS arrives: it listens to SIM_CONTROL by then.
  int paused_statuses = 0;
  node.subscribe<sim_status_t>("SIM_STATUS", [&](const sim_status_t& st, const MessageInfo&) {
    if (st.paused) ++paused_statuses;
  });
  images = 0;
  Subprocess paused(sim_argv(url, {"--paused", "--duration", "5"}));
  ASSERT_TRUE(handle_until(node, [&] { return paused_statuses > 0; }, 30))
      << "no paused SIM_STATUS in 30 s\n" << paused.output();
  EXPECT_EQ(images, 0) << "a paused simulator sent images";
  sim_control_t step;
  step.utime = wall_utime();
  step.command = sim_control_t::COMMAND_STEP;
  step.nsteps = 3;
  step.seed = 0;
  step.scenario.randomise = false;
  step.scenario.num_start_joints = 0;
  node.publish("SIM_CONTROL", step);
  ASSERT_TRUE(handle_until(node, [&] { return images >= 3; }, 10)) << images << " images\n" << paused.output();
  // Paused again after the third: the next paused SIM_STATUS comes after it
  // (one socket, in order), and no fourth image before it.
  const int before = paused_statuses;
  ASSERT_TRUE(handle_until(node, [&] { return paused_statuses > before; }, 10))
      << "not paused again after 3 steps\n" << paused.output();
  EXPECT_EQ(images, 3);
  paused.terminate();
}

TEST(SimProcess, BrokenUrdfAndMissingTextureExitWithCode2) {
  const std::string dir = ::testing::TempDir();
  const std::string urdf = dir + "/broken.urdf";
  std::ofstream(urdf) << "<robot name='x'><link name='a'/><joint name='j' type='revolute'></robot>";
  Subprocess a(sim_argv(private_lcm_url(), {"--urdf", urdf}));
  EXPECT_EQ(a.wait(20s), 2) << a.output();
  EXPECT_NE(a.output().find(urdf), std::string::npos) << a.output();

  Subprocess b(sim_argv(private_lcm_url(), {"--box-texture", dir + "/none.png"}));
  EXPECT_EQ(b.wait(20s), 2) << b.output();
  EXPECT_NE(b.output().find(dir + "/none.png"), std::string::npos) << b.output();

  const std::string plate = dir + "/plate.yaml";
  std::ofstream(plate) << "plate:\n  size: [0.05]\n";
  Subprocess c(sim_argv(private_lcm_url(), {"--plate", plate}));
  EXPECT_EQ(c.wait(20s), 2) << c.output();
  EXPECT_NE(c.output().find(plate + ":2: key 'plate.size'"), std::string::npos) << c.output();
}
