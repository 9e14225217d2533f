// The roundel hand tracker on synthetic images of known geometry.
#include <gtest/gtest.h>

#include "plate_synth.hpp"
#include "support/test_support.hpp"
#include "vsgrasp/hand_tracker/hand_tracker.hpp"
#include "vsgrasp/hand_tracker/plate_pose.hpp"
#include "vsgrasp/hand_tracker/roundel_detector.hpp"
#include "vsgrasp/hand_tracker/roundel_plate_detector.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::hand;
using namespace vsgrasp::test;

namespace {
const HandPlateLayout& layout() {
  static HandPlateLayout L = load_hand_plate_layout(source_path("models/hand_plate.yaml"));
  return L;
}
camera_info_t pinhole() {
  const SynthCamera c;
  return make_camera_info(c.width, c.height, c.fx, c.fy, c.cx, c.cy);
}
std::vector<cv::Point2d> projected_centres(const vpHomogeneousMatrix& cMm) {
  PlatePoseEstimator e;
  e.set_camera(pinhole());
  std::vector<Eigen::Vector3d> o;
  for (std::size_t i = 0; i < 4; ++i) o.push_back(layout().centre3(i));
  return e.project(o, cMm);
}
vpHomogeneousMatrix cMh_of(const tracked_pose_t& m) { return to_vp(m.pose); }
vpHomogeneousMatrix true_cMh(const vpHomogeneousMatrix& cMm) { return cMm * to_vp(to_pose(layout().mMh)); }
}  // namespace

TEST(RoundelDetector, CentresToATenthOfAPixel) {
  RoundelParams p;
  p.inner_to_outer = layout().inner_diameter / layout().outer_diameter;
  double worst = 0;
  for (double tilt : {0.0, 0.5}) {
    RoundelDetector det(p);
    const vpHomogeneousMatrix cMm = plate_facing(0.02, -0.01, 0.4, tilt, 0.3);
    const cv::Mat img = render_plate(layout(), cMm, SynthCamera());
    const auto found = det.detect(img, 4);
    ASSERT_EQ(found.size(), 4u) << "tilt " << tilt;
    for (const auto& c : projected_centres(cMm)) {
      double best = 1e9;
      for (const auto& r : found) best = std::min(best, std::hypot(r.u - c.x, r.v - c.y));
      worst = std::max(worst, best);
      EXPECT_LT(best, 0.1) << "tilt " << tilt;
    }
  }
  std::printf("roundel centres: worst error %.3f px\n", worst);
}

TEST(HandTracker, PoseToOneMillimetreAndHalfADegreeAt40cm) {
  double worst_t = 0, worst_r = 0;
  for (double tilt : {0.0, 0.3, 0.6, 0.9}) {
    HandTracker tr(layout());
    tr.set_camera(pinhole());
    const vpHomogeneousMatrix cMm = plate_facing(0.03, 0.02, 0.4, tilt, -0.4);
    const tracked_pose_t m = tr.process(render_plate(layout(), cMm, SynthCamera()), 7);
    ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason << " tilt " << tilt;
    EXPECT_EQ(m.source_utime, 7);
    EXPECT_EQ(m.nmarkers, 4);
    const double dt = translation_distance(cMh_of(m), true_cMh(cMm)), dr = rotation_distance(cMh_of(m), true_cMh(cMm));
    worst_t = std::max(worst_t, dt);
    worst_r = std::max(worst_r, dr);
    EXPECT_LT(dt, 0.001) << "tilt " << tilt;
    EXPECT_LT(dr, 0.5 * M_PI / 180) << "tilt " << tilt;
    EXPECT_LT(m.reprojection_error, 0.3);
  }
  std::printf("hand pose at 0.4 m, tilt 0..52 deg: worst %.2f mm, %.3f deg\n", worst_t * 1000, worst_r * 180 / M_PI);
}

