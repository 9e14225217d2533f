// The simulator's disturbances (sim/README.md, "Disturbances"): a push moves
// the box through the physics by what was asked (its path continuous, its
// speed finite), a malformed push is refused with a reason and counted, the
// drawn disturbances are the seed's, the light's drop darkens the image and
// the occluder hides the box when it crosses.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "sim_fixtures.hpp"
#include "vsgrasp/sim_app/disturbances.hpp"
#include "vsgrasp/sim_app/scene_renderer.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/sim_physics/sim_world.hpp"
#include "vsgrasp/sim_render/look_at.hpp"

using namespace vsgrasp;
using namespace vsgrasp::sim;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SimulatorOptions options(bool camera) {
  SimulatorOptions o = options_for_models(test::source_path("models"), false);
  o.camera = camera;
  return o;
}

sim_control_t push(double dx, double dy, double speed) {
  sim_control_t c{};
  c.command = sim_control_t::COMMAND_PUSH;
  c.scenario = unset_scenario_message(false);
  c.push_dx = dx;
  c.push_dy = dy;
  c.push_speed = speed;
  return c;
}

Eigen::Vector2d box_xy(Simulator& sim) { return sim.world().box_pose().translation().head<2>(); }

double mean_grey(const cv::Mat& bgr, const cv::Rect& r = {}) {
  cv::Mat g;
  cv::cvtColor(r.area() > 0 ? bgr(r) : bgr, g, cv::COLOR_BGR2GRAY);
  return cv::mean(g)[0];
}

Scenario drawn(int64_t seed, int8_t disturb) {
  sim_scenario_t m = unset_scenario_message(true);
  m.disturb = disturb;
  return scenario_from_message(m, seed);
}

}  // namespace

// A 3 cm push at 0.1 m/s: the box slides there in about 0.3 s of physics,
// each step moving it a little (no jump), upright, and stays.
TEST(SimDisturbances, APushSlidesTheBoxByTheCommandedAmount) {
  Simulator sim(options(false), {});
  Scenario s;
  sim.reset(s, 1);
  for (int i = 0; i < 120; ++i) sim.step();  // settle on the table
  const Eigen::Vector2d start = box_xy(sim);
  const Eigen::Vector2d d(0.024, 0.018);  // 3 cm
  std::string why;
  ASSERT_TRUE(sim.on_control(push(d.x(), d.y(), 0.1), &why)) << why;
  EXPECT_EQ(sim.pushes(), 1u);
  Eigen::Vector2d prev = start;
  double max_step = 0, max_speed = 0, time_moving = 0;
  for (int i = 0; i < 2 * 240; ++i) {
    sim.step();
    const Eigen::Vector2d p = box_xy(sim);
    max_step = std::max(max_step, (p - prev).norm());
    const double v = sim.world().box_linear_velocity().head<2>().norm();
    max_speed = std::max(max_speed, v);
    if (v > 0.01) time_moving += sim.world().dt();
    prev = p;
  }
  const Eigen::Vector2d moved = box_xy(sim) - start;
  std::printf("push of 30 mm: moved %.1f mm (error %.2f mm), max speed %.3f m/s, max step %.2f mm, %.2f s moving\n",
              1e3 * moved.norm(), 1e3 * (moved - d).norm(), max_speed, 1e3 * max_step, time_moving);
  EXPECT_LT((moved - d).norm(), 0.003);
  EXPECT_FALSE(sim.world().pushing());
  EXPECT_LT(max_speed, 0.2);          // near the push's speed: it slides
  EXPECT_GT(time_moving, 0.2);        // 3 cm at 0.1 m/s: 0.3 s
  EXPECT_LT(max_step, 0.001);  // no step longer than 1 mm (0.1 m/s is 0.4 mm per step)
  const Eigen::Matrix3d R = sim.world().box_pose().linear();
  EXPECT_GT(R(2, 2), 0.99);           // still standing
  EXPECT_EQ(sim.status().grasp_outcome, sim_status_t::OUTCOME_NONE);
}

