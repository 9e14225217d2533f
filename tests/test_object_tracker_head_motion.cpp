// The object tracker's head motion prediction (issue 13, the paper profile's
// ARM_PREPARE): the camera's motion between two images from the joint
// readings through the nominal model, never from a stale reading; and on
// simulator renders of a head turn of about 18 px a frame (0.3 rad/s at
// 10 fps) the tracker started from the predicted pose stays on the box,
// where the one started from the last pose as is lands off it.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "sim_fixtures.hpp"
#include "vsgrasp/object_tracker/head_motion_prediction.hpp"
#include "vsgrasp/object_tracker/object_tracker.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::test;

namespace {

joint_state_t reading(int64_t utime, double yaw, double pitch, double x = 0, double y = 0, double base_yaw = 0) {
  joint_state_t m;
  m.utime = utime;
  m.name = {"HeadYaw", "HeadPitch", "RShoulderPitch"};
  m.position = {yaw, pitch, 1.2};
  m.velocity = {0, 0, 0};
  m.effort = {0, 0, 0};
  m.num_joints = 3;
  m.base_odometry[0] = x, m.base_odometry[1] = y, m.base_odometry[2] = base_yaw;
  for (double& v : m.base_velocity) v = 0;
  return m;
}

// wMc of the nominal model at these joints (odom -> camera optical frame).
vpHomogeneousMatrix model_wMc(double yaw, double pitch, double x = 0, double y = 0, double base_yaw = 0) {
  Eigen::VectorXd q(5);
  q << x, y, base_yaw, yaw, pitch;
  return to_vp(to_pose(pepper_model()->chain("odom", "CameraBottom_optical_frame").fk(q)));
}

double pixels_moved(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b, double px) {
  return px * std::hypot(a[0][3] / a[2][3] - b[0][3] / b[2][3], a[1][3] / a[2][3] - b[1][3] / b[2][3]);
}

}  // namespace

TEST(ObjectTrackerHeadMotion, CameraMotionFromTheJointReadingsCarriesAStaticBox) {
  object::HeadMotionPrediction head(pepper_model());
  head.on_robot_state(reading(1000000, -0.10, 0.30));
  head.on_robot_state(reading(1020000, -0.10, 0.30));
  head.on_robot_state(reading(1080000, -0.13, 0.32, 0.01, -0.005, 0.02));
  head.on_robot_state(reading(1100000, -0.13, 0.32, 0.01, -0.005, 0.02));
  // A box 0.5 m in front of the first camera, static in the world.
  const vpHomogeneousMatrix wMc0 = model_wMc(-0.10, 0.30);
  const vpHomogeneousMatrix wMo = wMc0 * vpHomogeneousMatrix(0.02, -0.01, 0.5, 0.1, 0.2, 0.3);
  const auto cMc = head.cMc(1010000, 1090000);
  ASSERT_TRUE(cMc);
  const vpHomogeneousMatrix predicted = *cMc * (wMc0.inverse() * wMo);
  const vpHomogeneousMatrix truth = model_wMc(-0.13, 0.32, 0.01, -0.005, 0.02).inverse() * wMo;
  EXPECT_LT(translation_distance(predicted, truth), 1e-9);
  EXPECT_LT(rotation_distance(predicted, truth), 1e-9);
  // A turn the moving edges alone would hardly follow: more than half their 16 px search.
  EXPECT_GT(pixels_moved(truth, wMc0.inverse() * wMo, 617.4), 8.0);
  // Between two readings: linear in the joints.
  const auto mid = head.wMc(1050000);
  ASSERT_TRUE(mid);
  const vpHomogeneousMatrix half = model_wMc(-0.115, 0.31, 0.005, -0.0025, 0.01);
  EXPECT_LT(translation_distance(*mid, half), 1e-9);
  EXPECT_LT(rotation_distance(*mid, half), 1e-9);
  EXPECT_EQ(head.counts().predicted, 1u);
  EXPECT_EQ(head.counts().no_state, 0u);
}

TEST(ObjectTrackerHeadMotion, NoReadingNearAnImageNoPrediction) {
  object::HeadMotionParams p;
  p.state_bound_us = 50000;
  object::HeadMotionPrediction head(pepper_model(), p);
  EXPECT_FALSE(head.cMc(1000000, 1100000));  // no readings at all
  head.on_robot_state(reading(1000000, 0.0, 0.3));
  head.on_robot_state(reading(1300000, 0.1, 0.3));
  // 1.1 s is 100 ms after the one and 200 ms before the other: stale both ways.
  EXPECT_TRUE(head.wMc(1040000));
  EXPECT_FALSE(head.wMc(1100000));
  EXPECT_FALSE(head.cMc(1000000, 1100000));
  EXPECT_FALSE(head.cMc(1100000, 1300000));
  // After the newest reading within the bound: that reading (no extrapolation).
  const auto late = head.wMc(1340000);
  ASSERT_TRUE(late);
  EXPECT_LT(translation_distance(*late, model_wMc(0.1, 0.3)), 1e-9);
  EXPECT_FALSE(head.wMc(1360000));
  EXPECT_EQ(head.counts().no_state, 3u);
  EXPECT_EQ(head.counts().predicted, 0u);
  // A reading without the head's joints is no reading.
  joint_state_t arm_only = reading(1400000, 0, 0);
  arm_only.name = {"RShoulderPitch"};
  arm_only.position = {1.0};
  head.on_robot_state(arm_only);
  EXPECT_FALSE(head.wMc(1400000));
  // Time going back (a new episode) starts the history again.
  head.on_robot_state(reading(500000, 0.2, 0.3));
  EXPECT_EQ(head.size(), 1u);
  EXPECT_FALSE(head.wMc(1300000));
  EXPECT_TRUE(head.wMc(500000));
  // A flood of readings 1 us apart (all within keep_s) is bounded by max_readings.
  for (int64_t i = 1; i <= 5000; ++i) head.on_robot_state(reading(500000 + i, 0.2, 0.3));
  EXPECT_EQ(head.size(), p.max_readings);
  EXPECT_TRUE(head.wMc(505000));
}

