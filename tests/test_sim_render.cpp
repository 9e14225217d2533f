// Rendering geometry against the pinhole model: a 3D point projects within
// 0.5 px of where the published intrinsics (and distortion) put it.
#include <gtest/gtest.h>

#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "sim_fixtures.hpp"
#include "vsgrasp/sim_app/scene_renderer.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/sim_physics/sim_world.hpp"
#include "vsgrasp/sim_render/camera_effects.hpp"
#include "vsgrasp/sim_render/gl_renderer.hpp"

using namespace vsgrasp;
using namespace vsgrasp::sim;

namespace {

// Intensity-weighted centroid of the bright pixels.
cv::Point2d centroid(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(g, false);
  return {m.m10 / m.m00, m.m01 / m.m00};
}

// A small white square facing the camera at optical-frame point p, on black.
cv::Mat render_dot(GlRenderer& gl, int quad, const PinholeCamera& cam, const Eigen::Vector3d& p, double side) {
  gl.set_background(Eigen::Vector3f(0, 0, 0));
  gl.set_camera(cam, Eigen::Isometry3d::Identity());
  gl.set_light(Eigen::Vector3d(0, 0, -1), 1.0);
  DrawItem d;
  d.mesh = quad;
  d.world_M_mesh.translation() = p;
  d.scale = Eigen::Vector3d(side, side, 1);
  d.material.color = Eigen::Vector4f(1, 1, 1, 1);
  d.material.ambient = 1.0f;
  d.material.specular = 0.0f;
  return gl.render({d});
}

}  // namespace

TEST(SimRender, PinholeProjectionWithinHalfAPixel) {
  const CameraSpec spec = pepper_camera(false);
  const PinholeCamera& cam = spec.pinhole;
  GlRenderer gl(cam.width, cam.height, 16);  // multisampled: coverage-weighted edges
  const int quad = gl.add_mesh(make_quad_mesh());
  double worst = 0;
  for (const auto& uv : std::vector<cv::Point2d>{{320, 240}, {40, 30}, {600, 40}, {50, 450}, {610, 455}, {123.3, 377.7}}) {
    const double z = 0.6;
    const Eigen::Vector3d p((uv.x - cam.cx) / cam.fx * z, (uv.y - cam.cy) / cam.fy * z, z);
    const cv::Point2d c = centroid(render_dot(gl, quad, cam, p, 0.006));
    const double err = cv::norm(c - uv);
    worst = std::max(worst, err);
    EXPECT_LT(err, 0.5) << "at " << uv << " rendered at " << c;
  }
  std::printf("pinhole projection: worst error %.3f px\n", worst);
}

TEST(SimRender, DistortedProjectionMatchesPlumbBob) {
  const CameraSpec spec = pepper_camera(true);
  LensDistortion lens(spec.pinhole, spec.distortion);
  ASSERT_TRUE(lens.enabled());
  const PinholeCamera& rc = lens.render_camera();
  GlRenderer gl(rc.width, rc.height, 16);
  const int quad = gl.add_mesh(make_quad_mesh());
  const cv::Mat K = (cv::Mat_<double>(3, 3) << spec.pinhole.fx, 0, spec.pinhole.cx, 0, spec.pinhole.fy, spec.pinhole.cy, 0, 0, 1);
  double worst = 0;
  for (const auto& xy : std::vector<cv::Point2d>{{0.0, 0.0}, {-0.45, -0.33}, {0.42, 0.35}, {0.4, -0.3}, {-0.2, 0.25}}) {
    const double z = 0.5;
    const Eigen::Vector3d p(xy.x * z, xy.y * z, z);
    std::vector<cv::Point2d> img;
    cv::projectPoints(std::vector<cv::Point3d>{{p.x(), p.y(), p.z()}}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K,
                      cv::Mat(spec.distortion), img);
    const cv::Mat out = lens.apply(render_dot(gl, quad, rc, p, 0.004));
    const double err = cv::norm(centroid(out) - img[0]);
    worst = std::max(worst, err);
    EXPECT_LT(err, 0.5) << "at " << xy << ": expected " << img[0] << " got " << centroid(out);
  }
  std::printf("distorted projection: worst error %.3f px\n", worst);
}

