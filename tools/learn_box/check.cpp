#include "check.hpp"

#include <algorithm>
#include <chrono>
#include <opencv2/imgproc.hpp>
#include <random>
#include <visp3/core/vpImageConvert.h>

#include "vsgrasp/sim_render/look_at.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::learn_box {

KeypointCheck check_keypoints(sim::Simulator& sim, const vpCameraParameters& cam, object::KeypointInitialiser& kp, int views,
                              unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  cv::RNG noise_rng(static_cast<uint64_t>(seed));
  KeypointCheck c;
  double sum_mm = 0, sum_deg = 0, sum_ms = 0;
  for (int v = 0; v < views; ++v) {
    sim::Scenario s;
    s.robot_x = -1.5;  // out of the way
    s.box_yaw = 2 * M_PI * U(rng);
    s.light_intensity = 0.5 + 0.6 * U(rng);
    s.light_direction[0] = 1.2 * U(rng) - 0.6;
    s.light_direction[1] = 1.2 * U(rng) - 0.6;
    sim.reset(s, v);
    const Eigen::Isometry3d wMo = sim.world().box_pose();
    const double d = 0.3 + 1.2 * U(rng), az = 2 * M_PI * U(rng), e = (20 + 40 * U(rng)) * M_PI / 180;
    const Eigen::Vector3d target = wMo.translation() + 0.02 * Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
    const Eigen::Isometry3d wMc =
        sim::look_at(target + d * Eigen::Vector3d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e)), target);
    sim::ImageEffects fx;
    fx.noise_sigma = s.image_noise_sigma;
    cv::Mat gray;
    cv::cvtColor(sim.renderer()->render(sim.world(), wMc, fx, noise_rng), gray, cv::COLOR_BGR2GRAY);
    vpImage<unsigned char> I;
    vpImageConvert::convert(gray, I);
    const vpHomogeneousMatrix truth = to_vp(to_pose(Eigen::Isometry3d(wMc.inverse() * wMo)));
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<vpHomogeneousMatrix> cMo = kp.detect(I, cam);
    sum_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++c.views;
    if (!cMo) continue;
    ++c.found;
    const double mm = 1000 * translation_distance(*cMo, truth), deg = 180 / M_PI * rotation_distance(*cMo, truth);
    if (mm > 10 || deg > 5) {
      ++c.wrong;
      continue;
    }
    sum_mm += mm;
    sum_deg += deg;
    c.max_mm = std::max(c.max_mm, mm);
    c.max_deg = std::max(c.max_deg, deg);
  }
  const int right = c.found - c.wrong;
  if (right > 0) {
    c.mean_mm = sum_mm / right;
    c.mean_deg = sum_deg / right;
  }
  if (c.views > 0) c.mean_detect_ms = sum_ms / c.views;
  return c;
}

nlohmann::json to_json(const KeypointCheck& c) {
  return {{"views", c.views},
          {"found", c.found},
          {"wrong", c.wrong},
          {"translation_error_mm", {{"mean", c.mean_mm}, {"max", c.max_mm}}},
          {"rotation_error_deg", {{"mean", c.mean_deg}, {"max", c.max_deg}}},
          {"detect_ms_mean", c.mean_detect_ms}};
}

}  // namespace vsgrasp::learn_box
