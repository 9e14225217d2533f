#include "vsgrasp/sim_scenario/scenario.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace vsgrasp::sim {

std::map<std::string, double> Scenario::rest_pose() {
  return {{"RShoulderPitch", 1.45}, {"RShoulderRoll", -0.12}, {"RElbowYaw", 1.6},  {"RElbowRoll", 0.35},
          {"RWristYaw", 0.0},      {"RHand", 0.98},          {"HeadYaw", 0.0},    {"HeadPitch", -0.05}};
}

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Takes v if set (finite), else a draw (randomise) or the default.
struct Picker {
  bool randomise;
  std::mt19937_64 rng;
  double operator()(double v, double def, double lo, double hi) {
    // Always draw, so that one field being set does not shift the others' draws.
    const double draw = std::uniform_real_distribution<double>(lo, hi)(rng);
    if (std::isfinite(v)) return v;
    return randomise ? draw : def;
  }
};
}  // namespace

Scenario scenario_from_message(const sim_scenario_t& m, int64_t seed) {
  Scenario s;
  Picker pick{m.randomise != 0, std::mt19937_64(static_cast<uint64_t>(seed))};
  // Ranges: the box near the table's edge, within the arm's reach of a robot
  // whose body (0.095 m leg column, torso corners 0.1 m ahead) stops at the
  // edge; any yaw (the hand grasps the 43 mm box at any yaw, see processes/README.md).
  s.box_x = pick(m.box_xy_yaw[0], s.box_x, 0.50, 0.56);
  s.box_y = pick(m.box_xy_yaw[1], s.box_y, -0.16, 0.02);
  s.box_yaw = pick(m.box_xy_yaw[2], s.box_yaw, -0.785, 0.785);
  for (int i = 0; i < 3; ++i)
    if (std::isfinite(m.box_size[i])) s.box_size[i] = m.box_size[i];
  if (std::isfinite(m.box_mass)) s.box_mass = m.box_mass;
  s.robot_x = pick(m.robot_xy_yaw[0], s.robot_x, -0.05, 0.05);
  s.robot_y = pick(m.robot_xy_yaw[1], s.robot_y, -0.08, 0.08);
  s.robot_yaw = pick(m.robot_xy_yaw[2], s.robot_yaw, -0.15, 0.15);
  if (m.num_start_joints != static_cast<int32_t>(m.start_joint_name.size()) ||
      m.start_joint_name.size() != m.start_joint_position.size())
    throw std::invalid_argument("start joints: names and positions disagree");
  for (std::size_t i = 0; i < m.start_joint_name.size(); ++i) {
    if (!std::isfinite(m.start_joint_position[i]))
      throw std::invalid_argument("start joint '" + m.start_joint_name[i] + "' is not finite");
    s.start_joints[m.start_joint_name[i]] = m.start_joint_position[i];
  }
  s.calibration_sigma = pick(m.calibration_sigma, s.calibration_sigma, s.calibration_sigma, s.calibration_sigma);
  s.encoder_noise = pick(m.encoder_noise, s.encoder_noise, s.encoder_noise, s.encoder_noise);
  s.velocity_lag = pick(m.velocity_lag, s.velocity_lag, 0.02, 0.06);
  s.light_intensity = pick(m.light_intensity, s.light_intensity, 0.6, 1.3);
  const double az = pick(kNaN, 0, -M_PI, M_PI), el = pick(kNaN, 1.1, 0.6, 1.4);
  for (int i = 0; i < 3; ++i)
    if (std::isfinite(m.light_direction[i])) s.light_direction[i] = m.light_direction[i];
    else if (m.randomise) s.light_direction[i] = i == 0 ? std::cos(el) * std::cos(az) : i == 1 ? std::cos(el) * std::sin(az) : std::sin(el);
  s.exposure_gain = pick(m.exposure_gain, s.exposure_gain, 0.8, 1.2);
  s.image_noise_sigma = pick(m.image_noise_sigma, s.image_noise_sigma, 0.5, 3.0);
  s.blur_sigma = pick(m.blur_sigma, s.blur_sigma, 0.0, 0.8);
  if (!m.hand_plate.empty()) s.hand_plate = m.hand_plate;

  if (!(s.box_mass > 0) || s.box_mass > 5) throw std::invalid_argument("box mass must be in (0, 5] kg");
  for (double d : s.box_size)
    if (!(d > 0.005 && d < 0.5)) throw std::invalid_argument("box sides must be in (0.005, 0.5) m");
  if (s.hand_plate != "roundel" && s.hand_plate != "qr")
    throw std::invalid_argument("hand plate must be 'roundel' or 'qr', got '" + s.hand_plate + "'");
  if (s.calibration_sigma < 0 || s.encoder_noise < 0 || s.velocity_lag < 0 || s.image_noise_sigma < 0 ||
      s.blur_sigma < 0 || s.light_intensity < 0 || s.exposure_gain <= 0)
    throw std::invalid_argument("noise, lag, lighting and exposure parameters must be non-negative");
  const double half = 0.5 * std::hypot(s.box_size[0], s.box_size[1]);
  if (s.box_x - half < s.table_near_x || s.box_x + half > s.table_near_x + s.table_depth ||
      std::abs(s.box_y) + half > s.table_width / 2)
    throw std::invalid_argument("box is not on the table");
  return s;
}

sim_scenario_t unset_scenario_message(bool randomise) {
  sim_scenario_t m;
  m.randomise = randomise;
  for (int i = 0; i < 3; ++i) {
    m.box_xy_yaw[i] = kNaN;
    m.box_size[i] = kNaN;
    m.robot_xy_yaw[i] = kNaN;
    m.light_direction[i] = kNaN;
  }
  m.box_mass = kNaN;
  m.num_start_joints = 0;
  m.calibration_sigma = m.encoder_noise = m.velocity_lag = kNaN;
  m.light_intensity = m.exposure_gain = m.image_noise_sigma = m.blur_sigma = kNaN;
  m.hand_plate = "";
  return m;
}

sim_scenario_t scenario_to_message(const Scenario& s) {
  sim_scenario_t m = unset_scenario_message(false);
  m.box_xy_yaw[0] = s.box_x;
  m.box_xy_yaw[1] = s.box_y;
  m.box_xy_yaw[2] = s.box_yaw;
  for (int i = 0; i < 3; ++i) {
    m.box_size[i] = s.box_size[i];
    m.light_direction[i] = s.light_direction[i];
  }
  m.box_mass = s.box_mass;
  m.robot_xy_yaw[0] = s.robot_x;
  m.robot_xy_yaw[1] = s.robot_y;
  m.robot_xy_yaw[2] = s.robot_yaw;
  for (const auto& [n, q] : s.start_joints) {
    m.start_joint_name.push_back(n);
    m.start_joint_position.push_back(q);
  }
  m.num_start_joints = static_cast<int32_t>(m.start_joint_name.size());
  m.calibration_sigma = s.calibration_sigma;
  m.encoder_noise = s.encoder_noise;
  m.velocity_lag = s.velocity_lag;
  m.light_intensity = s.light_intensity;
  m.exposure_gain = s.exposure_gain;
  m.image_noise_sigma = s.image_noise_sigma;
  m.blur_sigma = s.blur_sigma;
  m.hand_plate = s.hand_plate;
  return m;
}

}  // namespace vsgrasp::sim
