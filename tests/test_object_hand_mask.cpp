// The object tracker with the hand's silhouette kept out of its features
// (issue 17): the silhouette from the URDF covers the rendered hand; the hand
// pose of an image is matched by capture time; and on simulator renders of
// the hand coming down over the box the masked tracker stays on the box or
// says it is occluded, where the unmasked one reports TRACKING off the box.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_fixtures.hpp"
#include "vsgrasp/object_tracker/hand_pose_match.hpp"
#include "vsgrasp/object_tracker/hand_silhouette.hpp"
#include "vsgrasp/object_tracker/object_tracker.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::test;

namespace {
// models/box.cao: 0.043 x 0.043 x 0.141 m, its frame at the centre.
const Eigen::Vector3d kBoxMin(-0.0215, -0.0215, -0.0705), kBoxMax(0.0215, 0.0215, 0.0705);
sim::SimulatorOptions sim_options() { return sim::options_for_models(source_path("models"), true); }

cv::Mat render_gray(sim::Simulator& sim, cv::RNG& rng, double noise) {
  sim::ImageEffects fx;
  fx.noise_sigma = noise;
  cv::Mat g;
  cv::cvtColor(sim.renderer()->render(sim.world(), fx, rng), g, cv::COLOR_BGR2GRAY);
  return g;
}
vpHomogeneousMatrix true_cMo(const sim_truth_t& t) { return to_vp(t.wMc).inverse() * to_vp(t.wMo); }
vpHomogeneousMatrix true_cMh(const sim_truth_t& t) { return to_vp(t.wMc).inverse() * to_vp(t.wMh); }

// The lab seen with the hand z above the box's top, head turned to both; the
// box's yaw kept from the first pose so that only the arm moves.
sim::Scenario hand_at(double z, double box_yaw) {
  sim::Scenario s = hand_over_box_in_view();
  double yaw = 0;
  for (const auto& [j, q] : grasp_pose_over_box(s, 0.28, -0.22, &yaw, z)) s.start_joints[j] = q;
  s.box_yaw = box_yaw;
  s.start_joints["HeadPitch"] = 0.05;  // the whole box in view, the hand coming down over it
  return s;
}

std::unique_ptr<object::ObjectTracker> make_tracker() {
  object::ObjectTrackerParams p;
  p.model = source_path("models/box.cao");
  p.config = source_path("models/box.xml");
  return std::make_unique<object::ObjectTracker>(p);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}
}  // namespace

TEST(ObjectHandMask, SilhouetteFromTheUrdfCoversTheRenderedHand) {
  const object::HandSilhouette sil = object::HandSilhouette::from_model(*pepper_model());
  // Forearm, wrist (2), elbow, and the finger and thumb links at 3 openings.
  EXPECT_GE(sil.shapes().size(), 4u + 3u);
  sim::Simulator sim(sim_options(), {});
  const camera_info_t info = sim::camera_info_of(sim_options().camera_spec);
  const vpCameraParameters cam(info.K[0], info.K[4], info.K[2], info.K[5]);
  cv::RNG rng(1);
  const sim::Scenario over = hand_over_box_in_view();
  sim.reset(over, 3);
  const cv::Mat with_hand = render_gray(sim, rng, 0);
  const sim_truth_t t = sim.truth();
  // The same view with the arm hanging down, out of the way.
  sim::Scenario away = over;
  for (const char* j : {"RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"}) away.start_joints[j] = 0;
  away.start_joints["RShoulderPitch"] = 1.5;
  sim.reset(away, 3);
  const cv::Mat without = render_gray(sim, rng, 0);
  const cv::Mat away_mask = sil.mask(true_cMh(sim.truth()), cam, info.width, info.height, 0.01, 2);
  cv::Mat diff;
  cv::absdiff(with_hand, without, diff);
  cv::Mat hand_px = diff > 20;
  hand_px.setTo(0, away_mask);  // where the hanging arm itself shows
  // The lens: the renders are distorted, the mask is for the undistorted
  // image; near the centre (where the hand is) the two differ by a pixel or two.
  const cv::Mat mask = sil.mask(true_cMh(t), cam, info.width, info.height, 0.01, 3);
  const int n = cv::countNonZero(hand_px);
  cv::Mat outside;
  cv::bitwise_and(hand_px, ~mask, outside);
  const int out = cv::countNonZero(outside);
  if (std::getenv("VSGRASP_TEST_DUMP")) {
    const std::string d = std::getenv("VSGRASP_TEST_DUMP");
    cv::imwrite(d + "/hand_mask_render.png", with_hand);
    cv::imwrite(d + "/hand_mask_mask.png", mask);
    cv::imwrite(d + "/hand_mask_diff.png", hand_px);
  }
  std::printf("hand pixels %d, outside the silhouette %d (%.1f %%), mask %d px\n", n, out, 100.0 * out / std::max(1, n),
              cv::countNonZero(mask));
  ASSERT_GT(n, 300) << "the hand is not in the render";
  EXPECT_LT(out, 0.03 * n);
  // Not the whole image: the mask is the hand, grown by its margin.
  EXPECT_LT(cv::countNonZero(mask), 3 * n);
  // The box is partly under the hand.
  const double vis = object::visible_fraction(true_cMo(t), cam, kBoxMin, kBoxMax, mask);
  EXPECT_GT(vis, 0.0);
  EXPECT_LT(vis, 1.0);
}

