// vsgrasp-trials --start: the stage-2 calibration campaign. A reset keeps the
// profile's robot (latency, joint errors, light, distractor) and takes the
// start (the robot's and the box's poses) another profile draws with the seed.
#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.hpp"
#include "vsgrasp/sim_scenario/scenario.hpp"
#include "vsgrasp/trials/job.hpp"
#include "vsgrasp/trials/options.hpp"

using namespace vsgrasp;
using namespace vsgrasp::trials;

namespace {
ParseResult parse(const std::vector<std::string>& extra) {
  std::vector<std::string> a = {"--trials", "2", "--seed", "5", "--mode", "open-loop", "--out", "d", "--profile", "paper"};
  a.insert(a.end(), extra.begin(), extra.end());
  return parse_trials_arguments(a);
}
sim::Scenario drawn(const std::string& profile, int64_t seed) {
  sim_scenario_t m = sim::unset_scenario_message(true);
  m.profile = profile;
  return sim::scenario_from_message(m, seed);
}
}  // namespace

TEST(TrialsStart, TheOptionTakesAProfileName) {
  const ParseResult lab = parse({"--start", "lab"});
  ASSERT_EQ(lab.exit_code, -1) << lab.output;
  EXPECT_EQ(lab.options.start, "lab");
  EXPECT_EQ(lab.options.profile, "paper");
  const ParseResult none = parse({});
  ASSERT_EQ(none.exit_code, -1) << none.output;
  EXPECT_EQ(none.options.start, "");
  const ParseResult bad = parse({"--start", "moon"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--start"), std::string::npos) << bad.output;
}

TEST(TrialsStart, TheResetTakesTheStartsPosesAndTheProfilesRobot) {
  for (int64_t seed : {11, 12, 300}) {
    const sim_control_t reset = make_sim_reset(seed, 1000000, "paper", 0, "lab");
    const sim::Scenario s = sim::scenario_from_message(reset.scenario, reset.seed);
    const sim::Scenario lab = drawn("lab", seed), paper = drawn("paper", seed);
    // The lab's start of this seed: the robot a few cm from the origin, the box near the edge.
    EXPECT_EQ(s.box_x, lab.box_x) << seed;
    EXPECT_EQ(s.box_y, lab.box_y) << seed;
    EXPECT_EQ(s.box_yaw, lab.box_yaw) << seed;
    EXPECT_EQ(s.robot_x, lab.robot_x) << seed;
    EXPECT_EQ(s.robot_y, lab.robot_y) << seed;
    EXPECT_EQ(s.robot_yaw, lab.robot_yaw) << seed;
    EXPECT_LE(std::abs(s.robot_x), 0.05);
    EXPECT_GT(paper.table_near_x - paper.robot_x, 0.5 - 1e-9);  // where the paper would have started it
    // Everything else is the paper's world of this seed.
    EXPECT_EQ(s.profile, "paper");
    EXPECT_EQ(s.image_latency, paper.image_latency) << seed;
    EXPECT_EQ(s.camera_fps, paper.camera_fps);
    EXPECT_EQ(s.backlash, paper.backlash) << seed;
    EXPECT_EQ(s.gravity_sag, paper.gravity_sag) << seed;
    EXPECT_EQ(s.calibration_sigma, paper.calibration_sigma);
    EXPECT_EQ(s.light_intensity, paper.light_intensity) << seed;
    EXPECT_EQ(s.distractor, paper.distractor) << seed;
    EXPECT_TRUE(sim::distractor_clear_of_box(s, sim::kDistractorClearance)) << seed;
  }
  // Without --start (or with the profile's own) the reset leaves the poses to the simulator's draw.
  for (const std::string start : {"", "paper"}) {
    const sim_control_t r = make_sim_reset(11, 1000000, "paper", 0, start);
    EXPECT_TRUE(std::isnan(r.scenario.robot_xy_yaw[0]));
    EXPECT_TRUE(std::isnan(r.scenario.box_xy_yaw[1]));
  }
}
