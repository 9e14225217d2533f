#include "vsgrasp/sim_scenario/scenario.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "vsgrasp/sim_scenario/push_limits.hpp"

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
  double operator()(double v, double def, const double (&range)[2]) { return (*this)(v, def, range[0], range[1]); }
};

// The ranges randomise draws from, and the profile's nominal values (the
// defaults of a scenario that is not randomised). sim/README.md gives the
// source or reasoning of each paper value.
struct Profile {
  Scenario nominal;
  double box_x[2], box_y[2], box_yaw[2];
  double robot_x[2], robot_y[2], robot_yaw[2];
  double velocity_lag[2], light_intensity[2], light_elevation[2];
  double exposure_gain[2], image_noise_sigma[2], blur_sigma[2];
  double camera_fps[2], image_latency[2], backlash[2], gravity_sag[2], light_drift[2];
  double distractor_probability = 0;  // of a distractor being drawn
};

Profile lab_profile() {
  // The box near the table's edge, within the arm's reach of a robot whose
  // body (0.095 m leg column, torso corners 0.1 m ahead) stops at the edge;
  // any yaw (the hand grasps the 43 mm box at any yaw, see processes/README.md).
  Profile p{};
  p.nominal = Scenario();
  const Scenario& d = p.nominal;
  auto set = [](double (&r)[2], double lo, double hi) { r[0] = lo, r[1] = hi; };
  set(p.box_x, 0.50, 0.56);
  set(p.box_y, -0.16, 0.02);
  set(p.box_yaw, -0.785, 0.785);
  set(p.robot_x, -0.05, 0.05);
  set(p.robot_y, -0.08, 0.08);
  set(p.robot_yaw, -0.15, 0.15);
  set(p.velocity_lag, 0.02, 0.06);
  set(p.light_intensity, 0.6, 1.3);
  set(p.light_elevation, 0.6, 1.4);
  set(p.exposure_gain, 0.8, 1.2);
  set(p.image_noise_sigma, 0.5, 3.0);
  set(p.blur_sigma, 0.0, 0.8);
  set(p.camera_fps, d.camera_fps, d.camera_fps);
  set(p.image_latency, d.image_latency, d.image_latency);
  set(p.backlash, d.backlash, d.backlash);
  set(p.gravity_sag, d.gravity_sag, d.gravity_sag);
  set(p.light_drift, d.light_drift, d.light_drift);
  return p;
}

Profile paper_profile() {
  Profile p = lab_profile();
  Scenario& d = p.nominal;
  d.profile = "paper";
  auto set = [](double (&r)[2], double lo, double hi) { r[0] = lo, r[1] = hi; };
  // Pepper's arm: the calibration, the gears' play and the weak shoulder.
  d.calibration_sigma = kPaperCalibrationSigma;
  d.backlash = kPaperBacklash;
  d.gravity_sag = kPaperGravitySag;
  set(p.backlash, 0.5 * kPaperBacklash, 1.5 * kPaperBacklash);
  set(p.gravity_sag, 0.5 * kPaperGravitySag, 1.5 * kPaperGravitySag);
  // Images over Wi-Fi to an external computer.
  d.camera_fps = 10.0;
  d.image_latency = 0.16;
  set(p.camera_fps, 10.0, 10.0);
  set(p.image_latency, 0.12, 0.20);
  // The robot 0.5-1.5 m from the table's near edge (its base's origin),
  // turned up to 30 deg; the box anywhere along the near edge, at any yaw.
  set(p.robot_x, d.table_near_x - 1.5, d.table_near_x - 0.5);
  set(p.robot_y, -0.25, 0.25);
  set(p.robot_yaw, -0.5236, 0.5236);
  set(p.box_x, 0.49, 0.56);
  set(p.box_y, -0.40, 0.40);
  set(p.box_yaw, -M_PI, M_PI);
  // A room's light: dim to bright, lower (longer shadows), drifting.
  d.shadows = true;
  d.light_drift = 0.05;
  set(p.light_intensity, 0.35, 1.5);
  set(p.light_elevation, 0.5, 1.2);
  set(p.light_drift, -0.10, 0.10);
  p.distractor_probability = 1.0;
  return p;
}

