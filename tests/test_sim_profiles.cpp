// The simulator's scenario profiles: lab draws the worlds it drew before the
// profiles, paper draws inside its ranges, an unknown profile is refused, the
// camera's rate and latency follow the profile at each reset, the joint errors
// (backlash, gravity sag) do what they say, the distractor stands clear of the
// box and is drawn, and the shadows are real shadows.
#include <gtest/gtest.h>

#include <map>

#include <opencv2/imgproc.hpp>

#include "sim_fixtures.hpp"
#include "vsgrasp/sim_app/scene_renderer.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/sim_physics/sim_world.hpp"
#include "vsgrasp/sim_render/look_at.hpp"

using namespace vsgrasp;
using namespace vsgrasp::sim;

namespace {

SimulatorOptions options(bool camera) {
  SimulatorOptions o = options_for_models(test::source_path("models"), true);
  o.camera = camera;
  return o;
}

Scenario drawn(const std::string& profile, int64_t seed) {
  sim_scenario_t m = unset_scenario_message(true);
  m.profile = profile;
  return scenario_from_message(m, seed);
}

sim_control_t reset_to(const sim_scenario_t& scenario, int64_t seed) {
  sim_control_t c;
  c.utime = 0;
  c.command = sim_control_t::COMMAND_RESET;
  c.seed = seed;
  c.scenario = scenario;
  c.nsteps = 0;
  return c;
}

joint_command_t arm_command(const std::map<std::string, double>& v, int64_t utime) {
  joint_command_t c;
  c.utime = utime;
  c.source_utime = utime;
  for (const auto& [n, x] : v) {
    c.name.push_back(n);
    c.velocity.push_back(x);
  }
  c.num_joints = static_cast<int32_t>(c.name.size());
  return c;
}

double mean_grey(const cv::Mat& bgr, const cv::Rect& r) {
  cv::Mat g;
  cv::cvtColor(bgr(r), g, cv::COLOR_BGR2GRAY);
  return cv::mean(g)[0];
}

}  // namespace

// Values drawn for seeds 11 and 12 before the profiles existed (printed from
// the library of commit 45f2e41): the lab must keep drawing exactly these.
TEST(SimProfiles, LabDrawsTheWorldsItDrewBefore) {
  for (const std::string profile : {"", "lab"}) {
    const Scenario s = drawn(profile, 11);
    EXPECT_EQ(s.profile, "lab");
    EXPECT_DOUBLE_EQ(s.box_x, 0.50994278675626736);
    EXPECT_DOUBLE_EQ(s.box_y, -0.020783345892380928);
    EXPECT_DOUBLE_EQ(s.box_yaw, -0.19150043714978793);
    EXPECT_DOUBLE_EQ(s.robot_x, 0.019862808649614955);
    EXPECT_DOUBLE_EQ(s.robot_y, -0.070606578652617033);
    EXPECT_DOUBLE_EQ(s.robot_yaw, -0.064804520334098906);
    EXPECT_DOUBLE_EQ(s.velocity_lag, 0.041203429871128294);
    EXPECT_DOUBLE_EQ(s.light_intensity, 1.2103490049902517);
    EXPECT_DOUBLE_EQ(s.light_direction[1], -0.77108516512974534);
    EXPECT_DOUBLE_EQ(s.exposure_gain, 1.1539580011502566);
    EXPECT_DOUBLE_EQ(s.image_noise_sigma, 1.4858711314001347);
    EXPECT_DOUBLE_EQ(s.blur_sigma, 0.20595173743415765);
    // Nothing of the paper's conditions.
    EXPECT_EQ(s.camera_fps, 15.0);
    EXPECT_EQ(s.image_latency, 0.0);
    EXPECT_EQ(s.backlash, 0.0);
    EXPECT_EQ(s.gravity_sag, 0.0);
    EXPECT_EQ(s.light_drift, 0.0);
    EXPECT_FALSE(s.shadows);
    EXPECT_EQ(s.distractor, sim_scenario_t::DISTRACTOR_NONE);
    EXPECT_DOUBLE_EQ(s.calibration_sigma, 0.0349066);
  }
  const Scenario s12 = drawn("lab", 12);
  EXPECT_DOUBLE_EQ(s12.box_x, 0.51123327122273388);
  EXPECT_DOUBLE_EQ(s12.box_yaw, -0.49133602067616283);
  EXPECT_DOUBLE_EQ(s12.robot_y, 0.048173696135996688);
  EXPECT_DOUBLE_EQ(s12.blur_sigma, 0.31185842970065986);
}