TEST(HandTracker, IdentifiesTheFourMarkersUnderAFullTurnOfThePlate) {
  for (int deg = 0; deg < 360; deg += 15) {
    HandTracker tr(layout());  // fresh: identification from scratch every time
    tr.set_camera(pinhole());
    const vpHomogeneousMatrix cMm = plate_facing(0.0, 0.0, 0.35, 0.35, deg * M_PI / 180);
    const tracked_pose_t m = tr.process(render_plate(layout(), cMm, SynthCamera()), deg);
    ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason << " at " << deg << " deg";
    EXPECT_LT(rotation_distance(cMh_of(m), true_cMh(cMm)), 0.02) << "wrong identification at " << deg << " deg";
    const auto expect = projected_centres(cMm);
    for (int i = 0; i < 4; ++i)
      EXPECT_LT(std::hypot(m.markers[static_cast<std::size_t>(i)].u - expect[static_cast<std::size_t>(i)].x,
                           m.markers[static_cast<std::size_t>(i)].v - expect[static_cast<std::size_t>(i)].y), 0.5)
          << "marker " << i << " at " << deg << " deg";
  }
}

TEST(HandTracker, TracksAMovingPlateAndRecoversAfterItLeaves) {
  HandTracker tr(layout());
  tr.set_camera(pinhole());
  const auto& det = static_cast<const RoundelPlateDetector&>(tr.detector());
  int tracked = 0, local = 0;
  for (int f = 0; f < 60; ++f) {
    // Across the image, out of it on the right (frames 30..39), then back.
    const double x = f < 30 ? -0.12 + 0.008 * f : f < 40 ? 0.5 : 0.1 - 0.006 * (f - 40);
    const vpHomogeneousMatrix cMm = plate_facing(x, 0.02 * std::sin(f * 0.2), 0.45 + 0.002 * f, 0.3 + 0.01 * f, 0.05 * f);
    const tracked_pose_t m = tr.process(render_plate(layout(), cMm, SynthCamera()), f);
    if (f >= 30 && f < 40) {
      EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST) << "frame " << f;
      EXPECT_FALSE(m.reason.empty());
      continue;
    }
    ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason << " frame " << f;
    EXPECT_LT(translation_distance(cMh_of(m), true_cMh(cMm)), 0.002) << "frame " << f;
    ++tracked;
    if (f > 0 && f != 40 && !det.detector().stats().full_search) ++local;
  }
  EXPECT_EQ(tracked, 50);
  EXPECT_GE(local, 45);  // tracking searched only around the last centres
}

TEST(HandTracker, BadInputsGiveLostWithAReason) {
  HandTracker tr(layout());
  const cv::Mat img = render_plate(layout(), plate_facing(0, 0, 0.4, 0.2, 0.1), SynthCamera());
  tracked_pose_t m = tr.process(img, 1);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(m.reason.find("calibration"), std::string::npos) << m.reason;

  tr.set_camera(pinhole());
  cv::Mat small;
  cv::resize(img, small, cv::Size(320, 240));
  m = tr.process(small, 2);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(m.reason.find("320x240"), std::string::npos) << m.reason;

  image_t msg = from_mat(img, image_t::PIXEL_FORMAT_GRAY, 3);
  msg.data.resize(1000);
  msg.size = 1000;
  m = tr.process(msg);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(m.reason.find("bad image"), std::string::npos) << m.reason;

  // One roundel covered: 3 markers are not a pose.
  cv::Mat occluded = img.clone();
  const auto c = projected_centres(plate_facing(0, 0, 0.4, 0.2, 0.1));
  cv::circle(occluded, cv::Point(static_cast<int>(c[2].x), static_cast<int>(c[2].y)), 14, cv::Scalar(110), cv::FILLED);
  m = tr.process(occluded, 4);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(m.reason.find("3 of 4"), std::string::npos) << m.reason;

  // A plate whose layout is not the one the tracker knows: no consistent
  // pose, and already the detector's layout fit says so.
  HandPlateLayout other = layout();
  other.centres[3] = Eigen::Vector2d(-0.004, -0.017);
  HandTracker wrong(other);
  wrong.set_camera(pinhole());
  m = wrong.process(img, 5);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_LOST);
  EXPECT_NE(m.reason.find("fit the layout"), std::string::npos) << m.reason;
}

