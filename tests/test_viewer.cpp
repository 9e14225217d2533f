// vsgrasp-viewer: the CAD edge reader, the distorted projection, the overlay
// drawing (pixels where the overlay is and nowhere else), the utime pairing
// (a pose is drawn on its own image only), the servo's grasp-offset file, the file
// sinks, and the process on a log recorded from the simulator and both
// trackers, replayed with lcm-logplayer.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpThetaUVector.h>

#include "recorded_run.hpp"
#include "sim_fixtures.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/grasp_offset/grasp_offset.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/viewer/cao_model.hpp"
#include "vsgrasp/viewer/frame_pairing.hpp"
#include "vsgrasp/viewer/frame_sinks.hpp"
#include "vsgrasp/viewer/overlay.hpp"
#include "vsgrasp/viewer/projector.hpp"
#include "vsgrasp/viewer/status_panel.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::viewer;
using namespace vsgrasp::test;
using namespace std::chrono_literals;

namespace {

camera_info_t pepper_camera(bool distortion = true) {
  return make_camera_info(640, 480, 617.42, 615.75, 323.59, 248.27,
                          distortion ? std::vector<double>{0.102, -0.274, -0.0007, 0.0012, 0} : std::vector<double>{});
}

const CaoModel& box_model() {
  static const CaoModel m = load_cao(source_path("models/box.cao"));
  return m;
}

tracked_pose_t make_pose(int64_t source_utime, const vpHomogeneousMatrix& M, int8_t status = tracked_pose_t::STATUS_TRACKING) {
  tracked_pose_t p;
  p.utime = source_utime + 1000;
  p.source_utime = source_utime;
  p.status = status;
  p.parent_frame = "c";
  p.child_frame = "o";
  p.pose = to_pose(M);
  p.reprojection_error = 0;
  p.nfeatures = p.nfeatures_edge = p.nfeatures_klt = 0;
  p.processing_us = 0;
  p.nmarkers = 0;
  return p;
}

// A plain grey frame with the given poses.
PairedFrame plain_frame(int64_t utime, bool distortion = true) {
  PairedFrame f;
  f.utime = utime;
  f.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  f.camera = pepper_camera(distortion);
  f.camera_exact = true;
  return f;
}

// Mask of the pixels where a and b differ.
cv::Mat changed(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d, g;
  cv::absdiff(a, b, d);
  cv::cvtColor(d, g, cv::COLOR_BGR2GRAY);
  return g > 0;
}

// True if some pixel within r of p satisfies pred.
template <class Pred>
bool near_pixel(const cv::Mat& img, const cv::Point2d& p, int r, Pred pred) {
  for (int y = static_cast<int>(p.y) - r; y <= static_cast<int>(p.y) + r; ++y)
    for (int x = static_cast<int>(p.x) - r; x <= static_cast<int>(p.x) + r; ++x)
      if (x >= 0 && y >= 0 && x < img.cols && y < img.rows && pred(img.at<cv::Vec3b>(y, x))) return true;
  return false;
}
bool near_mask(const cv::Mat& mask, const cv::Point2d& p, int r) {
  for (int y = static_cast<int>(p.y) - r; y <= static_cast<int>(p.y) + r; ++y)
    for (int x = static_cast<int>(p.x) - r; x <= static_cast<int>(p.x) + r; ++x)
      if (x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<uchar>(y, x)) return true;
  return false;
}
bool greenish(const cv::Vec3b& c) { return c[1] > 150 && c[0] < 110 && c[2] < 110; }
bool orangeish(const cv::Vec3b& c) { return c[2] > 180 && c[1] > 100 && c[1] < 200 && c[0] < 90; }
bool redish(const cv::Vec3b& c) { return c[2] > 150 && c[1] < 110 && c[0] < 110; }

const vpHomogeneousMatrix kCMo(vpTranslationVector(0.03, 0.02, 0.45), vpRotationMatrix(vpThetaUVector(0.4, -0.3, 0.2)));

}  // namespace

// ---------------------------------------------------------------- model, projection

TEST(ViewerCao, BoxModelHasEightCornersTwelveEdgesSixOutwardFaces) {
  const CaoModel& m = box_model();
  EXPECT_EQ(m.points.size(), 8u);
  EXPECT_EQ(m.edges.size(), 12u);
  ASSERT_EQ(m.faces.size(), 6u);
  for (const auto& f : m.edge_faces) EXPECT_EQ(f.size(), 2u);
  // From far along +x only the +x face is visible.
  int visible = 0;
  for (int i = 0; i < 6; ++i) {
    const cv::Vec3d n = face_normal(m, i);
    const cv::Point3d& p = m.points[static_cast<std::size_t>(m.faces[static_cast<std::size_t>(i)][0])];
    EXPECT_GT(n.dot(cv::Vec3d(p)), 0) << "face " << i << " normal points inwards";
    visible += face_visible(m, i, {1.0, 0, 0});
  }
  EXPECT_EQ(visible, 1);
}