Profile profile_named(const std::string& name) {
  if (name == "lab") return lab_profile();
  if (name == "paper") return paper_profile();
  std::string known;
  for (const auto& n : scenario_profiles()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown scenario profile '" + name + "' (known: " + known + ")");
}

bool on_table(const Scenario& s, double x, double y, double r) {
  return x - r >= s.table_near_x && x + r <= s.table_near_x + s.table_depth && std::abs(y) + r <= s.table_width / 2;
}
// Off (0) for NaN unless randomise is set and the disturbance is asked for.
double disturbance(double v, bool draw, double drawn) {
  if (std::isfinite(v)) return v;
  return draw ? drawn : 0.0;
}

// The disturbances: set fields are taken, NaN ones drawn (their DISTURB_* bit
// and randomise) or off. A stream of their own (the seed's), all drawn every
// time: the worlds of a seed stay those of before, whatever is disturbed.
void draw_disturbances(const sim_scenario_t& m, int64_t seed, Scenario* s) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(static_cast<uint64_t>(seed) >> 32), 17u};
  std::mt19937_64 rng(seq);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const bool push = m.randomise && (m.disturb & sim_scenario_t::DISTURB_PUSH);
  const bool light = m.randomise && (m.disturb & sim_scenario_t::DISTURB_LIGHT);
  const bool occl = m.randomise && (m.disturb & sim_scenario_t::DISTURB_OCCLUDER);
  const bool stage2 = u(0, 1) >= 0.5;
  const double t_push = u(kPushStage1Window[0], kPushStage1Window[1]);
  const double d_hand = u(kPushHandDistanceRange[0], kPushHandDistanceRange[1]);
  const double len = u(kPushDistanceRange[0], kPushDistanceRange[1]), dir = u(-M_PI, M_PI);
  const double t_light = u(kDisturbWindow[0], kDisturbWindow[1]);
  const double occl_kind = u(0, 1), t_occl = u(kDisturbWindow[0], kDisturbWindow[1]);
  const double v_occl = u(kOccluderSpeedRange[0], kOccluderSpeedRange[1]), occl_side = u(0, 1);

  const bool push_set = std::isfinite(m.push_time) || std::isfinite(m.push_hand_distance);
  s->push_time = disturbance(m.push_time, push && !push_set && !stage2, t_push);
  s->push_hand_distance = disturbance(m.push_hand_distance, push && !push_set && stage2, d_hand);
  double dx = len * std::cos(dir), dy = len * std::sin(dir);
  // A drawn push keeps the box on the table: away from the near edge.
  if (s->box_x + dx - 0.5 * std::hypot(s->box_size[0], s->box_size[1]) < s->table_near_x + 0.01) dx = std::abs(dx);
  s->push_xy[0] = disturbance(m.push_xy[0], push, dx);
  s->push_xy[1] = disturbance(m.push_xy[1], push, dy);
  if (std::isfinite(m.push_speed)) s->push_speed = m.push_speed;
  s->light_drop_time = disturbance(m.light_drop_time, light, t_light);
  if (std::isfinite(m.light_drop_factor)) s->light_drop_factor = m.light_drop_factor;
  if (std::isfinite(m.light_drop_duration)) s->light_drop_duration = m.light_drop_duration;
  if (m.occluder != sim_scenario_t::OCCLUDER_UNSET) s->occluder = m.occluder;
  else if (occl) s->occluder = occl_kind < 0.5 ? sim_scenario_t::OCCLUDER_PANEL : sim_scenario_t::OCCLUDER_CYLINDER;
  s->occluder_time = disturbance(m.occluder_time, occl, t_occl);
  // From either side: the sign of the speed.
  s->occluder_speed = std::isfinite(m.occluder_speed) ? m.occluder_speed : (occl_side < 0.5 ? -v_occl : v_occl);

  if (s->push_time < 0 || s->push_hand_distance < 0 || s->light_drop_time < 0 || s->occluder_time < 0)
    throw std::invalid_argument("disturbance times and the push's hand distance must be >= 0 (0 = off)");
  if (s->push_scheduled()) {
    const std::string why = push_refusal(s->push_xy[0], s->push_xy[1], s->push_speed);
    if (!why.empty()) throw std::invalid_argument("scheduled " + why);
  }
  if (!(s->light_drop_factor >= 0 && s->light_drop_factor <= 1) || !(s->light_drop_duration > 0 && s->light_drop_duration <= 10))
    throw std::invalid_argument("light drop factor must be in [0, 1] and its duration in (0, 10] s");
  if (s->occluder < sim_scenario_t::OCCLUDER_NONE || s->occluder > sim_scenario_t::OCCLUDER_CYLINDER)
    throw std::invalid_argument("occluder must be OCCLUDER_NONE, _PANEL or _CYLINDER");
  if (!(std::abs(s->occluder_speed) > 0.01 && std::abs(s->occluder_speed) <= 3))
    throw std::invalid_argument("occluder speed must be within 0.01..3 m/s (either sign)");
}
}  // namespace