namespace {
// How many of the plate's roundels (true centres `truth`) a set of roundels
// has, each within 1 px.
int plate_roundels_in(const std::vector<Roundel>& found, const std::vector<cv::Point2d>& truth) {
  int n = 0;
  for (const auto& c : truth) {
    bool hit = false;
    for (const auto& r : found) hit = hit || std::hypot(r.u - c.x, r.v - c.y) < 1.0;
    n += hit;
  }
  return n;
}
// The single-threshold detector as the tracker used it before the plate
// search: its threshold (a fresh one's after a loss), then Otsu's if fewer
// than 4 rings passed.
std::vector<Roundel> single_threshold_detector(const cv::Mat& img) {
  RoundelParams p;
  p.inner_to_outer = layout().inner_diameter / layout().outer_diameter;
  RoundelDetector det(p);
  return det.detect(img, 4);
}
}  // namespace

TEST(HandTracker, FindsADimPlateWhenClutterRingsFillTheCountAtTheThresholdItHas) {
  // The first cause of the single-frame misses on the robustness benchmark
  // (docs/reliability.md): after a loss the detector's threshold is a guess;
  // in a dim frame it shows no plate roundel but shows rings of the clutter,
  // 4 or more of them, so a count of 4 looked like success and no other
  // threshold was tried.
  const vpHomogeneousMatrix cMm = plate_facing(-0.05, 0.02, 0.5, 0.35, 0.7);
  cv::Mat img = render_plate(layout(), cMm, SynthCamera(), "roundel", 170);
  // Rings on the light background, away from the plate: dark ring, light disc.
  for (int k = 0; k < 6; ++k) {
    const cv::Point c(420 + 40 * (k % 3), 90 + 200 * (k / 3));
    cv::ellipse(img, c, cv::Size(9 + k, 7 + k / 2), 20.0 * k, 0, 360, cv::Scalar(30), cv::FILLED, cv::LINE_AA);
    cv::ellipse(img, c, cv::Size(4 + k / 2, 3 + k / 4), 20.0 * k, 0, 360, cv::Scalar(250), cv::FILLED, cv::LINE_AA);
  }
  // The plate dim, as under a third of the exposure (the clutter is lit).
  const auto truth = projected_centres(cMm);
  cv::Mat dim;
  img.convertTo(dim, CV_8U, 0.33, 4);
  const cv::Rect plate = cv::boundingRect(std::vector<cv::Point2f>(truth.begin(), truth.end()));
  const cv::Rect around(plate.x - 40, plate.y - 40, plate.width + 80, plate.height + 80);
  dim(around).copyTo(img(around));
  cv::GaussianBlur(img, img, cv::Size(0, 0), 0.6);

  const auto before = single_threshold_detector(img);
  EXPECT_GE(before.size(), 4u) << "the case this test guards: clutter fills the count";
  EXPECT_EQ(plate_roundels_in(before, truth), 0) << "the case this test guards: no plate roundel at that threshold";

  HandTracker tr(layout());
  tr.set_camera(pinhole());
  const tracked_pose_t m = tr.process(img, 1);
  const auto& det = static_cast<const RoundelPlateDetector&>(tr.detector());
  std::printf("dim plate among clutter rings: %s after %d passes (%s)\n", m.status == tracked_pose_t::STATUS_TRACKING ? "TRACKING" : m.reason.c_str(),
              det.passes(), det.found_by().c_str());
  ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason;
  EXPECT_GT(det.passes(), 1);
  EXPECT_LT(translation_distance(cMh_of(m), true_cMh(cMm)), 0.002);
  EXPECT_LT(rotation_distance(cMh_of(m), true_cMh(cMm)), 1.0 * M_PI / 180);
}