TEST(SimProfiles, PaperDrawsInsideItsRanges) {
  int box_left = 0, box_right = 0, turned_far = 0, far = 0, cylinders = 0, boxes = 0, big_yaw = 0;
  for (int64_t seed = 1; seed <= 300; ++seed) {
    const Scenario s = drawn("paper", seed);
    ASSERT_EQ(s.profile, "paper");
    const double from_edge = s.table_near_x - s.robot_x;
    EXPECT_GE(from_edge, 0.5);
    EXPECT_LE(from_edge, 1.5);
    EXPECT_LE(std::abs(s.robot_yaw), 0.5236 + 1e-9);
    EXPECT_GE(s.image_latency, 0.12);
    EXPECT_LE(s.image_latency, 0.20);
    EXPECT_LE(s.camera_fps, 10.0);
    EXPECT_GE(s.light_intensity, 0.35);
    EXPECT_LE(s.light_intensity, 1.5);
    EXPECT_TRUE(s.shadows);
    EXPECT_GT(s.backlash, 0.0);
    EXPECT_GT(s.gravity_sag, 0.0);
    EXPECT_GE(s.calibration_sigma, 0.0349066);
    EXPECT_GE(s.box_x, 0.49);
    EXPECT_LE(s.box_x, 0.56);
    EXPECT_LE(std::abs(s.box_y), 0.40);
    ASSERT_NE(s.distractor, sim_scenario_t::DISTRACTOR_NONE);
    EXPECT_TRUE(distractor_clear_of_box(s, kDistractorClearance)) << "seed " << seed;
    const double r = distractor_radius(s);
    EXPECT_GE(s.distractor_x - r, s.table_near_x + 0.12 - 1e-9);  // off the strip the robot reaches over
    EXPECT_LE(s.distractor_x, s.table_near_x + 0.45);
    EXPECT_LE(std::abs(s.distractor_y) + r, s.table_width / 2);
    box_left += s.box_y > 0.25;
    box_right += s.box_y < -0.25;
    far += from_edge > 1.3;
    turned_far += std::abs(s.robot_yaw) > 0.4;
    big_yaw += std::abs(s.box_yaw) > 2.0;
    cylinders += s.distractor == sim_scenario_t::DISTRACTOR_CYLINDER;
    boxes += s.distractor == sim_scenario_t::DISTRACTOR_BOX;
    // The same seed, the same world; and the message of a scenario asks for exactly it.
    const Scenario again = drawn("paper", seed);
    EXPECT_EQ(again.box_y, s.box_y);
    EXPECT_EQ(again.distractor_x, s.distractor_x);
    const Scenario back = scenario_from_message(scenario_to_message(s), seed + 1000);
    EXPECT_EQ(back.profile, s.profile);
    EXPECT_EQ(back.image_latency, s.image_latency);
    EXPECT_EQ(back.camera_fps, s.camera_fps);
    EXPECT_EQ(back.backlash, s.backlash);
    EXPECT_EQ(back.gravity_sag, s.gravity_sag);
    EXPECT_EQ(back.light_drift, s.light_drift);
    EXPECT_EQ(back.shadows, s.shadows);
    EXPECT_EQ(back.distractor, s.distractor);
    EXPECT_EQ(back.distractor_y, s.distractor_y);
    EXPECT_EQ(back.distractor_yaw, s.distractor_yaw);
    EXPECT_EQ(back.distractor_size[2], s.distractor_size[2]);
    EXPECT_EQ(back.box_yaw, s.box_yaw);
    EXPECT_EQ(back.robot_x, s.robot_x);
  }
  // The ranges are used, not just respected.
  EXPECT_GT(box_left, 20);
  EXPECT_GT(box_right, 20);
  EXPECT_GT(far, 20);
  EXPECT_GT(turned_far, 20);
  EXPECT_GT(big_yaw, 20);
  EXPECT_GT(cylinders, 50);
  EXPECT_GT(boxes, 50);
}