TEST(ViewerCao, LinesCirclesAttributesAndErrorsWithTheLine) {
  const CaoModel m = parse_cao("V1\n# pts\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1\n0 3\n1\n2 0 0\n"
                               "1\n3 0 1 2 name=front\n0\n1\n0.5 0 1 2\n");
  EXPECT_EQ(m.faces.size(), 2u);  // one from lines (a single line), one from points
  EXPECT_EQ(m.points.size(), 4u + 24u);  // the circle sampled
  EXPECT_EQ(m.edges.size(), 1u + 3u + 24u);
  try {
    parse_cao("V1\n2\n0 0 0\n1 0 0\n1\n0 5\n0\n0\n", "bad.cao");
    FAIL() << "index out of range accepted";
  } catch (const CaoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.cao:6"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_cao("V2\n"), CaoError);
  EXPECT_THROW(load_cao("/nonexistent.cao"), CaoError);
}

TEST(ViewerProjector, MatchesOpenCvWithDistortionAndRefusesWhatFoldsBack) {
  const camera_info_t info = pepper_camera();
  const Projector cam(info);
  const vpHomogeneousMatrix grasp_offset(vpTranslationVector(0, 0, 0.09), vpRotationMatrix(vpThetaUVector(3.14159265, 0, 0)));
  // Plumb-bob k1 0.102, k2 -0.274: r (1 + k1 r^2 + k2 r^4) turns back at r = 0.986.
  EXPECT_NEAR(cam.max_radius(), 0.986, 0.01);
  cv::Mat K, D;
  to_cv(info, K, D);
  std::vector<cv::Point3d> pts;
  cv::RNG rng(1);
  for (int i = 0; i < 200; ++i) {
    // Named draws: the order in which function arguments are evaluated is unspecified
    // (gcc goes right to left, clang left to right), and z decides what is in view.
    const double z = rng.uniform(0.3, 1.0), y = rng.uniform(-0.25, 0.25), x = rng.uniform(-0.3, 0.3);
    pts.emplace_back(x, y, z);
  }
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, ref);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto q = cam.project(pts[i]);
    ASSERT_TRUE(q);
    EXPECT_NEAR(q->x, ref[i].x, 1e-6);
    EXPECT_NEAR(q->y, ref[i].y, 1e-6);
  }
  EXPECT_FALSE(cam.project({0, 0, -1}));      // behind
  EXPECT_FALSE(cam.project({2.0, 0, 1.0}));   // where the distortion folds back into the image
  // A segment from behind the camera to in front is clipped to the near plane.
  const auto runs = cam.project_segment({0.0, 0.0, -0.5}, {0.05, 0.0, 0.5});
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_NEAR(runs[0].back().x, cam.project({0.05, 0.0, 0.5})->x, 1e-9);
}

// ---------------------------------------------------------------- drawing