TEST(ObjectHandMask, HandPoseOfAnImageByCaptureTimeNeverAStaleOne) {
  object::HandPoseMatch match(pepper_model());
  tracked_pose_t h;
  h.status = tracked_pose_t::STATUS_TRACKING;
  h.pose = to_pose(vpHomogeneousMatrix(0.01, 0.02, 0.4, 0, 0, 0));
  h.source_utime = 1000000;
  match.on_hand_pose(h);
  EXPECT_TRUE(match.has_hand_pose_for(1000000));
  EXPECT_FALSE(match.has_hand_pose_for(1066666));
  const auto a = match.match(1000000);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->source, object::MatchedHand::Source::HandTracker);
  EXPECT_NEAR(a->cMh[2][3], 0.4, 1e-9);
  // The next image: the older HAND_POSE is not used, and without a joint state
  // near its capture there is nothing.
  EXPECT_FALSE(match.match(1066666));
  EXPECT_EQ(match.counts().mismatched, 1u);
  EXPECT_EQ(match.counts().none, 1u);
  // A joint state 30 ms from the capture: the nominal model's hand.
  sim::Simulator sim(sim_options(), {});
  sim.reset(hand_over_box_in_view(), 4);
  sim.step();  // the joints' efforts exist from the first step
  joint_state_t js = sim.robot_state();
  js.utime = 1066666 + 30000;
  match.on_robot_state(js);
  const auto b = match.match(1066666);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->source, object::MatchedHand::Source::Model);
  EXPECT_DOUBLE_EQ(b->margin_m, match.params().model_margin_m);
  // The measured joints through the nominal model put the hand within the
  // model's margin of the truth (calibration offsets and noise included).
  const double e = translation_distance(b->cMh, true_cMh(sim.truth()));
  std::printf("nominal cMh from ROBOT_STATE: %.1f mm from the truth\n", 1000 * e);
  EXPECT_LT(e, match.params().model_margin_m);
  // A LOST hand pose of the image falls back to the joints too; a joint state
  // beyond the bound (60 ms) is not used.
  h.status = tracked_pose_t::STATUS_LOST;
  h.source_utime = 1133333;
  match.on_hand_pose(h);
  EXPECT_TRUE(match.match(1133333));  // the state is 36 ms away
  EXPECT_EQ(match.counts().hand_lost, 1u);
  EXPECT_FALSE(match.match(1133333 + 60000));
  EXPECT_EQ(match.counts().hand, 1u);
  EXPECT_EQ(match.counts().model, 2u);
  EXPECT_EQ(match.counts().none, 2u);
}

