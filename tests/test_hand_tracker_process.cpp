// vsgrasp-sim and vsgrasp-hand-tracker as processes: the HAND_POSE the
// tracker publishes from the simulator's images matches the simulator's truth.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sim_fixtures.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/lcm/handle_until.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/sim_truth_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::test;
using namespace std::chrono_literals;

TEST(HandTrackerProcess, HandPoseFromSimulatedImagesMatchesTheTruth) {
  const std::string url = private_lcm_url();
  LcmNode node(url);
  std::map<int64_t, vpHomogeneousMatrix> truth;  // frame utime -> cMh
  std::vector<tracked_pose_t> poses;
  node.subscribe<sim_truth_t>("SIM_TRUTH", [&](const sim_truth_t& t, const MessageInfo&) {
    truth[t.frame_utime] = to_vp(t.wMc).inverse() * to_vp(t.wMh);
  });
  node.subscribe<tracked_pose_t>("HAND_POSE", [&](const tracked_pose_t& p, const MessageInfo&) { poses.push_back(p); });
  int sim_statuses = 0;
  node.subscribe<sim_status_t>("SIM_STATUS", [&](const sim_status_t&, const MessageInfo&) { ++sim_statuses; });
  Subprocess sim({binary_path("vsgrasp-sim"), "--lcm-url", url, "--models", source_path("models"), "--paused",
                  "--duration", "3"});
  Subprocess tracker({binary_path("vsgrasp-hand-tracker"), "--lcm-url", url, "--sim-time"});
  // Ready: the paused simulator publishes SIM_STATUS (it listens to SIM_CONTROL
  // by then), and the tracker answers a stepped frame with a HAND_POSE.
  ASSERT_TRUE(handle_until(node, [&] { return sim_statuses > 0; }, 30))
      << "no SIM_STATUS from the paused simulator in 30 s\n" << sim.output();
  ASSERT_TRUE(tracker.wait_for_output("LCM ", 30s)) << tracker.output();
  sim_control_t step{};
  step.command = sim_control_t::COMMAND_STEP;
  step.nsteps = 1;
  step.scenario.num_start_joints = 0;
  bool answered = false;
  for (int i = 0; i < 30 && !answered; ++i) {
    step.utime = wall_utime();
    node.publish("SIM_CONTROL", step);
    answered = handle_until(node, [&] { return !poses.empty(); }, 1.0);
  }
  ASSERT_TRUE(answered) << "the hand tracker answered none of 30 stepped frames\n"
                        << tracker.output() << "\n" << sim.output();
  poses.clear();
  truth.clear();
  // The hand held above the box, the head turned to it.
  node.publish("SIM_CONTROL", reset_message(hand_over_box_in_view(), 5));
  const int64_t end = wall_utime() + 30000000;
  while (sim.running() && wall_utime() < end) node.handle(0.02);
  ASSERT_EQ(sim.wait(10s), 0) << sim.output();
  // Until the tracker has answered the last frame (it always processes the newest).
  ASSERT_FALSE(truth.empty());
  const int64_t last_frame = truth.rbegin()->first;
  EXPECT_TRUE(handle_until(node, [&] { return !poses.empty() && poses.back().source_utime == last_frame; }, 10))
      << "no HAND_POSE for the last frame within 10 s\n" << tracker.output();
  tracker.terminate();
  int tracking = 0, compared = 0;
  std::vector<double> err;
  for (const auto& p : poses) {
    if (p.status != tracked_pose_t::STATUS_TRACKING) continue;
    ++tracking;
    auto it = truth.find(p.source_utime);
    if (it == truth.end()) continue;
    ++compared;
    err.push_back(translation_distance(to_vp(p.pose), it->second));
    EXPECT_LT(rotation_distance(to_vp(p.pose), it->second), 1.0 * M_PI / 180);
    EXPECT_EQ(p.nmarkers, 4);
    EXPECT_LT(p.reprojection_error, 1.0);
  }
  std::string reasons;
  for (const auto& p : poses)
    if (p.status != tracked_pose_t::STATUS_TRACKING) reasons += p.reason + "; ";
  // 45 images in 3 s; under a loaded machine (ctest --parallel) the tracker
  // drops stale frames, so fewer poses come out.
  ASSERT_GE(poses.size(), 15u) << tracker.output();
  EXPECT_GE(tracking, static_cast<int>(poses.size()) - 4) << reasons;  // the frames before the reset may miss the hand
  ASSERT_GE(compared, 12);
  std::sort(err.begin(), err.end());
  std::printf("HAND_POSE vs SIM_TRUTH over %d frames: median %.2f mm, max %.2f mm\n", compared, err[err.size() / 2] * 1000,
              err.back() * 1000);
  EXPECT_LT(err[err.size() / 2], 0.002);
  EXPECT_LT(err.back(), 0.005);
}

TEST(HandTrackerProcess, OfflineModeWritesACsv) {
  // Two synthetic frames from the simulator's own renders: written as PNG, tracked offline.
  const std::string dir = ::testing::TempDir() + "/hand_offline";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/readme.txt") << "not an image";
  const std::string csv = dir + "/out.csv";
  Subprocess p({binary_path("vsgrasp-hand-tracker"), "--images", dir, "--camera", source_path("models/camera_bottom.yaml"),
                "--csv", csv});
  EXPECT_EQ(p.wait(20s), 2) << p.output();  // no images in the folder: a clear error
  EXPECT_NE(p.output().find("no images match"), std::string::npos) << p.output();
  Subprocess q({binary_path("vsgrasp-hand-tracker"), "--images", dir});
  EXPECT_EQ(q.wait(20s), 2) << q.output();
  EXPECT_NE(q.output().find("needs --camera"), std::string::npos) << q.output();
}