TEST(ViewerOverlay, KnownPoseProjectsTheBoxCornersWhereExpectedAndDrawsOnlyThere) {
  // Pinhole first: the corners by hand.
  {
    PairedFrame f = plain_frame(1000, false);
    const vpHomogeneousMatrix cMo(vpTranslationVector(0, 0, 0.5), vpRotationMatrix());
    f.object = make_pose(1000, cMo);
    OverlayOptions o;
    o.model = &box_model();
    OverlayReport r;
    draw_overlay(f, o, &r);
    ASSERT_TRUE(r.box_drawn);
    ASSERT_EQ(r.box_points.size(), 8u);
    // Corner 0 (-0.0215, -0.0215, -0.0705) is at z = 0.4295.
    EXPECT_NEAR(r.box_points[0].x, 323.59 - 617.42 * 0.0215 / 0.4295, 1e-9);
    EXPECT_NEAR(r.box_points[0].y, 248.27 - 615.75 * 0.0215 / 0.4295, 1e-9);
    EXPECT_NEAR(r.box_points[6].x, 323.59 + 617.42 * 0.0215 / 0.5705, 1e-9);
  }
  // With distortion: the same as cv::projectPoints, and green pixels there.
  PairedFrame f = plain_frame(2000);
  f.object = make_pose(2000, kCMo);
  OverlayOptions o;
  o.model = &box_model();
  o.panel = false;
  OverlayReport r;
  const cv::Mat out = draw_overlay(f, o, &r);
  ASSERT_TRUE(r.box_drawn);
  ASSERT_EQ(r.box_points.size(), 8u);
  cv::Mat K, D;
  to_cv(*f.camera, K, D);
  std::vector<cv::Point3d> corners(box_model().points.begin(), box_model().points.end());
  std::vector<cv::Point2d> expect;
  const vpThetaUVector tu(kCMo.getRotationMatrix());
  const vpTranslationVector t = kCMo.getTranslationVector();
  cv::projectPoints(corners, cv::Vec3d(tu[0], tu[1], tu[2]), cv::Vec3d(t[0], t[1], t[2]), K, D, expect);
  // The corners of visible faces carry a green line; hidden ones may not.
  const cv::Point3d eye = transform(kCMo.inverse(), {0, 0, 0});
  std::vector<bool> on_visible(8, false);
  for (std::size_t i = 0; i < box_model().faces.size(); ++i)
    if (face_visible(box_model(), static_cast<int>(i), eye))
      for (int p : box_model().faces[i]) on_visible[static_cast<std::size_t>(p)] = true;
  int checked = 0;
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(r.box_points[static_cast<std::size_t>(i)].x, expect[static_cast<std::size_t>(i)].x, 1e-6);
    EXPECT_NEAR(r.box_points[static_cast<std::size_t>(i)].y, expect[static_cast<std::size_t>(i)].y, 1e-6);
    if (!on_visible[static_cast<std::size_t>(i)]) continue;
    EXPECT_TRUE(near_pixel(out, expect[static_cast<std::size_t>(i)], 1, greenish)) << "corner " << i;
    ++checked;
  }
  EXPECT_GE(checked, 6);
  // Changed pixels: many, and all within 3 px of the projected box's hull.
  const cv::Mat mask = changed(out, f.image);
  EXPECT_GT(cv::countNonZero(mask), 200);
  std::vector<cv::Point> hull_in(expect.begin(), expect.end()), hull;
  cv::convexHull(hull_in, hull);
  cv::Mat allowed = cv::Mat::zeros(out.size(), CV_8U);
  cv::fillConvexPoly(allowed, hull, 255);
  cv::dilate(allowed, allowed, cv::Mat(), cv::Point(-1, -1), 3);
  EXPECT_EQ(cv::countNonZero(mask & ~allowed), 0);
  // Inside the visible faces, away from the edges, the image is untouched.
  if (std::getenv("VSGRASP_TEST_DUMP")) cv::imwrite(std::string(std::getenv("VSGRASP_TEST_DUMP")) + "/viewer_box.png", out);
  for (std::size_t i = 0; i < box_model().faces.size(); ++i) {
    if (!face_visible(box_model(), static_cast<int>(i), eye)) continue;
    cv::Point2d mid(0, 0);
    for (int p : box_model().faces[i]) mid += expect[static_cast<std::size_t>(p)] * 0.25;
    EXPECT_EQ(mask.at<uchar>(cv::Point(mid)), 0) << "face " << i;
  }

  // INITIALISING is orange; LOST draws no box at all.
  f.object->status = tracked_pose_t::STATUS_INITIALISING;
  const cv::Mat init = draw_overlay(f, o, &r);
  EXPECT_TRUE(near_pixel(init, expect[4], 1, orangeish) || near_pixel(init, expect[5], 1, orangeish));
  f.object->status = tracked_pose_t::STATUS_LOST;
  f.object->pose = identity_pose();
  const cv::Mat lost = draw_overlay(f, o, &r);
  EXPECT_FALSE(r.box_drawn);
  EXPECT_EQ(cv::countNonZero(changed(lost, f.image)), 0);
}

