// The object tracker's drift correction by its keypoints (keypoint_anchor.hpp):
// the decision on its own, then the tracker on simulator renders started off
// the box along the line of sight, with and without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "support/test_support.hpp"
#include "vsgrasp/object_tracker/keypoint_anchor.hpp"
#include "vsgrasp/object_tracker/keypoint_file.hpp"
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/object_tracker/object_tracker.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::object;
using namespace vsgrasp::test;

namespace {
vpHomogeneousMatrix at(double x, double y, double z, double rz = 0) { return vpHomogeneousMatrix(x, y, z, 0, 0, rz); }
}  // namespace

TEST(KeypointAnchor, SearchesEveryNFramesAndNeverWithZero) {
  AnchorParams p;
  p.every_frames = 3;
  KeypointAnchor a(p);
  std::vector<bool> due;
  for (int i = 0; i < 7; ++i) due.push_back(a.due());
  EXPECT_EQ(due, (std::vector<bool>{false, false, true, false, false, true, false}));
  p.every_frames = 0;
  KeypointAnchor off(p);
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(off.due());
  p.every_frames = -1;
  EXPECT_THROW(KeypointAnchor{p}, std::invalid_argument);
}

TEST(KeypointAnchor, TakesADetectionNearTheTrackedPose) {
  KeypointAnchor a;
  const vpHomogeneousMatrix tracked = at(0.01, 0.0, 0.40);
  EXPECT_EQ(a.decide(at(0.01, 0.0, 0.393), tracked), AnchorVerdict::Anchored);  // 7 mm nearer: drift
  EXPECT_EQ(a.decide(at(0.01, 0.0, 0.40, 0.2), tracked), AnchorVerdict::Anchored);  // 11 deg about the axis
  EXPECT_EQ(a.decide(std::nullopt, tracked), AnchorVerdict::Kept);
  EXPECT_EQ(a.counts().searches, 3u);
  EXPECT_EQ(a.counts().anchored, 2u);
  EXPECT_EQ(a.counts().not_found, 1u);
}

TEST(KeypointAnchor, RefusesADetectionLyingOnItsSideHoweverOftenItRepeats) {
  AnchorParams p;
  p.every_frames = 10;
  KeypointAnchor a(p);
  // The tracked box upright; the keypoints twice alike on a pose 35 mm away
  // and tipped 100 deg about the camera's x axis (the box on its side).
  const vpHomogeneousMatrix tracked = at(0, 0, 0.40);
  const vpHomogeneousMatrix side(0.0, 0.035, 0.40, 100 * M_PI / 180, 0, 0);
  EXPECT_NEAR(tilt_between(side, tracked), 100 * M_PI / 180, 1e-9);
  EXPECT_EQ(a.decide(side, tracked), AnchorVerdict::Kept);
  EXPECT_FALSE(a.due());  // not waited for: no search on the next image
  EXPECT_EQ(a.decide(side, tracked), AnchorVerdict::Kept);
  EXPECT_EQ(a.counts().tilted, 2u);
  EXPECT_EQ(a.counts().moved, 0u);
  EXPECT_NE(a.last_reason().find("tilted 100 deg"), std::string::npos) << a.last_reason();
  // Turned about its own vertical (the model's z) by as much: a box that slid
  // and turned on the table, taken when the next image agrees.
  const vpHomogeneousMatrix turned = tracked * vpHomogeneousMatrix(0.03, 0.02, 0, 0, 0, 100 * M_PI / 180);
  EXPECT_NEAR(tilt_between(turned, tracked), 0, 1e-9);
  EXPECT_EQ(a.decide(turned, tracked), AnchorVerdict::Kept);
  EXPECT_EQ(a.decide(turned, tracked), AnchorVerdict::Moved);
  // Tilted by less than the bound: the tracker's own tilt error, not refused.
  const vpHomogeneousMatrix leaning(0.0, 0.0, 0.41, 0.25, 0, 0);
  EXPECT_EQ(a.decide(leaning, tracked), AnchorVerdict::Anchored);
  EXPECT_EQ(a.counts().tilted, 2u);
  p.max_tilt_rad = 0;
  EXPECT_THROW(KeypointAnchor{p}, std::invalid_argument);
}

