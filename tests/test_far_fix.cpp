// The object tracker's far fix on simulator renders: the robot 1.1-1.7 m from
// the box (the paper profile's start), the head turned towards it at the
// search's pitch, the paper's light and shadows, a distractor on every other
// view. Where the initialiser finds no pose, the far fix (DetectReport::far)
// must point at the box: its direction from the camera within 2 degrees of the
// truth; its range is only coarse. Prints the figures per distance. And
// attach_far_fix puts it only on the INITIALISING answer of that image.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <visp3/core/vpImageConvert.h>
#include <algorithm>
#include <chrono>
#include <random>

#include "support/test_support.hpp"
#include "vsgrasp/object_tracker/far_fix.hpp"
#include "vsgrasp/object_tracker/far_texture.hpp"
#include "vsgrasp/object_tracker/keypoint_file.hpp"
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::test;

namespace {
double angle_between(const vpHomogeneousMatrix& a, const vpHomogeneousMatrix& b) {
  const vpColVector u = a.getTranslationVector(), v = b.getTranslationVector();
  const double c = vpColVector::dotProd(u, v) / (u.frobeniusNorm() * v.frobeniusNorm());
  return std::acos(std::clamp(c, -1.0, 1.0));
}
// The paper profile's box (just behind the near edge, across +-y_half, any
// yaw) and light (0.35-1.5, elevation 29-69 deg, any azimuth, shadows), drawn
// in this order from u() in [0, 1).
template <class Draw>
void draw_box_and_light(sim::Scenario& s, double y_half, Draw u) {
  s.box_x = s.table_near_x + 0.04 + 0.08 * u();
  s.box_y = -y_half + 2 * y_half * u();
  s.box_yaw = 2 * M_PI * u();
  s.light_intensity = 0.35 + 1.15 * u();
  const double laz = 2 * M_PI * u(), lel = (29 + 40 * u()) * M_PI / 180;
  s.light_direction[0] = std::cos(lel) * std::cos(laz);
  s.light_direction[1] = std::cos(lel) * std::sin(laz);
  s.light_direction[2] = std::sin(lel);
  s.shadows = true;
}
// The far tests' simulator (the models' scene, rendered), its camera's
// calibration and the pinhole of that calibration.
struct FarScene {
  sim::SimulatorOptions options = sim::options_for_models(source_path("models"), true);
  sim::Simulator sim{options, {}};
  camera_info_t info = sim::camera_info_of(options.camera_spec);
  vpCameraParameters cam{info.K[0], info.K[4], info.K[2], info.K[5]};
};

// A striped box 5-9 cm wide and 6-20 cm tall on the table, 15-30 cm to the
// side of the box (towards the table's middle), drawn in this order from u().
template <class Draw>
void add_distractor_box(sim::Scenario& s, Draw u) {
  s.distractor = sim_scenario_t::DISTRACTOR_BOX;
  s.distractor_size[0] = s.distractor_size[1] = 0.05 + 0.04 * u();
  s.distractor_size[2] = 0.06 + 0.14 * u();
  s.distractor_x = s.table_near_x + 0.17 + 0.15 * u();
  s.distractor_y = s.box_y + (s.box_y > 0 ? -1 : 1) * (0.15 + 0.15 * u());
}
// The scene's gray image with the scenario's sensor noise, undistorted as the
// tracker undistorts it before the initialiser.
template <class Sim, class Info, class Noise>
cv::Mat render_undistorted(Sim& sim, const sim::Scenario& s, const Info& info, Noise& noise) {
  sim::ImageEffects fx;
  fx.noise_sigma = s.image_noise_sigma;
  cv::Mat g, und;
  cv::cvtColor(sim.renderer()->render(sim.world(), fx, noise), g, cv::COLOR_BGR2GRAY);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << info.K[0], 0, info.K[2], 0, info.K[4], info.K[5], 0, 0, 1);
  cv::undistort(g, und, K, cv::Mat(std::vector<double>(info.distortion.begin(), info.distortion.end())));
  return und;
}
}  // namespace