TEST(ViewerOverlay, HandAxesMarkersDesiredFrameAndPanel) {
  PairedFrame f = plain_frame(3000);
  const vpHomogeneousMatrix cMh(vpTranslationVector(-0.06, 0.05, 0.40), vpRotationMatrix(vpThetaUVector(0.2, 0.1, 0)));
  f.hand = make_pose(3000, cMh);
  f.hand->nmarkers = 2;
  marker_detection_t m{};
  m.id = 0;
  m.u = 100;
  m.v = 400;
  m.semi_major = 6;
  m.semi_minor = 4;
  m.angle = 0;
  m.score = 1;
  f.hand->markers.push_back(m);
  m.id = 1;
  m.u = 560;
  m.semi_major = m.semi_minor = 0;  // not an ellipse: a cross
  f.hand->markers.push_back(m);
  OverlayOptions o;
  o.model = &box_model();
  o.panel = false;
  OverlayReport r;
  const cv::Mat out = draw_overlay(f, o, &r);
  ASSERT_TRUE(r.hand_axes_drawn);
  EXPECT_EQ(r.markers_drawn, 2);
  ASSERT_EQ(r.hand_axes.size(), 4u);
  // The x axis is red half way along.
  const Projector cam(*f.camera);
  const auto xmid = cam.project(transform(cMh, {0.02, 0, 0}));
  ASSERT_TRUE(xmid);
  EXPECT_TRUE(near_pixel(out, *xmid, 1, redish));
  const cv::Mat mask = changed(out, f.image);
  EXPECT_NE(mask.at<uchar>(400, 106), 0);   // on the ellipse
  EXPECT_EQ(mask.at<uchar>(400, 100), 0);   // its centre
  EXPECT_NE(mask.at<uchar>(400, 560), 0);   // the cross
  EXPECT_EQ(mask.at<uchar>(10, 10), 0);     // far from everything

  // Desired hand frame: cMh* = cMo * oMh*, drawn only with an object pose.
  o.oMh_star = vpHomogeneousMatrix(vpTranslationVector(0, 0, 0.09), vpRotationMatrix(vpThetaUVector(M_PI, 0, 0)));
  draw_overlay(f, o, &r);
  EXPECT_FALSE(r.desired_drawn);
  f.object = make_pose(3000, kCMo);
  const cv::Mat with_desired = draw_overlay(f, o, &r);
  EXPECT_TRUE(r.desired_drawn);
  const auto hs = cam.project(transform(kCMo * *o.oMh_star, {0, 0, 0.02}));
  ASSERT_TRUE(hs);
  EXPECT_TRUE(near_mask(changed(with_desired, out), *hs, 2));  // on the desired frame's z axis

  // Panel with the servo state.
  servo_status_t s{};
  s.source_utime = 3000;
  s.iteration = 42;
  s.state = servo_status_t::STATE_ARM_SERVO;
  s.state_name = "ARM_SERVO";
  s.stage = servo_status_t::STAGE_ARM;
  s.error_translation = 0.0123;
  s.error_rotation = 4.0 * M_PI / 180;
  s.gain = 0.25;
  f.servo = s;
  f.servo_exact = true;
  std::string all;
  for (const auto& l : panel_lines(f)) all += l.text + "\n";
  for (const char* want : {"ARM_SERVO", "stage ARM", "12.3 mm", "4.0 deg", "gain 0.250", "it 42", "OBJECT TRACKING", "HAND TRACKING",
                           "2 markers"})
    EXPECT_NE(all.find(want), std::string::npos) << want << " not in\n" << all;
  o.panel = true;
  const cv::Mat panel = draw_overlay(f, o, &r);
  EXPECT_GT(r.panel_height, 50);
  EXPECT_LT(panel.at<cv::Vec3b>(r.panel_height - 2, 630)[0], 60);  // the band is darkened
  EXPECT_EQ(panel.at<cv::Vec3b>(r.panel_height + 2, 630)[0], 90);
}

TEST(ViewerOverlay, WithoutCalibrationOnlyMarkersAndANote) {
  PairedFrame f = plain_frame(1);
  f.camera.reset();
  f.object = make_pose(1, kCMo);
  OverlayOptions o;
  o.model = &box_model();
  OverlayReport r;
  draw_overlay(f, o, &r);
  EXPECT_FALSE(r.box_drawn);
  EXPECT_EQ(r.note, "no camera info");
  f.camera = make_camera_info(320, 240, 300, 300, 160, 120);  // for another image size
  draw_overlay(f, o, &r);
  EXPECT_FALSE(r.box_drawn);
  EXPECT_NE(r.note.find("320x240"), std::string::npos);
}

// ---------------------------------------------------------------- pairing

TEST(ViewerPairing, APoseIsDrawnOnItsOwnImageOnly) {
  PairingOptions opt;
  opt.wait_s = 0.5;
  opt.startup_s = 0;  // only the hand source exists
  FramePairing p(opt);
  const int64_t t0 = 1'000'000'000;
  for (int64_t u : {100, 200, 300}) p.add_image(u, cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(static_cast<double>(u / 100))), t0);
  EXPECT_TRUE(p.add_pose(Source::Hand, make_pose(200, kCMo), t0 + 1000));
  // 300 waits for its hand pose; 200 has it: 200 is drawn, 100 superseded.
  auto f = p.next(t0 + 2000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utime, 200);
  ASSERT_TRUE(f->hand);
  EXPECT_EQ(f->hand->source_utime, 200);
  EXPECT_EQ(f->image.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_TRUE(f->complete);
  EXPECT_EQ(p.stats().superseded, 1u);
  EXPECT_FALSE(p.next(t0 + 100000));  // 300 still waiting
  // 300's wait is over: drawn alone, without the pose of 200.
  f = p.next(t0 + 600000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utime, 300);
  EXPECT_FALSE(f->hand);
  EXPECT_FALSE(f->complete);
  // A pose for an image already drawn is dropped, never put on another one.
  EXPECT_FALSE(p.add_pose(Source::Hand, make_pose(300, kCMo), t0 + 700000));
  EXPECT_EQ(p.stats().dropped_late, 1u);
  // A pose that comes before its image waits for it.
  EXPECT_TRUE(p.add_pose(Source::Hand, make_pose(400, kCMo), t0 + 710000));
  p.add_image(400, cv::Mat(4, 4, CV_8UC3), t0 + 720000);
  f = p.next(t0 + 720000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utime, 400);
  ASSERT_TRUE(f->hand);
  EXPECT_EQ(f->hand->source_utime, 400);
  // A pose between buffered images whose image never came is dropped.
  p.add_image(600, cv::Mat(4, 4, CV_8UC3), t0 + 730000);
  EXPECT_FALSE(p.add_pose(Source::Hand, make_pose(500, kCMo), t0 + 740000));
  EXPECT_EQ(p.stats().dropped_no_image, 1u);
}