TEST(ObjectTrackerHeadMotion, HeadTurnOf18PixelsAFrameTrackedFromThePrediction) {
  sim::Simulator sim(sim::options_for_models(source_path("models"), true), {});
  const camera_info_t info = sim::camera_info_of(sim::options_for_models(source_path("models"), true).camera_spec);
  // The lab's box seen from 0.3 m off, the arm hanging down out of the way.
  sim::Scenario sc = hand_over_box_in_view();
  for (const char* j : {"RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"}) sc.start_joints[j] = 0;
  sc.start_joints["RShoulderPitch"] = 1.5;
  const double yaw0 = sc.start_joints["HeadYaw"] - 0.12, step = 0.03;  // 0.3 rad/s at 10 fps
  auto make = [&] {
    object::ObjectTrackerParams p;
    p.model = source_path("models/box.cao");
    p.config = source_path("models/box.xml");
    auto t = std::make_unique<object::ObjectTracker>(p);
    t->set_camera(info);
    return t;
  };
  auto with = make(), without = make();
  object::HeadMotionPrediction head(pepper_model());
  with->set_camera_motion([&head](int64_t from, int64_t to) { return head.cMc(from, to); });
  cv::RNG rng(5);
  const double noise = sim::Scenario().image_noise_sigma;
  std::vector<double> err_with, err_without, moved;
  int lost_with = 0, lost_without = 0;
  vpHomogeneousMatrix previous;
  const int frames = 9;
  for (int f = 0; f < frames; ++f) {
    sc.start_joints["HeadYaw"] = yaw0 + step * f;
    sim.reset(sc, 11);
    sim::ImageEffects fx;
    fx.noise_sigma = noise;
    cv::Mat img;
    cv::cvtColor(sim.renderer()->render(sim.world(), fx, rng), img, cv::COLOR_BGR2GRAY);
    const sim_truth_t t = sim.truth();
    const vpHomogeneousMatrix cMo = to_vp(t.wMc).inverse() * to_vp(t.wMo);
    const int64_t utime = 1000000 + f * 100000;
    // The reported joints (calibration offsets and encoder noise included) at the capture.
    sim.step();  // the joints' efforts exist from the first step (the head holds still)
    joint_state_t js = sim.robot_state();
    js.utime = utime;
    head.on_robot_state(js);
    if (f == 0) {
      with->init_from_pose(img, cMo);
      without->init_from_pose(img, cMo);
    } else {
      moved.push_back(pixels_moved(cMo, previous, info.K[0]));
    }
    previous = cMo;
    const tracked_pose_t a = with->process(img, utime), b = without->process(img, utime);
    if (f == 0) continue;
    if (a.status == tracked_pose_t::STATUS_TRACKING) err_with.push_back(1000 * translation_distance(to_vp(a.pose), cMo));
    else ++lost_with;
    if (b.status == tracked_pose_t::STATUS_TRACKING) err_without.push_back(1000 * translation_distance(to_vp(b.pose), cMo));
    else ++lost_without;
    std::printf("frame %d: box moved %.1f px; predicted %d %.1f mm %s | as is %d %.1f mm %s\n", f, moved.back(), a.status,
                a.status == tracked_pose_t::STATUS_TRACKING ? err_with.back() : NAN, a.reason.c_str(), b.status,
                b.status == tracked_pose_t::STATUS_TRACKING ? err_without.back() : NAN, b.reason.c_str());
  }
  const double median_moved = [&] {
    std::vector<double> m = moved;
    std::sort(m.begin(), m.end());
    return m[m.size() / 2];
  }();
  EXPECT_GT(median_moved, 15.0) << "the turn does not move the box 18 px a frame";
  EXPECT_LT(median_moved, 25.0);
  // From the prediction: every frame TRACKING, on the box.
  EXPECT_EQ(lost_with, 0);
  ASSERT_FALSE(err_with.empty());
  EXPECT_LT(*std::max_element(err_with.begin(), err_with.end()), 5.0);
  EXPECT_EQ(with->predicted_frames(), static_cast<uint64_t>(frames - 1));
  // From the last pose as is, on these clean lab renders (no shadows, full
  // light) the same turn is still followed, a few mm off: the moving edges'
  // 16 px search lands beside the outline. (In the paper profile's trials it
  // loses the box or settles 30-60 mm off: processes/README.md.)
  std::vector<double> w = err_with, wo = err_without;
  std::sort(w.begin(), w.end());
  std::sort(wo.begin(), wo.end());
  const double median_with = w[w.size() / 2], median_without = wo.empty() ? INFINITY : wo[wo.size() / 2];
  std::printf("median error: %.1f mm from the prediction, %.1f mm without (%d LOST)\n", median_with, median_without, lost_without);
  EXPECT_TRUE(lost_without > 0 || median_without > 2.0 * median_with + 1.0)
      << "lost " << lost_without << ", median " << median_without << " mm against " << median_with << " mm";
}