// Pushed square on a face, the box stands on its narrowest base (43 mm, its
// centre of mass 70 mm up): it tips backwards from about 3 m/s^2. A push that
// started at full speed tipped it (seed 1007 of the push campaign); the
// push's reference speeds up at 1.5 m/s^2, so at every allowed speed and
// along every face the box slides upright, all the way.
TEST(SimDisturbances, APushSquareOnAFaceSlidesTheBoxUpright) {
  for (const double speed : {0.1, 0.5})
    for (const Eigen::Vector2d d : {Eigen::Vector2d(0.04, 0), Eigen::Vector2d(0, -0.04), Eigen::Vector2d(-0.04, 0)}) {
      Simulator sim(options(false), {});
      Scenario s;
      sim.reset(s, 3);
      for (int i = 0; i < 120; ++i) sim.step();
      const Eigen::Vector2d start = box_xy(sim);
      ASSERT_TRUE(sim.on_control(push(d.x(), d.y(), speed)));
      double min_up = 1;
      for (int i = 0; i < 2 * 240; ++i) {
        sim.step();
        min_up = std::min(min_up, sim.world().box_pose().linear()(2, 2));
      }
      const Eigen::Vector2d moved = box_xy(sim) - start;
      SCOPED_TRACE("push (" + std::to_string(d.x()) + ", " + std::to_string(d.y()) + ") at " + std::to_string(speed));
      std::printf("push of (%.0f, %.0f) mm at %.1f m/s: largest tilt %.1f deg, moved %.1f mm\n", 1e3 * d.x(),
                  1e3 * d.y(), speed, std::acos(std::min(1.0, min_up)) * 180 / M_PI, 1e3 * moved.norm());
      EXPECT_GT(min_up, std::cos(3 * M_PI / 180));  // never tilted 3 deg
      EXPECT_LT((moved - d).norm(), 0.003);
      EXPECT_EQ(sim.status().grasp_outcome, sim_status_t::OUTCOME_NONE);
    }
}

// A ten times heavier box, faster: it still gets there, the table's
// friction stops it when the push ends (no drift), and a push under way does
// not survive a reset.
TEST(SimDisturbances, ThePushEndsAndTheBoxStaysWhereItWasPushed) {
  Simulator sim(options(false), {});
  Scenario s;
  s.box_mass = 0.3;
  sim.reset(s, 2);
  for (int i = 0; i < 60; ++i) sim.step();
  const Eigen::Vector2d start = box_xy(sim);
  ASSERT_TRUE(sim.on_control(push(-0.0, -0.04, 0.2)));
  for (int i = 0; i < 240; ++i) sim.step();
  const Eigen::Vector2d after = box_xy(sim);
  EXPECT_NEAR((after - start).y(), -0.04, 0.003);
  EXPECT_NEAR((after - start).x(), 0.0, 0.003);
  for (int i = 0; i < 240; ++i) sim.step();
  EXPECT_LT((box_xy(sim) - after).norm(), 2e-4);
  ASSERT_TRUE(sim.on_control(push(0.03, 0, 0.1)));
  sim.reset(s, 2);
  EXPECT_FALSE(sim.world().pushing());
}

TEST(SimDisturbances, AMalformedPushIsRefusedWithAReasonAndCounted) {
  Simulator sim(options(false), {});
  sim.reset(Scenario(), 1);
  const Eigen::Vector2d start = box_xy(sim);
  const uint64_t rejected = sim.rejected_commands();
  struct Case {
    double dx, dy, speed;
    const char* reason;
  } cases[] = {{kNaN, 0, 0.1, "finite"},          {0.02, 0, std::numeric_limits<double>::infinity(), "finite"},
               {0.2, 0, 0.1, "farther"},          {0.03, 0, 2.0, "faster"},
               {0.03, 0, 0.0, "positive"},        {0.0, 0.0, 0.1, "shorter"}};
  for (const Case& c : cases) {
    std::string why;
    EXPECT_FALSE(sim.on_control(push(c.dx, c.dy, c.speed), &why));
    EXPECT_NE(why.find(c.reason), std::string::npos) << why;
    EXPECT_NE(sim.status().message.find("push refused"), std::string::npos);
  }
  EXPECT_EQ(sim.refused_pushes(), 6u);
  EXPECT_EQ(sim.rejected_commands(), rejected + 6);
  EXPECT_EQ(sim.status().rejected_commands, static_cast<int64_t>(rejected + 6));
  EXPECT_EQ(sim.pushes(), 0u);
  for (int i = 0; i < 120; ++i) sim.step();
  EXPECT_LT((box_xy(sim) - start).norm(), 1e-3);
}