TEST(ViewerPairing, APoseOlderThanEveryBufferedImageIsDropped) {
  PairingOptions opt;
  opt.history = 3;
  opt.startup_s = 0;
  FramePairing p(opt);
  const int64_t t0 = 5'000'000;
  for (int64_t u = 1; u <= 5; ++u) p.add_image(u * 1000, cv::Mat(2, 2, CV_8UC1), t0);
  EXPECT_EQ(p.buffered(), 3u);
  EXPECT_EQ(p.stats().evicted, 2u);
  EXPECT_FALSE(p.add_pose(Source::Object, make_pose(2000, kCMo), t0));
  EXPECT_FALSE(p.add_pose(Source::Object, make_pose(1, kCMo), t0));
  EXPECT_EQ(p.stats().dropped_old, 2u);
  EXPECT_EQ(p.stats().paired, 0u);
  // Only images 3000..5000 can be drawn, each with nothing of 2000.
  EXPECT_FALSE(p.next(t0 + 10));  // the object source is active: 5000 waits for its pose
  auto f = p.next(t0 + 600000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utime, 5000);
  EXPECT_FALSE(f->object);
}

TEST(ViewerPairing, CalibrationAndServoStatusByUtime) {
  PairingOptions opt;
  opt.startup_s = 0;
  FramePairing p(opt);
  const int64_t t0 = 1'000'000;
  camera_info_t a = pepper_camera(), b = pepper_camera();
  a.utime = 100;
  b.utime = 200;
  b.K[0] = 600;
  p.add_image(100, cv::Mat(480, 640, CV_8UC3), t0);
  p.add_camera_info(a, t0);
  auto f = p.next(t0);
  ASSERT_TRUE(f && f->camera);
  EXPECT_TRUE(f->camera_exact);
  // An image waits for its calibration while calibrations come; then the
  // newest calibration before it is used.
  p.add_image(300, cv::Mat(480, 640, CV_8UC3), t0 + 10);
  p.add_camera_info(b, t0 + 20);
  EXPECT_FALSE(p.next(t0 + 30));
  servo_status_t s1{}, s2{};
  s1.source_utime = 250;
  s1.state_name = "ACQUIRE";
  s2.source_utime = 350;
  s2.state_name = "LATER";
  p.add_servo_status(s1, t0);
  p.add_servo_status(s2, t0);
  f = p.next(t0 + 600000);
  ASSERT_TRUE(f && f->camera);
  EXPECT_FALSE(f->camera_exact);
  EXPECT_EQ(f->camera->K[0], 600);
  ASSERT_TRUE(f->servo);
  EXPECT_EQ(f->servo->state_name, "ACQUIRE");  // never one from a later image
  EXPECT_FALSE(f->servo_exact);
}

TEST(ViewerPairing, SilentSourcesAreNotWaitedFor) {
  PairingOptions opt;
  opt.active_s = 1.0;
  FramePairing p(opt);
  p.add_pose(Source::Object, make_pose(0, kCMo), 0);  // seen once, long ago
  p.add_image(10, cv::Mat(2, 2, CV_8UC1), 3'000'000);
  auto f = p.next(3'000'000);
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->complete);
}