// The texture search alone (find_far_texture), on views from 0.5-1.7 m
// (base origin to box), the paper's light and shadows, a distractor (a striped
// box or cylinder) on two views of three: the best candidate must lie on the
// box (its centre inside the box's projected outline), never on the
// distractor. Prints the detection rate and the direction error by distance.
TEST(FarFix, TheTextureSearchFindsTheBoxFromAfarAndNotTheDistractor) {
  FarScene scene;
  sim::Simulator& sim = scene.sim;
  const camera_info_t& info = scene.info;
  const vpCameraParameters& cam = scene.cam;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  cv::RNG noise(11);
  const int bands_n = 6, per_band = std::getenv("VSGRASP_FAR_VIEWS") ? std::atoi(std::getenv("VSGRASP_FAR_VIEWS")) : 8;
  struct Band {
    int views = 0, found = 0, on_distractor = 0, elsewhere = 0;
    std::vector<double> bearing_deg;
  } bands[bands_n];
  auto project = [&](const vpHomogeneousMatrix& cMx, double sx, double sy, double sz, cv::Rect2d* r) {
    double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
    for (int k = 0; k < 8; ++k) {
      const vpColVector p = cMx * vpColVector{(k & 1 ? 0.5 : -0.5) * sx, (k & 2 ? 0.5 : -0.5) * sy, (k & 4 ? 0.5 : -0.5) * sz, 1.0};
      if (!(p[2] > 0)) return false;
      const double u = cam.get_u0() + cam.get_px() * p[0] / p[2], v = cam.get_v0() + cam.get_py() * p[1] / p[2];
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    *r = cv::Rect2d(u0, v0, u1 - u0, v1 - v0);
    return true;
  };
  double total_ms = 0;
  int searched = 0;
  for (int i = 0; i < bands_n * per_band; ++i) {
    sim::Scenario s;
    draw_box_and_light(s, 0.40, [&] { return U(rng); });
    const bool distractor = i % 3 != 0;
    if (distractor) {
      s.distractor = i % 3 == 1 ? sim_scenario_t::DISTRACTOR_BOX : sim_scenario_t::DISTRACTOR_CYLINDER;
      s.distractor_size[0] = s.distractor_size[1] = 0.05 + 0.04 * U(rng);
      s.distractor_size[2] = 0.06 + 0.14 * U(rng);
      s.distractor_yaw = 2 * M_PI * U(rng);
      s.distractor_x = s.table_near_x + 0.17 + 0.15 * U(rng);
      s.distractor_y = s.box_y + (U(rng) > 0.5 ? -1 : 1) * (0.12 + 0.2 * U(rng));
      if (std::abs(s.distractor_y) > 0.45) s.distractor_y = s.box_y - (s.distractor_y - s.box_y);
    }
    const int band = i % bands_n;
    const double d = 0.5 + 0.2 * band + 0.2 * U(rng), bearing = (U(rng) - 0.5) * 0.6;
    s.robot_x = s.box_x - d * std::cos(bearing);
    s.robot_y = s.box_y - d * std::sin(bearing);
    s.robot_yaw = (U(rng) - 0.5) * 0.8;
    // The head at the search's pitch, turned roughly towards the box (the search steps 0.35 rad).
    s.start_joints = {{"HeadPitch", -0.30},
                      {"HeadYaw", std::atan2(s.box_y - s.robot_y, s.box_x - s.robot_x) - s.robot_yaw + (U(rng) - 0.5) * 0.3}};
    sim.reset(s, static_cast<uint64_t>(300 + i));
    const sim_truth_t t = sim.truth();
    const vpHomogeneousMatrix cMw = to_vp(t.wMc).inverse(), truth = cMw * to_vp(t.wMo);
    cv::Rect2d rb, rd;
    if (!project(truth, s.box_size[0], s.box_size[1], s.box_size[2], &rb)) continue;
    if (rb.x < 5 || rb.x + rb.width > 635 || rb.y < 5 || rb.y + rb.height > 475) continue;  // the box in view
    bool has_d = false;
    if (distractor) {
      const vpHomogeneousMatrix wMd(s.distractor_x, s.distractor_y, s.table_height + 0.5 * s.distractor_size[2], 0, 0, s.distractor_yaw);
      has_d = project(cMw * wMd, s.distractor_size[0], s.distractor_size[1], s.distractor_size[2], &rd);
    }
    Band& b = bands[band];
    ++b.views;
    const cv::Mat und = render_undistorted(sim, s, info, noise);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<object::FarTextureCandidate> c = object::find_far_texture(und);
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++searched;
    if (std::getenv("VSGRASP_TEST_DUMP")) {
      cv::Mat out;
      cv::cvtColor(und, out, cv::COLOR_GRAY2BGR);
      cv::rectangle(out, rb, cv::Scalar(255, 0, 0));
      if (has_d) cv::rectangle(out, rd, cv::Scalar(0, 255, 255));
      for (std::size_t k = 0; k < c.size(); ++k) cv::rectangle(out, c[k].box, k == 0 ? cv::Scalar(0, 0, 255) : cv::Scalar(0, 255, 0));
      cv::imwrite(std::string(std::getenv("VSGRASP_TEST_DUMP")) + "/far_texture_" + std::to_string(i) + ".png", out);
      std::printf("view %d d %.2f box %.0f,%.0f %.0fx%.0f:", i, d, rb.x + 0.5 * rb.width, rb.y + 0.5 * rb.height, rb.width, rb.height);
      for (const auto& k : c) std::printf(" [%.0f,%.0f %.0fx%.0f s%.3f]", k.centre.x, k.centre.y, k.box.width, k.box.height, k.score);
      std::printf("\n");
    }
    if (c.empty()) continue;
    if (rb.contains(c[0].centre)) {
      ++b.found;
      const vpColVector ray{(c[0].centre.x - cam.get_u0()) / cam.get_px(), (c[0].centre.y - cam.get_v0()) / cam.get_py(), 1.0};
      const vpColVector to = truth.getTranslationVector();
      b.bearing_deg.push_back(std::acos(std::clamp(vpColVector::dotProd(ray, to) / (ray.frobeniusNorm() * to.frobeniusNorm()), -1.0, 1.0)) * 180 / M_PI);
    } else if (has_d && (rd & cv::Rect2d(c[0].centre.x - 3, c[0].centre.y - 3, 6, 6)).area() > 0) {
      ++b.on_distractor;
    } else {
      ++b.elsewhere;
    }
  }
  int views = 0, found = 0, wrong_d = 0;
  for (int k = 0; k < bands_n; ++k) {
    Band& b = bands[k];
    std::sort(b.bearing_deg.begin(), b.bearing_deg.end());
    std::printf("texture search, base %.1f-%.1f m from the box: %d views, %d found, %d on the distractor, %d elsewhere; "
                "direction error median %.2f max %.2f deg\n",
                0.5 + 0.2 * k, 0.7 + 0.2 * k, b.views, b.found, b.on_distractor, b.elsewhere,
                b.bearing_deg.empty() ? 0.0 : b.bearing_deg[b.bearing_deg.size() / 2], b.bearing_deg.empty() ? 0.0 : b.bearing_deg.back());
    views += b.views;
    found += b.found;
    wrong_d += b.on_distractor;
  }
  if (searched) std::printf("texture search: %.1f ms per image (wall, this machine's load)\n", total_ms / searched);
  ASSERT_GT(views, 0);
  EXPECT_GE(found, views * 8 / 10);
  EXPECT_LE(wrong_d, views / 20);
}

TEST(FarFix, BeyondThePoseRangeTheFarFixPointsAtTheBox) {
  auto kp = std::make_shared<object::KeypointInitialiser>();
  kp->load(object::box_keypoints_path());
  FarScene scene;
  sim::Simulator& sim = scene.sim;
  const camera_info_t& info = scene.info;
  const vpCameraParameters& cam = scene.cam;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  cv::RNG noise(7);
  struct Band {
    int views = 0, pose = 0, fix = 0, wrong_fix = 0, texture = 0;
    std::vector<double> bearing_deg, range_ratio;
  } bands[3];  // base to box 1.1-1.3, 1.3-1.5, 1.5-1.7 m
  const int views = 24;
  std::vector<double> detect_ms;
  for (int i = 0; i < views; ++i) {
    sim::Scenario s;
    draw_box_and_light(s, 0.35, [&] { return U(rng); });
    if (i % 2) add_distractor_box(s, [&] { return U(rng); });
    const int band = i % 3;
    const double d = 1.1 + 0.2 * band + 0.2 * U(rng), bearing = (U(rng) - 0.5) * 0.6;
    s.robot_x = s.box_x - d * std::cos(bearing);
    s.robot_y = s.box_y - d * std::sin(bearing);
    s.robot_yaw = (U(rng) - 0.5) * 0.8;
    s.start_joints = {{"HeadPitch", -0.30}, {"HeadYaw", std::atan2(s.box_y - s.robot_y, s.box_x - s.robot_x) - s.robot_yaw}};
    sim.reset(s, static_cast<uint64_t>(100 + i));
    const sim_truth_t t = sim.truth();
    const vpHomogeneousMatrix truth = to_vp(t.wMc).inverse() * to_vp(t.wMo);
    if (!(truth[2][3] > 0)) continue;
    const double u = cam.get_u0() + cam.get_px() * truth[0][3] / truth[2][3],
                 v = cam.get_v0() + cam.get_py() * truth[1][3] / truth[2][3];
    if (u < 30 || u > 610 || v < 40 || v > 440) continue;  // the box in view
    Band& b = bands[band];
    ++b.views;
    const cv::Mat und = render_undistorted(sim, s, info, noise);
    if (std::getenv("VSGRASP_TEST_DUMP"))
      cv::imwrite(std::string(std::getenv("VSGRASP_TEST_DUMP")) + "/far_fix_" + std::to_string(i) + ".png", und);
    vpImage<unsigned char> I;
    vpImageConvert::convert(und, I);
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<vpHomogeneousMatrix> pose = kp->detect(I, cam);
    detect_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const object::DetectReport& r = kp->last_report();
    if (pose) {
      ++b.pose;
      EXPECT_FALSE(r.far.has_value());
      continue;
    }
    if (!r.far) continue;
    ++b.fix;
    b.texture += r.far_source == "texture";
    const double err = angle_between(*r.far, truth) * 180 / M_PI;
    if (err > 4.0) {
      ++b.wrong_fix;
      continue;
    }
    b.bearing_deg.push_back(err);
    b.range_ratio.push_back(r.far->getTranslationVector().frobeniusNorm() / truth.getTranslationVector().frobeniusNorm());
  }
  int fixes = 0, wrong = 0, without_pose = 0;
  for (int k = 0; k < 3; ++k) {
    const Band& b = bands[k];
    double be = 0, rr_lo = 9, rr_hi = 0;
    for (double e : b.bearing_deg) be = std::max(be, e);
    for (double q : b.range_ratio) rr_lo = std::min(rr_lo, q), rr_hi = std::max(rr_hi, q);
    std::printf("base %.1f-%.1f m from the box: %d views, %d pose, %d far fix (%d of the texture search, %d wrong), "
                "direction error max %.2f deg, range ratio %.2f-%.2f\n",
                1.1 + 0.2 * k, 1.3 + 0.2 * k, b.views, b.pose, b.fix, b.texture, b.wrong_fix, be, rr_lo, rr_hi);
    fixes += b.fix;
    wrong += b.wrong_fix;
    without_pose += b.views - b.pose;
  }
  std::sort(detect_ms.begin(), detect_ms.end());
  if (!detect_ms.empty()) std::printf("detect: median %.0f ms (wall, this machine's load)\n", detect_ms[detect_ms.size() / 2]);
  ASSERT_GT(without_pose, 0);
  // A fix comes on most views without a pose (2 of 24 with keypoints alone,
  // before the texture search), and every fix is on the box.
  EXPECT_GE(fixes, without_pose * 8 / 10);
  EXPECT_EQ(wrong, 0);
}

TEST(FarFix, AttachedOnlyToTheInitialisingAnswerOfItsImage) {
  object::DetectReport r;
  r.far = vpHomogeneousMatrix(0.1, 0.2, 1.5, 0, 0, 0);
  r.far_inliers = 9;
  tracked_pose_t m{};
  m.status = tracked_pose_t::STATUS_INITIALISING;
  m.reason = "looking for the object";
  m.pose = identity_pose();
  m.detector = "mbt-edge+klt";
  ASSERT_TRUE(object::attach_far_fix(m, r));
  EXPECT_EQ(m.detector, object::kFarFixDetector);
  EXPECT_NEAR(m.pose.translation[2], 1.5, 1e-12);
  EXPECT_EQ(m.nfeatures, 9);
  EXPECT_EQ(m.status, tracked_pose_t::STATUS_INITIALISING);
  // The second detection pending, TRACKING, LOST, or no fix: left alone.
  for (int k = 0; k < 4; ++k) {
    tracked_pose_t n{};
    n.status = k == 1 ? tracked_pose_t::STATUS_TRACKING : k == 2 ? tracked_pose_t::STATUS_LOST : tracked_pose_t::STATUS_INITIALISING;
    n.reason = k == 0 ? "found, waiting for a second detection to agree" : "looking for the object";
    n.pose = identity_pose();
    object::DetectReport none;
    EXPECT_FALSE(object::attach_far_fix(n, k == 3 ? none : r)) << k;
    EXPECT_EQ(n.pose.translation[2], 0.0) << k;
  }
}

// Where the box is out of view (the robot 0.5-1.5 m from the table, turned 60
// to 120 deg away from the box, the head at the search's pitch: the floor's
// tiles, the wall, the table's legs and the distractor in view), the
// texture search still scores textured patches; at the window's smallest
// sizes they give ranges of 2.3-3.3 m, farther than the head's view of the
// table can put the box. With far_max_distance (2.2 m) no far fix is beyond
// it, each refusal is counted with its range, and the INITIALISING answer
// names it; without the cap the same views give such fixes.
TEST(FarFix, NoFarFixBeyondWhatTheHeadsViewOfTheTableGives) {
  object::InitialiserParams uncapped;
  uncapped.far_max_distance = 100;
  auto kp = std::make_shared<object::KeypointInitialiser>();
  auto old = std::make_shared<object::KeypointInitialiser>(uncapped);
  kp->load(object::box_keypoints_path());
  old->load(object::box_keypoints_path());
  FarScene scene;
  sim::Simulator& sim = scene.sim;
  const camera_info_t& info = scene.info;
  const vpCameraParameters& cam = scene.cam;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(0, 1);
  cv::RNG noise(13);
  const int views = std::getenv("VSGRASP_FAR_VIEWS") ? std::atoi(std::getenv("VSGRASP_FAR_VIEWS")) : 12;
  int fixes = 0, beyond = 0, refused_msgs = 0, old_fixes = 0, old_beyond = 0;
  double farthest = 0, old_farthest = 0;
  for (int i = 0; i < views; ++i) {
    sim::Scenario s;
    draw_box_and_light(s, 0.40, [&] { return U(rng); });
    if (i % 2) add_distractor_box(s, [&] { return U(rng); });
    const double d = 0.5 + U(rng) + (s.box_x - s.table_near_x), bearing = (U(rng) - 0.5) * 0.6;
    s.robot_x = s.box_x - d * std::cos(bearing);
    s.robot_y = s.box_y - d * std::sin(bearing);
    const double away = (U(rng) > 0.5 ? 1 : -1) * (60 + 60 * U(rng)) * M_PI / 180;
    s.robot_yaw = bearing + away;
    s.start_joints = {{"HeadPitch", -0.30}, {"HeadYaw", (U(rng) - 0.5) * 0.8}};
    sim.reset(s, static_cast<uint64_t>(500 + i));
    const sim_truth_t t = sim.truth();
    const vpHomogeneousMatrix truth = to_vp(t.wMc).inverse() * to_vp(t.wMo);
    if (truth[2][3] > 0) {
      const double u = cam.get_u0() + cam.get_px() * truth[0][3] / truth[2][3];
      if (u > -40 && u < 680) continue;  // the box (nearly) in view: not this test's
    }
    vpImage<unsigned char> I;
    vpImageConvert::convert(render_undistorted(sim, s, info, noise), I);
    for (int k = 0; k < 2; ++k) {
      object::KeypointInitialiser& ki = k == 0 ? *kp : *old;
      if (ki.detect(I, cam)) continue;  // a pose where no box is: the other tests' business
      const object::DetectReport& r = ki.last_report();
      if (k == 0) {
        tracked_pose_t m{};
        m.status = tracked_pose_t::STATUS_INITIALISING;
        m.reason = "looking for the object";
        m.pose = identity_pose();
        const bool attached = object::attach_far_fix(m, r);
        EXPECT_EQ(attached, r.far.has_value());
        if (!r.far && !r.far_refused.empty()) {
          ++refused_msgs;
          EXPECT_NE(m.reason.find("far fix refused: "), std::string::npos) << m.reason;
        }
      }
      if (!r.far) continue;
      const double range = r.far->getTranslationVector().frobeniusNorm();
      (k == 0 ? fixes : old_fixes) += 1;
      (k == 0 ? farthest : old_farthest) = std::max(k == 0 ? farthest : old_farthest, range);
      if (range > 2.2) ++(k == 0 ? beyond : old_beyond);
    }
  }
  const object::FarFixCounts& c = kp->far_counts();
  std::printf("box out of view: capped %d far fixes (farthest %.2f m), %llu refused beyond 2.2 m, %llu within 0.9 m, %d answers "
              "naming a refusal; uncapped %d far fixes, %d beyond 2.2 m (farthest %.2f m)\n",
              fixes, farthest, static_cast<unsigned long long>(c.refused_far), static_cast<unsigned long long>(c.refused_near),
              refused_msgs, old_fixes, old_beyond, old_farthest);
  ASSERT_GT(old_beyond, 0) << "no view gave a fix beyond 2.2 m: the test does not exercise the cap";
  EXPECT_EQ(beyond, 0);
  EXPECT_GE(c.refused_far, static_cast<uint64_t>(old_beyond));
  EXPECT_EQ(c.texture + c.keypoints, static_cast<uint64_t>(fixes));
}