TEST(KeypointAnchor, SearchesEarlyWhenThePoseLeftThePredictionAtMostEveryFewFrames) {
  AnchorParams p;
  p.every_frames = 15;
  p.early_min_frames = 3;
  KeypointAnchor a(p);
  std::vector<bool> due;
  // Departed on every frame: a search every third frame, not every frame.
  for (int i = 0; i < 7; ++i) due.push_back(a.due(true));
  EXPECT_EQ(due, (std::vector<bool>{false, false, true, false, false, true, false}));
  EXPECT_EQ(a.counts().early, 2u);
  // Not departed: the period alone (the 7th frame above counts towards it).
  for (int i = 0; i < 13; ++i) EXPECT_FALSE(a.due(false)) << i;
  EXPECT_TRUE(a.due(false));
  EXPECT_EQ(a.counts().early, 2u);
  // early_m <= 0: never early.
  p.early_m = 0;
  KeypointAnchor off(p);
  for (int i = 0; i < 14; ++i) EXPECT_FALSE(off.due(true)) << i;
  EXPECT_TRUE(off.due(true));
  EXPECT_EQ(off.counts().early, 0u);
}

TEST(KeypointAnchor, AFarDetectionIsOnlyTakenWhenTheNextImageFindsItAgain) {
  AnchorParams p;
  p.every_frames = 10;
  KeypointAnchor a(p);
  const vpHomogeneousMatrix tracked = at(0, 0, 0.40), far = at(0, 0.05, 0.45);
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(a.due());
  ASSERT_TRUE(a.due());
  EXPECT_EQ(a.decide(far, tracked), AnchorVerdict::Kept);  // a first one: maybe chance matches
  EXPECT_EQ(a.counts().disagreed, 1u);
  ASSERT_TRUE(a.due());  // searched again on the next image
  EXPECT_EQ(a.decide(at(0, 0.052, 0.452), tracked), AnchorVerdict::Moved);
  EXPECT_EQ(a.counts().moved, 1u);
  EXPECT_FALSE(a.due());  // then the period again

  // Two far detections that disagree with each other: neither is taken.
  KeypointAnchor b(p);
  EXPECT_EQ(b.decide(far, tracked), AnchorVerdict::Kept);
  EXPECT_EQ(b.decide(at(0, -0.06, 0.38), tracked), AnchorVerdict::Kept);
  // A far one, then nothing found: the first is forgotten.
  KeypointAnchor c(p);
  EXPECT_EQ(c.decide(far, tracked), AnchorVerdict::Kept);
  EXPECT_EQ(c.decide(std::nullopt, tracked), AnchorVerdict::Kept);
  EXPECT_EQ(c.decide(far, tracked), AnchorVerdict::Kept);
  // A reset (the tracker lost or initialised again) forgets it too.
  KeypointAnchor d(p);
  EXPECT_EQ(d.decide(far, tracked), AnchorVerdict::Kept);
  d.reset();
  EXPECT_FALSE(d.due());
  EXPECT_EQ(d.decide(far, tracked), AnchorVerdict::Kept);
}

TEST(KeypointAnchor, SearchesAWindowAroundTheTrackedBoxWithItsOwnCamera) {
  vpImage<unsigned char> I(480, 640);
  for (unsigned r = 0; r < I.getHeight(); ++r)
    for (unsigned c = 0; c < I.getWidth(); ++c) I[r][c] = static_cast<unsigned char>((r * 7 + c * 3) % 251);
  vpCameraParameters cam;
  cam.initPersProjWithoutDistortion(617.42, 615.75, 323.59, 248.27);
  const Eigen::Vector3d lo(-0.0215, -0.0215, -0.0705), hi(0.0215, 0.0215, 0.0705);
  const vpHomogeneousMatrix cMo(0.02, -0.01, 0.40, 0.3, 0.2, 0.1);
  const AnchorWindow w = anchor_window(I, cam, cMo, lo, hi, 0.5);
  ASSERT_FALSE(w.whole);
  // The box (about 70 x 230 px) and half its size around it: a fraction of the image.
  EXPECT_LT(w.image.getSize(), I.getSize() / 3);
  EXPECT_EQ(w.image[10][20], I[w.v0 + 10][w.u0 + 20]);
  // A point of the box projects to the same pixel of I through either camera.
  const vpColVector c = cMo * vpColVector{0.0215, 0.0215, 0.0705, 1.0};
  const double u = cam.get_u0() + cam.get_px() * c[0] / c[2], uw = w.cam.get_u0() + w.cam.get_px() * c[0] / c[2];
  const double v = cam.get_v0() + cam.get_py() * c[1] / c[2], vw = w.cam.get_v0() + w.cam.get_py() * c[1] / c[2];
  EXPECT_NEAR(uw + w.u0, u, 1e-9);
  EXPECT_NEAR(vw + w.v0, v, 1e-9);
  EXPECT_GE(uw, 0);
  EXPECT_LT(uw, w.image.getWidth());
  EXPECT_GE(vw, 0);
  EXPECT_LT(vw, w.image.getHeight());
  // Behind the camera, or no margin: the whole image.
  EXPECT_TRUE(anchor_window(I, cam, vpHomogeneousMatrix(0, 0, -0.4, 0, 0, 0), lo, hi, 0.5).whole);
  EXPECT_TRUE(anchor_window(I, cam, cMo, lo, hi, 0.0).whole);
}