TEST(SimRender, CameraSeesTheBoxWhereTheTruthPutsIt) {
  // The box's silhouette in the simulator's own image is centred where the
  // pinhole model puts the box centre (a small box far away: centroid ~ centre).
  Scenario s;
  s.image_noise_sigma = 0;
  s.robot_x = -1.0;  // the robot out of the free camera's view (the box is 0.08 m from the table's edge)
  SimWorld world(test::pepper_model());
  world.reset(s);
  const CameraSpec spec = pepper_camera(false);
  SceneRenderer r(test::pepper_model(), test::source_path("models/box_texture.png"),
                  load_hand_plate_layout(test::source_path("models/hand_plate.yaml")), spec, 1);
  // Look straight at the box from 0.5 m, camera z along world x.
  Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
  wMc.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // x right = -y world, y down = -z world, z = +x world
  const Eigen::Vector3d box = world.box_pose().translation();
  wMc.translation() = box - Eigen::Vector3d(0.5, 0, 0);
  const cv::Mat with_box = r.render_pinhole(world, wMc);
  // The same view without the box: move the camera so the box is behind it.
  Scenario moved = s;
  moved.box_y = 0.4;
  world.reset(moved);
  const cv::Mat without = r.render_pinhole(world, wMc);
  cv::Mat diff;
  cv::absdiff(with_box, without, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  cv::Mat mask = diff > 8;
  const cv::Moments m = cv::moments(mask, true);
  ASSERT_GT(m.m00, 100);
  const cv::Point2d c(m.m10 / m.m00, m.m01 / m.m00);
  EXPECT_NEAR(c.x, spec.pinhole.cx, 0.5);
  EXPECT_NEAR(c.y, spec.pinhole.cy, 0.5);
  // Its width: 0.043 m at 0.5 - 0.0215 m (front face).
  cv::Rect bb = cv::boundingRect(mask);
  EXPECT_NEAR(bb.width, spec.pinhole.fx * 0.043 / (0.5 - 0.0215), 2.0);
}

TEST(SimRender, MissingTextureIsAClearError) {
  try {
    SceneRenderer r(test::pepper_model(), "/nonexistent/box_texture.png",
                    load_hand_plate_layout(test::source_path("models/hand_plate.yaml")), pepper_camera(false), 1);
    FAIL() << "no error";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/box_texture.png"), std::string::npos);
  }
}

TEST(SimRender, GrayRenderIsTheLumaOfTheColourRender) {
  // What a GRAY camera publishes is rendered gray (the luma at read-back, the
  // lens on one channel): the same image as the BGR render converted, to the
  // rounding of the lens's interpolation.
  Scenario s;
  SimWorld world(test::pepper_model());
  world.reset(s);
  SceneRenderer r(test::pepper_model(), test::source_path("models/box_texture.png"),
                  load_hand_plate_layout(test::source_path("models/hand_plate.yaml")), pepper_camera(true), 1);
  ImageEffects clean;
  cv::RNG rng(3);
  cv::Mat luma;
  cv::cvtColor(r.render(world, clean, rng), luma, cv::COLOR_BGR2GRAY);
  const cv::Mat gray = r.render_gray(world, clean, rng);
  ASSERT_EQ(gray.type(), CV_8UC1);
  ASSERT_EQ(gray.size(), luma.size());
  cv::Mat diff;
  cv::absdiff(gray, luma, diff);
  double max_diff = 0;
  cv::minMaxLoc(diff, nullptr, &max_diff);
  EXPECT_LE(max_diff, 1.0);
  EXPECT_LT(cv::mean(diff)[0], 0.2);
  // Sensor noise: sigma on each of B, G, R was kGrayNoiseFactor * sigma on
  // the converted image; the gray render gets the same.
  ImageEffects noisy;
  noisy.noise_sigma = 2.0;
  auto noise_sigma = [](const cv::Mat& a, const cv::Mat& b) {
    cv::Mat d;
    cv::subtract(a, b, d, cv::noArray(), CV_32F);
    cv::Scalar mean, sd;
    cv::meanStdDev(d, mean, sd);
    return sd[0];
  };
  cv::Mat luma_noisy;
  cv::cvtColor(r.render(world, noisy, rng), luma_noisy, cv::COLOR_BGR2GRAY);
  const double from_bgr = noise_sigma(luma_noisy, luma), from_gray = noise_sigma(r.render_gray(world, noisy, rng), gray);
  std::printf("noise on the luma: %.3f converted from BGR, %.3f rendered gray\n", from_bgr, from_gray);
  EXPECT_NEAR(from_gray, from_bgr, 0.1 * from_bgr);
  EXPECT_NEAR(from_bgr, kGrayNoiseFactor * 2.0, 0.15);
}

TEST(SimRender, ShadowMapIsDrawnAgainOnlyWhenTheLightOrACasterMoved) {
  GlRenderer gl(160, 120, 1);
  const int box = gl.add_mesh(make_box_mesh()), quad = gl.add_mesh(make_quad_mesh());
  PinholeCamera cam;
  cam.width = 160;
  cam.height = 120;
  cam.fx = cam.fy = 150;
  cam.cx = 79.5;
  cam.cy = 59.5;
  // Looking down at a floor from 1 m, a 0.2 m cube on it casting a shadow.
  Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
  wMc.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  wMc.translation() = Eigen::Vector3d(0, 0, 1);
  gl.set_camera(cam, wMc);
  gl.set_shadows(true, Eigen::Vector3d::Zero(), 1.0);
  DrawItem floor;
  floor.mesh = quad;
  floor.scale = Eigen::Vector3d(2, 2, 1);
  floor.casts_shadow = false;
  DrawItem cube;
  cube.mesh = box;
  cube.scale = Eigen::Vector3d(0.2, 0.2, 0.2);
  cube.world_M_mesh.translation() = Eigen::Vector3d(0, 0, 0.1);
  const Eigen::Vector3d light(0.5, 0.2, 1.0);
  gl.set_light(light, 1.0);
  const cv::Mat a = gl.render({cube, floor});
  EXPECT_EQ(gl.shadow_passes(), 1u);
  const cv::Mat again = gl.render({cube, floor});
  EXPECT_EQ(gl.shadow_passes(), 1u);
  EXPECT_EQ(gl.shadow_passes_reused(), 1u);
  EXPECT_EQ(cv::norm(a, again, cv::NORM_INF), 0.0);
  // The light turned: a new map, and the shadow somewhere else.
  gl.set_light(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) * light, 1.0);
  const cv::Mat turned = gl.render({cube, floor});
  EXPECT_EQ(gl.shadow_passes(), 2u);
  EXPECT_GT(cv::norm(a, turned, cv::NORM_L1), 1000.0);
  // A caster moved under the same light: a new map again.
  cube.world_M_mesh.translation().x() += 0.1;
  gl.render({cube, floor});
  EXPECT_EQ(gl.shadow_passes(), 3u);
  // Without shadows the map is not used at all.
  gl.set_shadows(false);
  gl.render({cube, floor});
  EXPECT_EQ(gl.shadow_passes(), 3u);
  EXPECT_EQ(gl.shadow_passes_reused(), 1u);
}