TEST(SimProfiles, AnUnknownProfileIsRefused) {
  sim_scenario_t m = unset_scenario_message(true);
  m.profile = "moon";
  EXPECT_THROW(scenario_from_message(m, 1), std::invalid_argument);
  Simulator sim(options(false), {});
  sim.reset(drawn("lab", 3), 3);
  const double box_y = sim.world().scenario().box_y;
  const uint64_t rejected = sim.rejected_commands();
  std::string why;
  EXPECT_FALSE(sim.on_control(reset_to(m, 5), &why));
  EXPECT_NE(why.find("unknown scenario profile 'moon'"), std::string::npos) << why;
  EXPECT_EQ(sim.rejected_commands(), rejected + 1);
  EXPECT_EQ(sim.world().scenario().box_y, box_y);  // the world kept
  SimulatorOptions bad = options(false);
  bad.default_profile = "moon";
  EXPECT_THROW(Simulator(bad, {}), std::invalid_argument);
}

// Capture at t, publication at t + L (sim time), every 1/fps; options win.
// The SIM_TRUTH published with an image is the world of its capture.
TEST(SimProfiles, LatencyAndFrameRateFollowTheProfileAtReset) {
  struct Frame {
    int64_t published, captured;
  };
  std::vector<Frame> frames;
  std::vector<sim_truth_t> truths;
  std::vector<std::pair<int64_t, pose_t>> cameras;  // the true camera at each step's start
  SimOutputs out;
  Simulator* running = nullptr;
  out.truth = [&](const sim_truth_t& t) {
    frames.push_back({running->utime(), t.frame_utime});
    truths.push_back(t);
  };
  Simulator sim(options(false), out);
  running = &sim;
  EXPECT_EQ(sim.fps(), 15.0);
  EXPECT_EQ(sim.latency(), 0.0);
  sim_scenario_t m = unset_scenario_message(true);
  m.profile = "paper";
  ASSERT_TRUE(sim.on_control(reset_to(m, 21)));
  const double L = sim.world().scenario().image_latency;
  EXPECT_EQ(sim.fps(), 10.0);
  EXPECT_EQ(sim.latency(), L);
  EXPECT_GE(L, 0.12);
  frames.clear();
  truths.clear();
  const int64_t start = sim.utime();
  // The head turns, so that the camera of each instant differs.
  joint_command_t head;
  head.num_joints = 1;
  head.name = {"HeadYaw"};
  head.velocity = {0.3};
  std::map<int64_t, Eigen::Isometry3d> camera_at;  // the true camera at each step's start (a capture's instant)
  const std::string camera_link = options(false).camera_spec.link;
  for (int i = 0; i < 240; ++i) {  // 1 s
    head.utime = head.source_utime = sim.utime();
    sim.on_head_command(head);
    camera_at[sim.utime()] = sim.world().link_pose(camera_link);
    sim.step();
  }
  ASSERT_GE(frames.size(), 7u);
  ASSERT_EQ(truths.size(), frames.size());
  int compared = 0;
  for (const sim_truth_t& t : truths) {
    EXPECT_EQ(t.utime, t.frame_utime);  // the world of the capture instant
    const auto it = camera_at.find(t.frame_utime);
    if (it == camera_at.end()) continue;  // captured at the reset, before the loop
    const Eigen::Vector3d p(t.wMc.translation[0], t.wMc.translation[1], t.wMc.translation[2]);
    EXPECT_LT((p - it->second.translation()).norm(), 1e-9);
    const Eigen::Quaterniond q(t.wMc.quaternion[0], t.wMc.quaternion[1], t.wMc.quaternion[2], t.wMc.quaternion[3]);
    EXPECT_LT(q.angularDistance(Eigen::Quaterniond(it->second.rotation())), 1e-6)
        << "the camera of the capture, not of the publication " << L << " s later";
    ++compared;
  }
  EXPECT_GE(compared, 6);
  EXPECT_EQ(frames.front().captured, start);  // the first image is captured at the reset
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double delay = (frames[i].published - frames[i].captured) * 1e-6;
    EXPECT_GE(delay, L - 1e-6);
    EXPECT_LT(delay, L + sim.world().dt() + 1e-6);  // at the first physics step after capture + L
    if (i > 0) {
      EXPECT_NEAR((frames[i].captured - frames[i - 1].captured) * 1e-6, 0.1, 1e-3);
    }
  }
  // Back to the lab: 15 fps, no latency.
  ASSERT_TRUE(sim.on_control(reset_to(unset_scenario_message(true), 21)));
  EXPECT_EQ(sim.fps(), 15.0);
  EXPECT_EQ(sim.latency(), 0.0);
  // Explicit options win over the profile.
  SimulatorOptions fixed = options(false);
  fixed.fps = 12;
  fixed.latency = 0.05;
  Simulator fixed_sim(fixed, {});
  ASSERT_TRUE(fixed_sim.on_control(reset_to(m, 21)));
  EXPECT_EQ(fixed_sim.fps(), 12.0);
  EXPECT_EQ(fixed_sim.latency(), 0.05);
}