const std::vector<std::string>& scenario_profiles() {
  static const std::vector<std::string> names = {"lab", "paper"};
  return names;
}

double profile_stale_bound(const std::string& profile) {
  // paper: the latest image (0.2 s) + one frame at 10 fps (the servo pairs
  // the hand and object poses of one image, the previous one at worst)
  // + 50 ms for the trackers and the servo.
  return profile_named(profile).nominal.profile == "paper" ? 0.35 : 0.2;
}

double distractor_radius(const Scenario& s) {
  if (s.distractor == sim_scenario_t::DISTRACTOR_CYLINDER) return s.distractor_size[0] / 2;
  return 0.5 * std::hypot(s.distractor_size[0], s.distractor_size[1]);
}

bool distractor_clear_of_box(const Scenario& s, double clearance) {
  if (s.distractor == sim_scenario_t::DISTRACTOR_NONE) return true;
  const double box_r = 0.5 * std::hypot(s.box_size[0], s.box_size[1]);
  return std::hypot(s.distractor_x - s.box_x, s.distractor_y - s.box_y) >= box_r + distractor_radius(s) + clearance;
}

Scenario scenario_from_message(const sim_scenario_t& m, int64_t seed, const std::string& default_profile) {
  const Profile prof = profile_named(m.profile.empty() ? default_profile : m.profile);
  Scenario s = prof.nominal;
  Picker pick{m.randomise != 0, std::mt19937_64(static_cast<uint64_t>(seed))};
  // The lab's draws come first and in this order (the same seed gives the
  // lab the same world as before the profiles); what the profiles added
  // is drawn after them.
  s.box_x = pick(m.box_xy_yaw[0], s.box_x, prof.box_x);
  s.box_y = pick(m.box_xy_yaw[1], s.box_y, prof.box_y);
  s.box_yaw = pick(m.box_xy_yaw[2], s.box_yaw, prof.box_yaw);
  for (int i = 0; i < 3; ++i)
    if (std::isfinite(m.box_size[i])) s.box_size[i] = m.box_size[i];
  if (std::isfinite(m.box_mass)) s.box_mass = m.box_mass;
  s.robot_x = pick(m.robot_xy_yaw[0], s.robot_x, prof.robot_x);
  s.robot_y = pick(m.robot_xy_yaw[1], s.robot_y, prof.robot_y);
  s.robot_yaw = pick(m.robot_xy_yaw[2], s.robot_yaw, prof.robot_yaw);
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
  s.velocity_lag = pick(m.velocity_lag, s.velocity_lag, prof.velocity_lag);
  s.light_intensity = pick(m.light_intensity, s.light_intensity, prof.light_intensity);
  const double az = pick(kNaN, 0, -M_PI, M_PI), el = pick(kNaN, 1.1, prof.light_elevation);
  for (int i = 0; i < 3; ++i)
    if (std::isfinite(m.light_direction[i])) s.light_direction[i] = m.light_direction[i];
    else if (m.randomise) s.light_direction[i] = i == 0 ? std::cos(el) * std::cos(az) : i == 1 ? std::cos(el) * std::sin(az) : std::sin(el);
  s.exposure_gain = pick(m.exposure_gain, s.exposure_gain, prof.exposure_gain);
  s.image_noise_sigma = pick(m.image_noise_sigma, s.image_noise_sigma, prof.image_noise_sigma);
  s.blur_sigma = pick(m.blur_sigma, s.blur_sigma, prof.blur_sigma);
  if (!m.hand_plate.empty()) s.hand_plate = m.hand_plate;

  // Added with the profiles.
  s.camera_fps = pick(m.camera_fps, s.camera_fps, prof.camera_fps);
  s.image_latency = pick(m.image_latency, s.image_latency, prof.image_latency);
  s.backlash = pick(m.backlash, s.backlash, prof.backlash);
  s.gravity_sag = pick(m.gravity_sag, s.gravity_sag, prof.gravity_sag);
  s.light_drift = pick(m.light_drift, s.light_drift, prof.light_drift);
  if (m.shadows >= 0) s.shadows = m.shadows != 0;
  const double kind_draw = pick(kNaN, 1.0, 0.0, 1.0);
  if (m.distractor != sim_scenario_t::DISTRACTOR_UNSET) s.distractor = m.distractor;
  else if (m.randomise)
    s.distractor = kind_draw >= prof.distractor_probability ? sim_scenario_t::DISTRACTOR_NONE
                   : kind_draw < 0.5 * prof.distractor_probability ? sim_scenario_t::DISTRACTOR_BOX
                                                                   : sim_scenario_t::DISTRACTOR_CYLINDER;
  if (s.distractor < sim_scenario_t::DISTRACTOR_NONE || s.distractor > sim_scenario_t::DISTRACTOR_CYLINDER)
    throw std::invalid_argument("distractor must be DISTRACTOR_NONE, _BOX or _CYLINDER");
  // Its size differs from the box's: wider (5-9 cm) and 6-20 cm high.
  const bool cylinder = s.distractor == sim_scenario_t::DISTRACTOR_CYLINDER;
  s.distractor_size[0] = pick(m.distractor_size[0], s.distractor_size[0], 0.05, 0.09);
  s.distractor_size[1] = pick(m.distractor_size[1], s.distractor_size[1], 0.05, 0.09);
  s.distractor_size[2] = pick(m.distractor_size[2], s.distractor_size[2], 0.06, 0.20);
  if (cylinder) s.distractor_size[1] = s.distractor_size[0];
  s.distractor_yaw = pick(m.distractor_xy_yaw[2], s.distractor_yaw, -M_PI, M_PI);
  // Anywhere across the table behind the strip along the near edge where
  // the robot's torso and arm reach over it (its near face 12 cm or more
  // from the edge, its centre within 45 cm), clear of the box: up to 200
  // candidates, the first clear one is taken.
  const bool place_x = !std::isfinite(m.distractor_xy_yaw[0]), place_y = !std::isfinite(m.distractor_xy_yaw[1]);
  if (std::isfinite(m.distractor_xy_yaw[0])) s.distractor_x = m.distractor_xy_yaw[0];
  if (std::isfinite(m.distractor_xy_yaw[1])) s.distractor_y = m.distractor_xy_yaw[1];
  if (m.randomise && s.distractor != sim_scenario_t::DISTRACTOR_NONE && (place_x || place_y)) {
    const double r = distractor_radius(s);
    for (int attempt = 0; attempt < 200; ++attempt) {
      const double x = pick(kNaN, 0, s.table_near_x + r + 0.12, s.table_near_x + 0.45);
      const double y = pick(kNaN, 0, -s.table_width / 2 + r + 0.01, s.table_width / 2 - r - 0.01);
      if (place_x) s.distractor_x = x;
      if (place_y) s.distractor_y = y;
      if (distractor_clear_of_box(s, kDistractorClearance)) break;
    }
  }

  draw_disturbances(m, seed, &s);

  if (!(s.box_mass > 0) || s.box_mass > 5) throw std::invalid_argument("box mass must be in (0, 5] kg");
  for (double d : s.box_size)
    if (!(d > 0.005 && d < 0.5)) throw std::invalid_argument("box sides must be in (0.005, 0.5) m");
  if (s.hand_plate != "roundel" && s.hand_plate != "qr" && s.hand_plate != "none")
    throw std::invalid_argument("hand plate must be 'roundel', 'qr' or 'none', got '" + s.hand_plate + "'");
  if (s.calibration_sigma < 0 || s.encoder_noise < 0 || s.velocity_lag < 0 || s.image_noise_sigma < 0 ||
      s.blur_sigma < 0 || s.light_intensity < 0 || s.exposure_gain <= 0)
    throw std::invalid_argument("noise, lag, lighting and exposure parameters must be non-negative");
  if (!(s.camera_fps > 0 && s.camera_fps <= 120)) throw std::invalid_argument("camera fps must be in (0, 120]");
  if (!(s.image_latency >= 0 && s.image_latency <= 1.0)) throw std::invalid_argument("image latency must be in [0, 1] s");
  if (!(s.backlash >= 0 && s.backlash <= 0.2) || !(s.gravity_sag >= 0 && s.gravity_sag <= 0.2))
    throw std::invalid_argument("backlash must be in [0, 0.2] rad and gravity sag in [0, 0.2] rad/(N m)");
  if (!(std::abs(s.light_drift) <= 2.0)) throw std::invalid_argument("light drift must be within +-2 rad/s");
  const double half = 0.5 * std::hypot(s.box_size[0], s.box_size[1]);
  if (!on_table(s, s.box_x, s.box_y, half)) throw std::invalid_argument("box is not on the table");
  if (s.distractor != sim_scenario_t::DISTRACTOR_NONE) {
    for (double d : s.distractor_size)
      if (!(d > 0.005 && d < 0.5)) throw std::invalid_argument("distractor sides must be in (0.005, 0.5) m");
    if (!on_table(s, s.distractor_x, s.distractor_y, distractor_radius(s)))
      throw std::invalid_argument("distractor is not on the table");
    if (!distractor_clear_of_box(s, 0.0)) throw std::invalid_argument("distractor overlaps the box");
  }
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
  m.profile = "";
  m.camera_fps = m.image_latency = m.backlash = m.gravity_sag = m.light_drift = kNaN;
  m.shadows = -1;
  m.distractor = sim_scenario_t::DISTRACTOR_UNSET;
  for (int i = 0; i < 3; ++i) m.distractor_xy_yaw[i] = m.distractor_size[i] = kNaN;
  m.disturb = 0;
  m.push_time = m.push_hand_distance = m.push_speed = kNaN;
  m.push_xy[0] = m.push_xy[1] = kNaN;
  m.light_drop_time = m.light_drop_factor = m.light_drop_duration = kNaN;
  m.occluder = sim_scenario_t::OCCLUDER_UNSET;
  m.occluder_time = m.occluder_speed = kNaN;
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
  m.profile = s.profile;
  m.camera_fps = s.camera_fps;
  m.image_latency = s.image_latency;
  m.backlash = s.backlash;
  m.gravity_sag = s.gravity_sag;
  m.light_drift = s.light_drift;
  m.shadows = s.shadows ? 1 : 0;
  m.distractor = static_cast<int8_t>(s.distractor);
  m.distractor_xy_yaw[0] = s.distractor_x;
  m.distractor_xy_yaw[1] = s.distractor_y;
  m.distractor_xy_yaw[2] = s.distractor_yaw;
  for (int i = 0; i < 3; ++i) m.distractor_size[i] = s.distractor_size[i];
  m.push_time = s.push_time;
  m.push_hand_distance = s.push_hand_distance;
  m.push_xy[0] = s.push_xy[0];
  m.push_xy[1] = s.push_xy[1];
  m.push_speed = s.push_speed;
  m.light_drop_time = s.light_drop_time;
  m.light_drop_factor = s.light_drop_factor;
  m.light_drop_duration = s.light_drop_duration;
  m.occluder = static_cast<int8_t>(s.occluder);
  m.occluder_time = s.occluder_time;
  m.occluder_speed = s.occluder_speed;
  return m;
}

}  // namespace vsgrasp::sim