// A scenario's push happens at its time, through the same physics.
TEST(SimDisturbances, TheScenarioPushHappensAtItsTime) {
  Simulator sim(options(false), {});
  Scenario s;
  s.push_time = 0.5;
  s.push_xy[0] = 0.03;
  s.push_xy[1] = 0.0;
  sim.reset(s, 1);
  const Eigen::Vector2d start = box_xy(sim);
  while (sim.world().time() < 0.49) sim.step();
  EXPECT_EQ(sim.pushes(), 0u);
  EXPECT_LT((box_xy(sim) - start).norm(), 1e-3);
  while (sim.world().time() < 1.5) sim.step();
  EXPECT_EQ(sim.pushes(), 1u);
  EXPECT_NEAR(sim.last_push_time(), 0.5, 0.01);
  EXPECT_NEAR((box_xy(sim) - start).x(), 0.03, 0.003);
}

// With the hand's distance as its trigger, the push waits for the hand.
TEST(SimDisturbances, AHandDistancePushWaitsForTheHand) {
  Simulator sim(options(false), {});
  Scenario far;  // the rest pose: the hand far from the box
  far.push_hand_distance = 0.10;
  far.push_xy[0] = 0.03;
  sim.reset(far, 1);
  for (int i = 0; i < 240; ++i) sim.step();
  EXPECT_EQ(sim.pushes(), 0u);
  Scenario near = test::hand_over_box(0.06);  // the grasp frame 6 cm over the top: 13 cm from the centre
  near.push_hand_distance = 0.15;
  near.push_xy[1] = 0.02;
  sim.reset(near, 1);
  for (int i = 0; i < 24; ++i) sim.step();
  EXPECT_EQ(sim.pushes(), 1u);
}

TEST(SimDisturbances, TheDrawnDisturbancesAreTheSeedsAndLeaveTheWorldAlone) {
  const int8_t all = sim_scenario_t::DISTURB_PUSH | sim_scenario_t::DISTURB_LIGHT | sim_scenario_t::DISTURB_OCCLUDER;
  int stage1 = 0, stage2 = 0;
  for (int64_t seed = 100; seed < 140; ++seed) {
    const Scenario a = drawn(seed, all), b = drawn(seed, all), c = drawn(seed + 1000, all), none = drawn(seed, 0);
    EXPECT_EQ(a.push_time, b.push_time);
    EXPECT_EQ(a.push_hand_distance, b.push_hand_distance);
    EXPECT_EQ(a.push_xy[0], b.push_xy[0]);
    EXPECT_EQ(a.light_drop_time, b.light_drop_time);
    EXPECT_EQ(a.occluder_time, b.occluder_time);
    EXPECT_EQ(a.occluder, b.occluder);
    EXPECT_NE(a.push_xy[0], c.push_xy[0]);
    EXPECT_NE(a.light_drop_time, c.light_drop_time);
    EXPECT_NE(a.occluder_time, c.occluder_time);
    // The world of the seed is the same with or without disturbances.
    EXPECT_EQ(a.box_x, none.box_x);
    EXPECT_EQ(a.robot_yaw, none.robot_yaw);
    EXPECT_EQ(a.light_intensity, none.light_intensity);
    EXPECT_FALSE(none.push_scheduled());
    EXPECT_EQ(none.light_drop_time, 0);
    EXPECT_EQ(none.occluder, sim_scenario_t::OCCLUDER_NONE);
    // Inside the ranges: one of the two triggers, 2-5 cm, the box kept on the table.
    EXPECT_NE(a.push_time > 0, a.push_hand_distance > 0);
    stage1 += a.push_time > 0;
    stage2 += a.push_hand_distance > 0;
    if (a.push_time > 0) EXPECT_TRUE(a.push_time >= kPushStage1Window[0] && a.push_time <= kPushStage1Window[1]);
    const double len = std::hypot(a.push_xy[0], a.push_xy[1]);
    EXPECT_TRUE(len >= 0.02 && len <= 0.05) << len;
    EXPECT_GT(a.box_x + a.push_xy[0], a.table_near_x + 0.03);
    EXPECT_TRUE(a.light_drop_time >= kDisturbWindow[0] && a.light_drop_time <= kDisturbWindow[1]);
    EXPECT_DOUBLE_EQ(a.light_drop_factor, 0.3);
    EXPECT_DOUBLE_EQ(a.light_drop_duration, 1.0);
    EXPECT_NE(a.occluder, sim_scenario_t::OCCLUDER_NONE);
    // Only what was asked for is drawn.
    const Scenario p = drawn(seed, sim_scenario_t::DISTURB_PUSH);
    EXPECT_TRUE(p.push_scheduled());
    EXPECT_EQ(p.push_xy[0], a.push_xy[0]);
    EXPECT_EQ(p.light_drop_time, 0);
    EXPECT_EQ(p.occluder, sim_scenario_t::OCCLUDER_NONE);
  }
  EXPECT_GT(stage1, 5);
  EXPECT_GT(stage2, 5);
  // Set fields win; 0 is off even with the bit; a bad scheduled push is refused.
  sim_scenario_t m = unset_scenario_message(true);
  m.disturb = all;
  m.push_time = 0;
  m.push_hand_distance = 0;
  m.light_drop_time = 2.5;
  const Scenario set = scenario_from_message(m, 7);
  EXPECT_FALSE(set.push_scheduled());
  EXPECT_DOUBLE_EQ(set.light_drop_time, 2.5);
  m.push_time = 1.0;
  m.push_xy[0] = 0.3;
  m.push_xy[1] = 0.0;
  EXPECT_THROW(scenario_from_message(m, 7), std::invalid_argument);
}