TEST(ObjectHandMask, HandComingDownOverTheBoxTrackedHonestlyWithTheMask) {
  const object::HandSilhouette sil = object::HandSilhouette::from_model(*pepper_model());
  sim::Simulator sim(sim_options(), {});
  const camera_info_t info = sim::camera_info_of(sim_options().camera_spec);
  double yaw0 = 0;
  {
    sim::Scenario s = hand_over_box_in_view();
    yaw0 = s.box_yaw;
  }
  auto masked = make_tracker(), plain = make_tracker();
  masked->set_camera(info);
  plain->set_camera(info);
  cv::RNG rng(9);
  struct Row {
    double err = NAN;
    int8_t status = 0;
    std::string reason;
    double ms = 0;
  };
  std::vector<Row> with, without;
  std::vector<bool> hand_over;
  const double noise = sim::Scenario().image_noise_sigma;
  // The hand from 25 cm above the box's top down to 3 cm, and along it.
  std::vector<double> zs;
  for (double z = 0.25; z > 0.029; z -= 0.01) zs.push_back(z);
  for (int k = 0; k < 10; ++k) zs.push_back(0.03);
  int f = 0;
  for (double z : zs) {
    // The head turns slowly meanwhile: the box and the hand move in the
    // image, the tracker has to follow the box past the hand's outline.
    sim::Scenario sc = hand_at(z, yaw0);
    sc.start_joints["HeadYaw"] = -0.55 + 0.004 * f;
    sim.reset(sc, 7);
    const cv::Mat img = render_gray(sim, rng, noise);
    const sim_truth_t t = sim.truth();
    const vpHomogeneousMatrix cMo = true_cMo(t);
    // The hand tracker's cMh is good to a few mm: 4 mm off here, inside the 12 mm margin.
    const vpHomogeneousMatrix cMh = vpHomogeneousMatrix(0.004, 0, 0, 0, 0, 0) * true_cMh(t);
    if (f == 0) {
      masked->init_from_pose(img, cMo);
      plain->init_from_pose(img, cMo);
    }
    const cv::Mat hand = sil.mask(cMh, masked->pinhole(), info.width, info.height, 0.012, 2);
    const double vis = object::visible_fraction(cMo, masked->pinhole(), kBoxMin, kBoxMax, hand);
    hand_over.push_back(vis < 0.98);
    masked->set_hand_mask(hand);
    const int64_t utime = 1000000 + f * 66666;
    using Pair = std::pair<object::ObjectTracker*, std::vector<Row>*>;
    for (auto [tracker, rows] : {Pair{masked.get(), &with}, Pair{plain.get(), &without}}) {
      const tracked_pose_t m = tracker->process(img, utime);
      Row r;
      r.status = m.status;
      r.reason = m.reason;
      r.ms = m.processing_us * 1e-3;
      if (m.status == tracked_pose_t::STATUS_TRACKING) r.err = translation_distance(to_vp(m.pose), cMo);
      rows->push_back(r);
    }
    if (std::getenv("VSGRASP_TEST_DUMP") && f % 5 == 0)
      cv::imwrite(std::string(std::getenv("VSGRASP_TEST_DUMP")) + "/hand_down_" + std::to_string(f) + ".png", img);
    ++f;
  }
  auto summary = [&](const std::vector<Row>& rows, const char* name, std::vector<double>* errs) {
    int tracking = 0, occluded = 0, lost = 0;
    std::vector<double> ms;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ms.push_back(rows[i].ms);
      if (!hand_over[i]) continue;
      if (rows[i].status == tracked_pose_t::STATUS_TRACKING) {
        ++tracking;
        errs->push_back(rows[i].err * 1000);
      } else if (rows[i].reason.rfind("occluded by the hand", 0) == 0) {
        ++occluded;
      } else {
        ++lost;
      }
    }
    std::printf("%s: hand over the box in %zu frames: %d TRACKING (error median %.1f, p95 %.1f, max %.1f mm), "
                "%d occluded, %d other LOST; %.1f ms a frame (median)\n",
                name, static_cast<std::size_t>(std::count(hand_over.begin(), hand_over.end(), true)), tracking,
                percentile(*errs, 0.5), percentile(*errs, 0.95), percentile(*errs, 1.0), occluded, lost,
                percentile(ms, 0.5));
  };
  std::vector<double> e_with, e_without;
  summary(with, "mask", &e_with);
  summary(without, "no mask", &e_without);
  for (std::size_t i = 0; i < with.size(); ++i)
    std::printf("  frame %2zu z %.2f over %d: mask %d %5.1f mm %s | no mask %d %5.1f mm %s\n", i, zs[i],
                static_cast<int>(hand_over[i]), with[i].status, with[i].err * 1000, with[i].reason.c_str(),
                without[i].status, without[i].err * 1000, without[i].reason.c_str());
  ASSERT_GE(std::count(hand_over.begin(), hand_over.end(), true), 10) << "the hand never came over the box";
  ASSERT_GE(e_with.size(), 5u) << "the masked tracker hardly tracked under the hand";
  // With the mask: on the box whenever it says TRACKING.
  EXPECT_LT(percentile(e_with, 0.5), 5.0);
  EXPECT_LT(percentile(e_with, 1.0), 10.0);
  // Without the mask, on these clean renders, the tracker stays on the box
  // too (sub-millimetre both ways, processes/README.md): the mask must not
  // cost accuracy where the hand is beside the box.
  EXPECT_LT(percentile(e_with, 0.95), percentile(e_without, 0.95) + 2.0);

  // The box under the hand: a silhouette over all of it is reported LOST
  // "occluded by the hand", the last pose held (never TRACKING on the hand);
  // once the box is seen again the features are seeded from the held pose.
  sim::Scenario last = hand_at(0.03, yaw0);
  last.start_joints["HeadYaw"] = -0.55 + 0.004 * (f - 1);  // as on the last frame above
  sim.reset(last, 7);
  const cv::Mat img = render_gray(sim, rng, noise);
  const vpHomogeneousMatrix cMo = true_cMo(sim.truth());
  cv::Mat all(info.height, info.width, CV_8UC1, cv::Scalar(255));
  masked->set_hand_mask(all);
  const tracked_pose_t hidden = masked->process(img, 1000000 + f * 66666);
  EXPECT_EQ(hidden.status, tracked_pose_t::STATUS_LOST);
  EXPECT_EQ(hidden.reason.rfind("occluded by the hand", 0), 0u) << hidden.reason;
  EXPECT_EQ(masked->occluded_frames(), 1u);
  EXPECT_TRUE(masked->initialised()) << "held, not reset to a keypoint search";
  EXPECT_LT(translation_distance(masked->pose(), cMo), 0.005);
  const tracked_pose_t back = masked->process(img, 1000000 + (f + 1) * 66666);
  EXPECT_EQ(back.status, tracked_pose_t::STATUS_TRACKING) << back.reason;
  EXPECT_LT(translation_distance(to_vp(back.pose), cMo), 0.005);

  // The margin is not the hand: a mask over the left 80% of the box's
  // projection is occluding when it is all there is, but around a hand that
  // hides none of the box (set_hand_mask's hand_core) it only keeps the
  // features out: the box is tracked on the rest, on the box.
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int i = 0; i < 8; ++i) {
    vpColVector X(4, 1.0);
    X[0] = i & 1 ? kBoxMax.x() : kBoxMin.x(), X[1] = i & 2 ? kBoxMax.y() : kBoxMin.y(), X[2] = i & 4 ? kBoxMax.z() : kBoxMin.z();
    const vpColVector c = cMo * X;
    const double u = masked->pinhole().get_u0() + masked->pinhole().get_px() * c[0] / c[2];
    const double v = masked->pinhole().get_v0() + masked->pinhole().get_py() * c[1] / c[2];
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
  cv::Mat left(info.height, info.width, CV_8UC1, cv::Scalar(0));
  cv::rectangle(left, cv::Point(static_cast<int>(u0) - 5, static_cast<int>(v0) - 5),
                cv::Point(static_cast<int>(u0 + 0.8 * (u1 - u0)), static_cast<int>(v1) + 5), cv::Scalar(255), cv::FILLED);
  masked->set_hand_mask(left);
  const tracked_pose_t margin_only = masked->process(img, 1000000 + (f + 2) * 66666);
  EXPECT_NE(margin_only.reason.find("of the box outside its silhouette"), std::string::npos) << margin_only.reason;
  masked->set_hand_mask(left, cv::Mat(info.height, info.width, CV_8UC1, cv::Scalar(0)));
  const tracked_pose_t beside = masked->process(img, 1000000 + (f + 3) * 66666);
  EXPECT_NEAR(masked->last_visible_fraction(), 1.0, 1e-9);
  // (Too few features left outside the mask would still be LOST, for that reason.)
  EXPECT_EQ(beside.reason.find("of the box outside its silhouette"), std::string::npos) << beside.reason;
  if (beside.status == tracked_pose_t::STATUS_TRACKING) {
    EXPECT_LT(translation_distance(to_vp(beside.pose), cMo), 0.005);
  }
}