TEST(ViewerPairing, AtStartUpSourcesNotSeenYetAreWaitedFor) {
  PairingOptions opt;
  opt.startup_s = 1.0;
  opt.wait_s = 0.5;
  FramePairing p(opt);
  p.add_image(10, cv::Mat(2, 2, CV_8UC1), 0);
  EXPECT_FALSE(p.next(1000));  // the first image waits: its poses may come
  p.add_pose(Source::Object, make_pose(10, kCMo), 200'000);
  EXPECT_FALSE(p.next(200'000));  // hand and calibration not seen yet either
  auto f = p.next(500'000);
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->object);
  // After the start-up, only what was seen is waited for.
  p.add_image(20, cv::Mat(2, 2, CV_8UC1), 1'100'000);
  p.add_pose(Source::Object, make_pose(20, kCMo), 1'150'000);
  f = p.next(1'150'000);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->utime, 20);
  EXPECT_TRUE(f->complete);
}

// ---------------------------------------------------------------- grasp offset

// The viewer reads models/grasp_offset.yaml with the servo's reader (one
// format, one reader): what the servo's teach writes is drawn, and a file the
// servo would refuse is refused with the servo's file:line message.
TEST(ViewerGraspOffset, ReadsTheServosFileWithTheServosReader) {
  const std::string dir = ::testing::TempDir() + "/viewer_grasp_offset";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto run_viewer = [&](const std::string& file) {
    Subprocess v({binary_path("vsgrasp-viewer"), "--lcm-url", private_lcm_url(), "--headless", "--duration", "0.2",
                  "--grasp-offset", file});
    EXPECT_EQ(v.wait(10s), 0) << v.output();
    return v.output();
  };
  servo::GraspOffset taught;
  taught.oMh_star = vpHomogeneousMatrix(vpTranslationVector(0.01, -0.02, 0.09), vpThetaUVector(0.1, 0.2, -0.3));
  taught.cMdBox = vpHomogeneousMatrix(vpTranslationVector(0.02, 0.05, 0.35), vpThetaUVector(3.0, 0, 0));
  taught.head_yaw = -0.3;
  taught.head_pitch = 0.2;
  servo::save_grasp_offset(taught, dir + "/taught.yaml");
  std::string out = run_viewer(dir + "/taught.yaml");
  EXPECT_NE(out.find("desired hand frame from " + dir + "/taught.yaml"), std::string::npos) << out;
  EXPECT_EQ(out.find("grasp offset not used"), std::string::npos) << out;
  // Only oMh, as 6 numbers: not the servo's format (it needs cMdBox and head too).
  std::ofstream(dir + "/not_the_servos.yaml") << "oMh: [0.01, -0.02, 0.09, 0.1, 0.2, -0.3]\n";
  out = run_viewer(dir + "/not_the_servos.yaml");
  EXPECT_NE(out.find("grasp offset not used: " + dir + "/not_the_servos.yaml"), std::string::npos) << out;
  EXPECT_EQ(out.find("desired hand frame from"), std::string::npos) << out;
  out = run_viewer(dir + "/missing.yaml");
  EXPECT_NE(out.find("no " + dir + "/missing.yaml: no desired hand frame drawn"), std::string::npos) << out;
}

// ---------------------------------------------------------------- sinks

TEST(ViewerSinks, PngsEveryNthAndAReadableVideo) {
  const std::string dir = ::testing::TempDir() + "/viewer_sinks";
  std::filesystem::remove_all(dir);
  PngFolderSink png(dir + "/png", 2);
  VideoSink video(dir + "/v.avi", 15);
  for (int i = 0; i < 5; ++i) {
    cv::Mat m(120, 160, CV_8UC3, cv::Scalar(i * 40, 100, 200));
    png.write(m, 1000 + i);
    video.write(m, 1000 + i);
  }
  video.close();
  EXPECT_EQ(png.written(), 3u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/png/frame_1000.png"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/png/frame_1001.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/png/frame_1004.png"));
  cv::VideoCapture cap(dir + "/v.avi");
  ASSERT_TRUE(cap.isOpened());
  int n = 0, cols = 0;
  cv::Mat m;
  while (cap.read(m)) {
    ++n;
    cols = m.cols;
  }
  EXPECT_EQ(n, 5);
  EXPECT_EQ(cols, 160);
}

// ---------------------------------------------------------------- the process

namespace {
int count_pngs(const std::string& dir) {
  int n = 0;
  if (std::filesystem::exists(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().extension() == ".png";
  return n;
}
image_t test_image(int64_t utime) {
  cv::Mat m(480, 640, CV_8UC3, cv::Scalar(90, 90, 90));
  return from_mat(m, image_t::PIXEL_FORMAT_BGR, utime);
}
}  // namespace

TEST(ViewerProcess, SynthesisedMessagesBadOnesIgnoredMaxFramesAndExitCodes) {
  const std::string url = private_lcm_url();
  const std::string dir = ::testing::TempDir() + "/viewer_synth";
  std::filesystem::remove_all(dir);
  Subprocess v({binary_path("vsgrasp-viewer"), "--lcm-url", url, "--out", dir, "--max-frames", "3", "--wait", "0.2",
                "--grasp-offset", "/nonexistent.yaml"});
  ASSERT_TRUE(v.wait_for_output("LCM ", 10s)) << v.output();
  EXPECT_NE(v.output().find("running headless"), std::string::npos) << v.output();
  LcmNode node(url);
  for (int i = 1; i <= 6 && v.running(); ++i) {
    const int64_t u = i * 100000;
    camera_info_t info = pepper_camera();
    info.utime = u;
    node.publish("CAMERA_BOTTOM", test_image(u));
    node.publish("CAMERA_BOTTOM_INFO", info);
    tracked_pose_t bad = make_pose(u, kCMo);
    bad.pose.quaternion[0] = 3;  // not a rotation: counted, ignored
    node.publish("OBJECT_POSE", bad);
    const uint8_t junk[5] = {1, 2, 3, 4, 5};
    node.publish_raw("HAND_POSE", junk, sizeof junk);  // does not decode
    node.publish("OBJECT_POSE", make_pose(u, kCMo));
    std::this_thread::sleep_for(100ms);  // paced on purpose, as a camera sends: --max-frames 3 ends it mid-stream
  }
  ASSERT_EQ(v.wait(10s), 0) << v.output();
  EXPECT_EQ(count_pngs(dir), 3) << v.output();
  EXPECT_NE(v.output().find("bad messages ignored"), std::string::npos);
  EXPECT_EQ(v.output().find(" 0 bad messages ignored"), std::string::npos) << v.output();
  // The box is on the first frame written.
  const cv::Mat png = cv::imread(dir + "/frame_100000.png");
  ASSERT_FALSE(png.empty()) << v.output();
  EXPECT_GT(cv::countNonZero(changed(png, to_bgr_mat(test_image(1)))), 500);

  Subprocess bad({binary_path("vsgrasp-viewer"), "--lcm-url", url, "--headless", "--model", "/nonexistent.cao"});
  EXPECT_EQ(bad.wait(10s), 2) << bad.output();
  EXPECT_NE(bad.output().find("/nonexistent.cao"), std::string::npos);
}

TEST(ViewerProcess, OverlaysOnALogRecordedFromTheSimulatorAndTrackers) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::string dir = ::testing::TempDir() + "/viewer_log";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string log = dir + "/run.lcmlog";
  // 1. Record: the simulator (hand over the box, head turned to it) and both trackers.
  ASSERT_NO_FATAL_FAILURE(record_hand_over_box_run(log, 4));
  // What the log holds: images and poses by utime.
  std::map<int64_t, cv::Mat> images;
  std::map<int64_t, tracked_pose_t> objects, hands;
  camera_info_t info{};
  {
    lcm::LogFile lf(log, "r");
    ASSERT_TRUE(lf.good());
    for (const lcm::LogEvent* ev = lf.readNextEvent(); ev; ev = lf.readNextEvent()) {
      if (ev->channel == "CAMERA_BOTTOM") {
        image_t img;
        if (img.decode(ev->data, 0, ev->datalen) > 0) images[img.utime] = to_bgr_mat(img);
      } else if (ev->channel == "CAMERA_BOTTOM_INFO") {
        info.decode(ev->data, 0, ev->datalen);
      } else if (ev->channel == "OBJECT_POSE" || ev->channel == "HAND_POSE") {
        tracked_pose_t p;
        if (p.decode(ev->data, 0, ev->datalen) > 0) (ev->channel == "OBJECT_POSE" ? objects : hands)[p.source_utime] = p;
      }
    }
  }
  ASSERT_GE(images.size(), 30u);
  ASSERT_GE(objects.size(), 10u);
  ASSERT_GE(hands.size(), 10u);
  // 2. Replay into the viewer, PNGs and a video.
  const std::string out = dir + "/frames";
  {
    const std::string url2 = private_lcm_url();
    servo::GraspOffset taught;  // the servo's file: oMh* is what the viewer draws
    taught.oMh_star = vpHomogeneousMatrix(vpTranslationVector(0, 0, 0.09), vpThetaUVector(3.14159265, 0, 0));
    taught.cMdBox = vpHomogeneousMatrix(vpTranslationVector(0, 0.05, 0.35), vpThetaUVector(3.14159265, 0, 0));
    servo::save_grasp_offset(taught, dir + "/grasp_offset.yaml");
    Subprocess v({binary_path("vsgrasp-viewer"), "--lcm-url", url2, "--headless", "--out", out, "--video", dir + "/run.avi",
                  "--grasp-offset", dir + "/grasp_offset.yaml"});
    ASSERT_TRUE(v.wait_for_output("LCM ", 10s)) << v.output();
    Subprocess player({"/usr/bin/lcm-logplayer", "--lcm-url=" + url2, log});
    EXPECT_EQ(player.wait(30s), 0) << player.output();
    // Until the last image's frame is written: it is never superseded, so it
    // comes out once its poses are in or after --wait (0.5 s by default).
    const std::string last_png = out + "/frame_" + std::to_string(images.rbegin()->first) + ".png";
    const auto deadline = std::chrono::steady_clock::now() + 15s;
    std::string line;
    while (!std::filesystem::exists(last_png) && std::chrono::steady_clock::now() < deadline)
      v.read_line(line, 20ms);  // keeps its output drained
    EXPECT_TRUE(std::filesystem::exists(last_png)) << last_png << " not written in 15 s\n" << v.output();
    v.signal(SIGINT);  // finishes the frame in hand and the files, exits 0
    ASSERT_EQ(v.wait(10s), 0) << v.output();
    std::printf("%s", v.output().c_str());
    EXPECT_NE(v.output().find("desired hand frame from"), std::string::npos) << v.output();
  }
  // 3. Every PNG is its own image with its own poses drawn, and nothing elsewhere.
  const Projector cam(info);
  const vpHomogeneousMatrix grasp_offset(vpTranslationVector(0, 0, 0.09), vpRotationMatrix(vpThetaUVector(3.14159265, 0, 0)));
  int pngs = 0, with_box = 0, with_hand = 0, box_seen = 0;
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    ASSERT_EQ(name.rfind("frame_", 0), 0u) << name;
    const int64_t utime = std::stoll(name.substr(6, name.size() - 10));
    ++pngs;
    const auto raw = images.find(utime);
    ASSERT_NE(raw, images.end()) << name << " is not the utime of a logged image";
    const cv::Mat png = cv::imread(e.path().string());
    ASSERT_EQ(png.size(), raw->second.size());
    const cv::Mat mask = changed(png, raw->second);
    cv::Mat allowed = cv::Mat::zeros(png.size(), CV_8U);
    allowed(cv::Rect(0, 0, png.cols, 70)) = 255;  // the panel
    auto allow_around = [&](const std::vector<cv::Point2d>& pts, int margin) {
      if (pts.empty()) return;
      std::vector<cv::Point> p(pts.begin(), pts.end()), hull;
      cv::convexHull(p, hull);
      cv::Mat m = cv::Mat::zeros(png.size(), CV_8U);
      cv::fillConvexPoly(m, hull, 255);
      cv::dilate(m, m, cv::Mat(), cv::Point(-1, -1), margin);
      allowed |= m;
    };
    const auto o = objects.find(utime);
    std::vector<cv::Point2d> hand_px;  // the hand frame, its markers and the desired hand frame
    if (o != objects.end() && o->second.status != tracked_pose_t::STATUS_LOST) {
      const vpHomogeneousMatrix cMhs = to_vp(o->second.pose) * grasp_offset;
      for (const cv::Point3d& a : {cv::Point3d(0, 0, 0), cv::Point3d(0.04, 0, 0), cv::Point3d(0, 0.04, 0), cv::Point3d(0, 0, 0.04)})
        if (auto q = cam.project(transform(cMhs, a))) hand_px.push_back(*q);
      std::vector<cv::Point2d> px;
      for (const auto& p : box_model().points)
        if (auto q = cam.project(transform(to_vp(o->second.pose), p))) px.push_back(*q);
      allow_around(px, 3);
      ++with_box;
      // The box edges are drawn: green (or orange) pixels near a projected corner.
      bool coloured = false;
      for (const auto& p : px) coloured = coloured || near_pixel(png, p, 2, o->second.status == tracked_pose_t::STATUS_TRACKING ? greenish : orangeish);
      box_seen += coloured;  // not if the pose came too late for its image (counted by the viewer)
      if (!coloured) std::printf("%s: no box colour at the corners (%s)\n", name.c_str(), tracked_status_name(o->second.status).c_str());
    }
    const auto h = hands.find(utime);
    if (h != hands.end()) {
      std::vector<cv::Point2d>& px = hand_px;
      if (h->second.status != tracked_pose_t::STATUS_LOST) {
        const vpHomogeneousMatrix cMh = to_vp(h->second.pose);
        for (const cv::Point3d& a : {cv::Point3d(0, 0, 0), cv::Point3d(0.04, 0, 0), cv::Point3d(0, 0.04, 0), cv::Point3d(0, 0, 0.04)})
          if (auto q = cam.project(transform(cMh, a))) px.push_back(*q);
        ++with_hand;
      }
      for (const auto& m : h->second.markers) px.emplace_back(m.u, m.v);
    }
    allow_around(hand_px, 25);  // marker ellipses and their ids, the axis labels, the line from h to h*
    EXPECT_EQ(cv::countNonZero(mask & ~allowed), 0) << name << ": pixels changed away from its own overlays";
    EXPECT_GT(cv::countNonZero(mask), 0) << name;
  }
  std::printf("%d PNGs, %d with an object pose (%d drawn), %d with the hand frame; %.1f s\n", pngs, with_box, box_seen, with_hand,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  EXPECT_GE(pngs, 15);
  EXPECT_GE(with_box, 8);
  EXPECT_GE(box_seen, with_box * 8 / 10);
  EXPECT_GE(with_hand, 8);
  cv::VideoCapture cap(dir + "/run.avi");
  ASSERT_TRUE(cap.isOpened());
  int frames = 0;
  cv::Mat m;
  while (cap.read(m)) ++frames;
  EXPECT_EQ(frames, pngs);
  if (!::testing::Test::HasFailure()) std::filesystem::remove(log);  // 20 MB; the PNGs stay for a look
}