namespace {
// The box seen from about 0.4 m as in ARM_SERVO, the tracker seeded 8 mm too
// far along the line of sight (what its drift leaves), then the camera
// creeping 2 cm nearer over 45 frames; the translation error of the last
// 10 frames (mm, median) and the frames not TRACKING.
struct SeededRun {
  double last_mm = 0;
  int not_tracking = 0;
};
SeededRun track_from_an_offset(int anchor_frames, const std::shared_ptr<KeypointInitialiser>& kp) {
  const sim::SimulatorOptions o = sim::options_for_models(source_path("models"), true);
  sim::Simulator sim(o, {});
  sim::Scenario s;
  s.robot_x = -3.0;  // out of the way: this camera is free
  s.box_yaw = 0.5;
  sim.reset(s, 1);
  const Eigen::Isometry3d wMo = sim.world().box_pose();
  ObjectTrackerParams p;
  p.model = source_path("models/box.cao");
  p.config = source_path("models/box.xml");
  p.anchor.every_frames = anchor_frames;
  ObjectTracker tr(p);
  tr.set_camera(sim::camera_info_of(o.camera_spec));
  tr.set_initialiser([kp](const vpImage<unsigned char>& I, const vpCameraParameters& c) { return kp->detect(I, c); });
  cv::RNG rng(7);
  SeededRun r;
  std::vector<double> last;
  for (int f = 0; f < 45; ++f) {
    const double d = 0.42 - 0.02 * f / 44.0;
    const Eigen::Vector3d eye = wMo.translation() + d * Eigen::Vector3d(-0.62, 0.25, 0.74).normalized();
    Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d z = (wMo.translation() - eye).normalized(), x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    wMc.linear().col(0) = x;
    wMc.linear().col(1) = z.cross(x);
    wMc.linear().col(2) = z;
    wMc.translation() = eye;
    sim::ImageEffects fx;
    fx.noise_sigma = 1.0;
    cv::Mat g;
    cv::cvtColor(sim.renderer()->render(sim.world(), wMc, fx, rng), g, cv::COLOR_BGR2GRAY);
    const vpHomogeneousMatrix truth = to_vp(to_pose(Eigen::Isometry3d(wMc.inverse() * wMo)));
    if (f == 0) {
      vpHomogeneousMatrix seed = truth;
      const double D = truth.getTranslationVector().frobeniusNorm();
      for (int i = 0; i < 3; ++i) seed[i][3] *= 1 + 0.008 / D;
      tr.init_from_pose(g, seed);
    }
    const tracked_pose_t m = tr.process(g, f * 66666);
    if (m.status != tracked_pose_t::STATUS_TRACKING) {
      ++r.not_tracking;
      continue;
    }
    if (f >= 35) last.push_back(1000 * translation_distance(to_vp(m.pose), truth));
  }
  if (last.empty()) return r;
  std::sort(last.begin(), last.end());
  r.last_mm = last[last.size() / 2];
  return r;
}
}  // namespace

TEST(KeypointAnchor, TakesTheTrackerBackOntoTheBoxFromAnOffsetItsFeaturesHold) {
  auto kp = std::make_shared<KeypointInitialiser>();
  kp->load(box_keypoints_path());
  const SeededRun off = track_from_an_offset(0, kp), on = track_from_an_offset(15, kp);
  // Without it, the KLT points hold most of the seeding's 8 mm.
  EXPECT_GT(off.last_mm, 4.0);
  // With it, the keypoints' pose from the 15th frame on.
  EXPECT_LT(on.last_mm, 2.0);
  EXPECT_EQ(on.not_tracking, 0);
  std::printf("8 mm seeding offset, last 10 of 45 frames: without the anchor %.1f mm, with it %.1f mm\n", off.last_mm,
              on.last_mm);
}