// Backlash: after a reversal of the velocity command the motor (the encoder)
// turns at once, the link only once the motor has crossed the dead band.
TEST(SimProfiles, BacklashHoldsTheLinkUntilTheDeadBandIsCrossed) {
  Scenario s;
  s.backlash = 0.05;
  SimWorld w(test::pepper_model());
  w.reset(s);
  const std::string j = "RWristYaw";
  const double v = 0.2, dt = w.dt();
  auto run = [&](double qdot, double seconds) {
    w.set_joint_velocity(j, qdot);
    for (int i = 0; i < static_cast<int>(std::lround(seconds / dt)); ++i) w.step();
  };
  run(v, 0.6);
  const double q_rev = w.joint_position(j), enc_rev = w.encoder_position(j);
  EXPECT_NEAR(enc_rev - q_rev, 0.025, 0.004);  // pushing +: the motor leads by half the play
  run(-v, 0.2);                                // 0.04 rad of motor travel: inside the 0.05 rad band
  EXPECT_NEAR(w.joint_position(j), q_rev, 0.005);
  EXPECT_NEAR(enc_rev - w.encoder_position(j), 0.04, 0.004);
  run(-v, 0.3);  // 0.5 s after the reversal: the link has turned for 0.25 s
  EXPECT_NEAR(q_rev - w.joint_position(j), v * 0.25, 0.01);
  EXPECT_NEAR(w.encoder_position(j) - w.joint_position(j), -0.025, 0.004);
  // Without backlash the link follows at once.
  SimWorld plain(test::pepper_model());
  plain.reset(Scenario());
  plain.set_joint_velocity(j, v);
  for (int i = 0; i < 144; ++i) plain.step();
  const double p_rev = plain.joint_position(j);
  plain.set_joint_velocity(j, -v);
  for (int i = 0; i < 48; ++i) plain.step();
  EXPECT_GT(p_rev - plain.joint_position(j), 0.02);
  EXPECT_EQ(plain.encoder_position(j), plain.joint_position(j));
}

// Gravity sag: with the arm held out, ROBOT_STATE reports the motor's side,
// which differs from the sagging link by the compliance times the load.
TEST(SimProfiles, GravitySagOffsetsTheReportedShoulderByComplianceTimesLoad) {
  Scenario s;
  s.calibration_sigma = 0;
  s.encoder_noise = 0;
  s.gravity_sag = 0.03;  // rad per N m
  s.start_joints = {{"RShoulderPitch", 0.1}, {"RElbowRoll", 0.3}};  // arm forward, nearly horizontal
  Simulator sim(options(false), {});
  sim.reset(s, 1);
  for (int i = 0; i < 480; ++i) {  // 2 s, holding (zero commands)
    sim.on_arm_command(arm_command({{"RShoulderPitch", 0.0}}, sim.utime()));
    sim.step();
  }
  const joint_state_t js = sim.robot_state();
  const sim_truth_t t = sim.truth();
  auto at = [](const std::vector<std::string>& names, const std::vector<double>& v, const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return v[i];
    ADD_FAILURE() << n;
    return 0.0;
  };
  const std::string j = "RShoulderPitch";
  const double load = at(js.name, js.effort, j);
  const double expected = s.gravity_sag * load;
  EXPECT_GT(std::abs(load), 0.3);  // the arm's weight at a lever of ~0.2 m
  EXPECT_NEAR(at(js.name, js.position, j) - at(t.name, t.position, j), expected, 0.15 * std::abs(expected) + 2e-4);
  // The link has sagged from where it started; the report has not.
  EXPECT_NEAR(at(js.name, js.position, j), 0.1, 0.005);
  EXPECT_GT(std::abs(at(t.name, t.position, j) - 0.1), 0.5 * std::abs(expected));
  // A joint that does not sag reads true.
  EXPECT_NEAR(at(js.name, js.position, "RWristYaw"), at(t.name, t.position, "RWristYaw"), 1e-9);
}