// The light drops to 30 % for 1 s: the image's mean intensity with it.
TEST(SimDisturbances, TheLightDropDarkensTheImage) {
  Simulator sim(options(true), {});
  Scenario s;
  s.light_drop_time = 0.5;
  sim.reset(s, 1);
  SceneRenderer& r = *sim.renderer();
  const double before = mean_grey(r.render_pinhole(sim.world()));
  while (sim.world().time() < 0.75) sim.world().step();
  const double during = mean_grey(r.render_pinhole(sim.world()));
  while (sim.world().time() < 1.6) sim.world().step();
  const double after = mean_grey(r.render_pinhole(sim.world()));
  std::printf("mean grey: before %.1f, during the drop %.1f, after %.1f\n", before, during, after);
  EXPECT_LT(during, 0.4 * before);
  EXPECT_GT(during, 0.2 * before);
  EXPECT_NEAR(after, before, 0.05 * before);
}

// The occluder crosses the line from the camera to the box: at its time its
// pixels cover the box's projection; a second before and after, the box is seen.
TEST(SimDisturbances, TheOccluderCoversTheBoxWhenItCrosses) {
  for (int kind : {sim_scenario_t::OCCLUDER_PANEL, sim_scenario_t::OCCLUDER_CYLINDER}) {
    Simulator sim(options(true), {});
    Scenario s;
    s.occluder = kind;
    s.occluder_time = 1.0;
    s.occluder_speed = 0.4;
    Scenario plain = s;
    plain.occluder = sim_scenario_t::OCCLUDER_NONE;
    SceneRenderer& r = *sim.renderer();
    const PinholeCamera& cam = r.camera().pinhole;
    const double top = s.table_height;
    const Eigen::Vector3d box(s.box_x, s.box_y, top + s.box_size[2] / 2);
    const Eigen::Isometry3d wMc = look_at(Eigen::Vector3d(0.05, -0.02, 1.15), box);
    const Eigen::Vector3d c = wMc.inverse() * box;
    const cv::Point px(static_cast<int>(cam.fx * c.x() / c.z() + cam.cx), static_cast<int>(cam.fy * c.y() / c.z() + cam.cy));
    const cv::Rect patch(px.x - 8, px.y - 8, 17, 17);  // inside the box's image (about 45 x 150 px)
    auto at = [&](const Scenario& sc, double t) {
      sim.reset(sc, 1);
      while (sim.world().time() < t) sim.world().step();
      return r.render_pinhole(sim.world(), wMc);
    };
    auto diff = [&](const cv::Mat& a, const cv::Mat& b) { return cv::norm(a(patch), b(patch), cv::NORM_L1) / patch.area() / 3; };
    const cv::Mat crossing = at(s, 1.0), seen_crossing = at(plain, 1.0);
    const cv::Mat early = at(s, 0.2), seen_early = at(plain, 0.2);
    const OccluderPlacement o = occluder_at(s, 1.0, wMc.translation(), sim.world().box_pose().translation());
    EXPECT_TRUE(o.visible);
    std::printf("occluder %d: box patch differs by %.1f grey levels at the crossing, %.1f at 0.2 s\n", kind,
                diff(crossing, seen_crossing), diff(early, seen_early));
    EXPECT_GT(diff(crossing, seen_crossing), 20.0);
    EXPECT_LT(diff(early, seen_early), 1.0);
    // Its colour, flat: little texture left in the patch.
    cv::Mat g;
    cv::cvtColor(crossing(patch), g, cv::COLOR_BGR2GRAY);
    cv::Scalar mean, sd;
    cv::meanStdDev(g, mean, sd);
    EXPECT_LT(sd[0], 6.0);
  }
}