namespace {
struct PushRun {
  AnchorCounts counts;
  double last_mm = 1e9;  // the last frame's error against the box's true pose
  int tracking = 0;
};

// A static camera 0.40 m from the box; the tracker initialised by its
// keypoints, the periodic anchor out of the way (every 1000 frames); from
// frame 10 the simulator pushes the box 3 cm across the table at 0.1 m/s.
PushRun track_a_push(double early_m, const std::shared_ptr<KeypointInitialiser>& kp) {
  const sim::SimulatorOptions o = sim::options_for_models(source_path("models"), true);
  sim::Simulator sim(o, {});
  sim::Scenario s;
  s.robot_x = -3.0;
  s.box_yaw = 0.5;
  sim.reset(s, 1);
  const Eigen::Isometry3d wMo0 = sim.world().box_pose();
  const Eigen::Vector3d eye = wMo0.translation() + 0.40 * Eigen::Vector3d(-0.62, 0.25, 0.74).normalized();
  Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z = (wMo0.translation() - eye).normalized(), x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  wMc.linear().col(0) = x;
  wMc.linear().col(1) = z.cross(x);
  wMc.linear().col(2) = z;
  wMc.translation() = eye;
  ObjectTrackerParams p;
  p.model = source_path("models/box.cao");
  p.config = source_path("models/box.xml");
  p.anchor.every_frames = 1000;
  p.anchor.early_m = early_m;
  ObjectTracker tr(p);
  tr.set_camera(sim::camera_info_of(o.camera_spec));
  tr.set_initialiser([kp](const vpImage<unsigned char>& I, const vpCameraParameters& c) { return kp->detect(I, c); });
  tr.set_camera_motion([](int64_t, int64_t) { return std::optional<vpHomogeneousMatrix>(vpHomogeneousMatrix()); });
  const int steps = std::max(1, static_cast<int>(std::lround(1.0 / 15 / sim.world().dt())));
  cv::RNG rng(7);
  PushRun r;
  for (int f = 0; f < 40; ++f) {
    if (f == 10) EXPECT_EQ(sim.world().push_box(0.0, 0.03, 0.1), "");
    for (int i = 0; i < steps; ++i) sim.world().step();
    sim::ImageEffects fx;
    fx.noise_sigma = 1.0;
    cv::Mat g;
    cv::cvtColor(sim.renderer()->render(sim.world(), wMc, fx, rng), g, cv::COLOR_BGR2GRAY);
    const tracked_pose_t m = tr.process(g, f * 66666);
    if (m.status != tracked_pose_t::STATUS_TRACKING) continue;
    ++r.tracking;
    const vpHomogeneousMatrix truth = to_vp(to_pose(Eigen::Isometry3d(wMc.inverse() * sim.world().box_pose())));
    r.last_mm = 1000 * translation_distance(to_vp(m.pose), truth);
  }
  r.counts = tr.anchor_counts();
  EXPECT_GT((sim.world().box_pose().translation() - wMo0.translation()).norm(), 0.02);  // the box did move
  return r;
}
}  // namespace

TEST(KeypointAnchor, SearchesEarlyWhenTheTrackedBoxLeavesWhereTheKeypointsSawIt) {
  auto kp = std::make_shared<KeypointInitialiser>();
  kp->load(box_keypoints_path());
  const PushRun early = track_a_push(0.006, kp), never = track_a_push(0, kp);
  // The push moved the tracked box away from the keypoints' pose: searched
  // before the period, and the keypoints agreed (the tracker followed).
  EXPECT_GE(early.counts.early, 1u);
  EXPECT_GE(early.counts.anchored + early.counts.moved, 1u);
  EXPECT_EQ(early.counts.tilted, 0u);
  EXPECT_GT(early.tracking, 25);
  EXPECT_LT(early.last_mm, 5.0);
  // early_m 0: no search at all within the 40 frames.
  EXPECT_EQ(never.counts.early, 0u);
  EXPECT_EQ(never.counts.searches, 0u);
  std::printf("3 cm push: %lu early searches (%lu anchored), last error %.1f mm; without early searches %.1f mm\n",
              static_cast<unsigned long>(early.counts.early), static_cast<unsigned long>(early.counts.anchored),
              early.last_mm, never.last_mm);
}