TEST(SimProfiles, TheDistractorStandsClearOfTheBoxAndIsSimulated) {
  for (int64_t seed : {3, 4, 11, 12}) {
    const Scenario s = drawn("paper", seed);
    SimWorld w(test::pepper_model());
    w.reset(s);
    ASSERT_TRUE(w.has_distractor());
    for (int i = 0; i < 480; ++i) w.step();
    const Eigen::Isometry3d d = w.distractor_pose(), b = w.box_pose();
    // It rests upright on the table where it was drawn.
    EXPECT_NEAR(d.translation().x(), s.distractor_x, 0.003) << seed;
    EXPECT_NEAR(d.translation().y(), s.distractor_y, 0.003) << seed;
    EXPECT_NEAR(d.translation().z(), s.table_height + s.distractor_size[2] / 2, 0.003) << seed;
    // The box, too, stands where it was drawn.
    EXPECT_NEAR(b.translation().x(), s.box_x, 0.003) << seed;
    EXPECT_NEAR(b.translation().y(), s.box_y, 0.003) << seed;
    EXPECT_NEAR(b.translation().z(), s.table_height + s.box_size[2] / 2, 0.003) << seed;
    const double gap = std::hypot(d.translation().x() - b.translation().x(), d.translation().y() - b.translation().y());
    EXPECT_GT(gap, distractor_radius(s) + 0.5 * std::hypot(s.box_size[0], s.box_size[1]) + kDistractorClearance - 0.005);
  }
  // A scenario asking for an overlap is refused.
  sim_scenario_t m = unset_scenario_message(false);
  m.distractor = sim_scenario_t::DISTRACTOR_BOX;
  m.distractor_xy_yaw[0] = Scenario().box_x + 0.02;
  m.distractor_xy_yaw[1] = Scenario().box_y;
  EXPECT_THROW(scenario_from_message(m, 1), std::invalid_argument);
}