TEST(HandTracker, FindsTheFourthRoundelWhenBlurHidesItAtTheThresholdOfTheOthers) {
  // The second cause ("3 of 4 roundels found"): one roundel smaller or more
  // blurred than the others, its white disc greyed, so that the threshold
  // that shows the other three makes it a filled blob. Here one roundel is
  // defocused on its own (Gaussian, 2.4 px): no threshold of a step of 8
  // grey levels shows it; the window the layout predicts from the other
  // three, at that window's own threshold, does.
  const vpHomogeneousMatrix cMm = plate_facing(0.03, -0.02, 0.5, 0.9, -0.3);
  cv::Mat img = render_plate(layout(), cMm, SynthCamera());
  const auto truth = projected_centres(cMm);
  const double r = 617.42 * layout().outer_diameter / 2 / 0.5;  // outer radius, px
  const cv::Rect patch(static_cast<int>(truth[1].x - 2 * r), static_cast<int>(truth[1].y - 2 * r), static_cast<int>(4 * r),
                       static_cast<int>(4 * r));
  cv::Mat blurred;
  cv::GaussianBlur(img(patch), blurred, cv::Size(0, 0), 2.4);
  blurred.copyTo(img(patch));

  const auto before = single_threshold_detector(img);
  std::printf("single threshold: %zu roundels, %d of the plate's\n", before.size(), plate_roundels_in(before, truth));
  EXPECT_EQ(plate_roundels_in(before, truth), 3) << "the case this test guards: 3 of 4";

  HandTracker tr(layout());
  tr.set_camera(pinhole());
  const tracked_pose_t m = tr.process(img, 1);
  const auto& det = static_cast<const RoundelPlateDetector&>(tr.detector());
  std::printf("one roundel defocused: %s after %d passes (%s)\n", m.status == tracked_pose_t::STATUS_TRACKING ? "TRACKING" : m.reason.c_str(),
              det.passes(), det.found_by().c_str());
  ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << m.reason;
  EXPECT_LT(translation_distance(cMh_of(m), true_cMh(cMm)), 0.003);
  EXPECT_LT(rotation_distance(cMh_of(m), true_cMh(cMm)), 1.5 * M_PI / 180);
}

TEST(HandTracker, WhileThePlateStaysAwayTheWholeSearchRunsEveryFewFrames) {
  // No plate: the first frame gets every pass, then (the hand out of view)
  // one frame in 4; reset() makes the next frame a first one again.
  HandTracker tr(layout());
  tr.set_camera(pinhole());
  const auto& det = static_cast<const RoundelPlateDetector&>(tr.detector());
  const RoundelPlateParams defaults;
  cv::Mat empty(480, 640, CV_8UC1, cv::Scalar(120));
  cv::circle(empty, cv::Point(200, 200), 12, cv::Scalar(20), 5, cv::LINE_AA);  // one ring: not a plate
  std::vector<int> passes;
  for (int f = 0; f < 9; ++f) {
    EXPECT_EQ(tr.process(empty, f).status, tracked_pose_t::STATUS_LOST);
    passes.push_back(det.passes());
  }
  tr.reset();
  tr.process(empty, 9);
  passes.push_back(det.passes());
  const int full = defaults.max_passes;
  EXPECT_EQ(passes, (std::vector<int>{full, 1, 1, 1, full, 1, 1, 1, full, full}));
}

TEST(HandTracker, QrAndDot2BaselinesFindAnEasyPlate) {
  const vpHomogeneousMatrix cMm = plate_facing(0.01, 0.0, 0.3, 0.2, 0.4);
  for (const std::string det : {"qr", "dot2"}) {
    HandTrackerParams p;
    p.detector = det;
    HandTracker tr(layout(), p);
    tr.set_camera(pinhole());
    const tracked_pose_t m = tr.process(render_plate(layout(), cMm, SynthCamera(), det == "qr" ? "qr" : "roundel"), 1);
    ASSERT_EQ(m.status, tracked_pose_t::STATUS_TRACKING) << det << ": " << m.reason;
    EXPECT_EQ(m.detector, det);
    const double dt = translation_distance(cMh_of(m), true_cMh(cMm)), dr = rotation_distance(cMh_of(m), true_cMh(cMm));
    std::printf("%s at 0.3 m: %.2f mm, %.2f deg\n", det.c_str(), dt * 1000, dr * 180 / M_PI);
    EXPECT_LT(dt, 0.005) << det;
    EXPECT_LT(dr, 2 * M_PI / 180) << det;
  }
}

TEST(HandPlateLayout, HandFrameMatchesTheUrdf) {
  // mMh of the layout file is the URDF's RHandPlate -> r_gripper transform.
  const auto model = RobotModel::load(source_path("models/pepper.urdf"));
  const Eigen::Isometry3d wMm = model->fixed_transform("r_wrist", "RHandPlate"), wMh = model->fixed_transform("r_wrist", "r_gripper");
  const Eigen::Isometry3d mMh = wMm.inverse() * wMh;
  EXPECT_LT((mMh.translation() - layout().mMh.translation()).norm(), 1e-9);
  EXPECT_LT((mMh.linear() - layout().mMh.linear()).norm(), 1e-9);
}