// Rendering: the distractor is drawn, and with shadows the box darkens the
// table behind it (away from the light), which it does not without; the
// drifting light moves that shadow.
TEST(SimProfiles, TheDistractorIsDrawnAndTheBoxCastsAShadowThatMoves) {
  Scenario s;
  s.box_yaw = 0;
  s.light_direction[0] = -std::cos(0.6);
  s.light_direction[1] = 0.0;
  s.light_direction[2] = std::sin(0.6);  // from -x, 34 deg up: the shadow falls along +x, 0.2 m long
  s.light_intensity = 1.0;
  s.distractor = sim_scenario_t::DISTRACTOR_CYLINDER;
  s.distractor_x = 0.62;
  s.distractor_y = 0.12;
  s.distractor_size[0] = s.distractor_size[1] = 0.08;
  s.distractor_size[2] = 0.12;
  SimulatorOptions o = options(true);
  Simulator sim(o, {});
  SceneRenderer& r = *sim.renderer();
  const PinholeCamera& cam = r.camera().pinhole;
  auto project = [&](const Eigen::Isometry3d& wMc, const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = wMc.inverse() * p;
    return cv::Point(static_cast<int>(cam.fx * c.x() / c.z() + cam.cx), static_cast<int>(cam.fy * c.y() / c.z() + cam.cy));
  };
  const double top = s.table_height;
  const Eigen::Isometry3d wMc = look_at(Eigen::Vector3d(0.62, -0.05, top + 0.6), Eigen::Vector3d(0.62, -0.02, top));
  auto patch = [&](const Eigen::Vector3d& p) {
    const cv::Point c = project(wMc, p);
    return cv::Rect(c.x - 4, c.y - 4, 9, 9);
  };
  const Eigen::Vector3d behind(s.box_x + 0.09, s.box_y, top + 0.001);  // in the box's shadow
  const Eigen::Vector3d aside(s.box_x + 0.09, s.box_y + 0.10, top + 0.001);  // clear of both shadows
  const Eigen::Vector3d on_distractor(s.distractor_x, s.distractor_y, top + s.distractor_size[2]);

  sim.reset(s, 1);
  const cv::Mat lit = r.render_pinhole(sim.world(), wMc);
  s.shadows = true;
  sim.reset(s, 1);
  const cv::Mat shadowed = r.render_pinhole(sim.world(), wMc);
  Scenario no_distractor = s;
  no_distractor.distractor = sim_scenario_t::DISTRACTOR_NONE;
  sim.reset(no_distractor, 1);
  const cv::Mat without = r.render_pinhole(sim.world(), wMc);

  EXPECT_LT(mean_grey(shadowed, patch(behind)), 0.8 * mean_grey(lit, patch(behind)));
  EXPECT_NEAR(mean_grey(shadowed, patch(aside)), mean_grey(lit, patch(aside)), 3.0);
  EXPECT_GT(cv::norm(shadowed(patch(on_distractor)), without(patch(on_distractor)), cv::NORM_L1) / 81, 20.0);

  // The light turns (0.5 rad/s for 2 s): the shadow leaves that spot.
  s.light_drift = 0.5;
  sim.reset(s, 1);
  for (int i = 0; i < 480; ++i) sim.world().step();
  const Eigen::Vector3d d = light_direction(s, sim.world().time());
  EXPECT_NEAR(std::atan2(d.y(), d.x()) - std::atan2(s.light_direction[1], s.light_direction[0]), -2 * M_PI + 1.0, 0.02);
  const cv::Mat later = r.render_pinhole(sim.world(), wMc);
  EXPECT_GT(mean_grey(later, patch(behind)), 1.2 * mean_grey(shadowed, patch(behind)));
}

// The paper's joint errors against the lab's: the nominal model with the
// reported joints misses the true hand by more (printed: mean and max over
// 20 seeds, arm held out as at a grasp, after a move that takes up the play).
TEST(SimProfiles, PaperJointErrorsMissTheHandByMoreThanTheLab) {
  const RobotModel& m = *test::pepper_model();
  const KinematicChain arm = m.chain("torso", "r_gripper");
  auto miss = [&](const std::string& profile, double* max) {
    Simulator sim(options(false), {});
    double mean = 0;
    *max = 0;
    for (int seed = 1; seed <= 20; ++seed) {
      sim_scenario_t sc = unset_scenario_message(false);
      sc.profile = profile;
      sc.num_start_joints = 5;
      sc.start_joint_name = arm.joint_names();
      sc.start_joint_position = {0.3, -0.3, 0.5, 0.4, 0.0};  // forward and down, as over the box
      EXPECT_TRUE(sim.on_control(reset_to(sc, seed)));
      std::map<std::string, double> down;
      for (const auto& j : arm.joint_names()) down[j] = 0.1;
      for (int i = 0; i < 120; ++i) {  // 0.5 s moving, then 1 s holding
        sim.on_arm_command(arm_command(down, sim.utime()));
        sim.step();
      }
      for (int i = 0; i < 240; ++i) {
        sim.on_arm_command(arm_command({{"RWristYaw", 0.0}}, sim.utime()));
        sim.step();
      }
      const joint_state_t js = sim.robot_state();
      Eigen::VectorXd q(5);
      for (int i = 0; i < 5; ++i) q[i] = js.position[static_cast<std::size_t>(i)];
      const Eigen::Vector3d nominal = (sim.world().link_pose("torso") * arm.fk(q)).translation();
      const double e = (nominal - sim.world().link_pose("r_gripper").translation()).norm();
      mean += e / 20;
      *max = std::max(*max, e);
    }
    return mean;
  };
  double lab_max = 0, paper_max = 0;
  const double lab = miss("lab", &lab_max), paper = miss("paper", &paper_max);
  std::printf("nominal model + reported joints vs true hand, 20 seeds: lab mean %.1f mm (max %.1f), paper mean %.1f mm "
              "(max %.1f)\n",
              lab * 1000, lab_max * 1000, paper * 1000, paper_max * 1000);
  EXPECT_GT(paper, 1.3 * lab);
}
