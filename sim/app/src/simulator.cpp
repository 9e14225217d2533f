#include "vsgrasp/sim_app/simulator.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>

#include "vsgrasp/files/hand_plate_layout.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::sim {

namespace {
const std::vector<std::string> kArm = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"};
const std::vector<std::string> kHead = {"HeadYaw", "HeadPitch"};

void profile_named_or_throw(const std::string& name) {
  const auto& known = scenario_profiles();
  if (std::find(known.begin(), known.end(), name) == known.end())
    throw std::invalid_argument("unknown scenario profile '" + name + "'");
}
constexpr double kArmAcceleration = 12.0;   // rad/s^2
constexpr double kHeadAcceleration = 15.0;  // rad/s^2
}  // namespace

CameraSpec pepper_camera(bool distortion) {
  CameraSpec c;
  c.pinhole.width = 640;
  c.pinhole.height = 480;
  c.pinhole.fx = 617.42;
  c.pinhole.fy = 615.75;
  c.pinhole.cx = 323.59;
  c.pinhole.cy = 248.27;
  c.pinhole.near_clip = 0.02;
  c.pinhole.far_clip = 12.0;
  if (distortion) c.distortion = {0.102, -0.274, -0.0007, 0.0012, 0.0};
  return c;
}

SimulatorOptions options_for_models(const std::string& dir, bool distortion) {
  SimulatorOptions o;
  o.urdf = dir + "/pepper.urdf";
  o.box_texture = dir + "/box_texture.png";
  o.plate_layout = dir + "/hand_plate.yaml";
  o.camera_spec = pepper_camera(distortion);
  return o;
}

camera_info_t camera_info_of(const CameraSpec& s) {
  return make_camera_info(s.pinhole.width, s.pinhole.height, s.pinhole.fx, s.pinhole.fy, s.pinhole.cx, s.pinhole.cy,
                          s.distortion, s.link);
}

Simulator::Simulator(const SimulatorOptions& options, SimOutputs outputs)
    : options_(options), out_(std::move(outputs)), image_rng_(1) {
  if (!std::isnan(options_.fps) && !(options_.fps > 0 && options_.fps <= 120))
    throw std::invalid_argument("fps must be in (0, 120]");
  if (!std::isnan(options_.latency) && !(options_.latency >= 0 && options_.latency <= 1.0))
    throw std::invalid_argument("latency must be in [0, 1] s");
  profile_named_or_throw(options_.default_profile);
  if (!(options_.state_rate > 0)) throw std::invalid_argument("state rate must be positive");
  model_ = RobotModel::load(options_.urdf);
  for (const auto& j : kArm) model_->joint(j);
  for (const auto& j : kHead) model_->joint(j);
  world_ = std::make_unique<SimWorld>(model_, options_.world);
  if (options_.camera) {
    const HandPlateLayout plate = load_hand_plate_layout(options_.plate_layout);
    renderer_ = std::make_unique<SceneRenderer>(model_, options_.box_texture, plate, options_.camera_spec,
                                                options_.render_samples);
  }
  arm_ = std::make_unique<JointVelocityGate>(*model_, kArm, kArmAcceleration, options_.watchdog);
  head_ = std::make_unique<JointVelocityGate>(*model_, kHead, kHeadAcceleration, options_.watchdog);
  base_ = BaseGate(0.55, 2.0, 0.5, 1.5, options_.watchdog);
  if (!(options_.stale_bound > 0)) throw std::invalid_argument("stale bound must be positive");
  arm_->set_stale_bound(options_.stale_bound);
  head_->set_stale_bound(options_.stale_bound);
  base_.set_stale_bound(options_.stale_bound);
  reported_ = kArm;
  reported_.push_back("RHand");
  reported_.insert(reported_.end(), kHead.begin(), kHead.end());
  info_ = camera_info_of(options_.camera_spec);
  steps_per_state_ = std::max(1L, std::lround(1.0 / (options_.state_rate * options_.world.dt)));
  episode_start_utime_ = options_.start_utime;
  reset(Scenario(), 0);
}

Simulator::~Simulator() = default;

int64_t Simulator::utime() const { return episode_start_utime_ + std::llround(world_->time() * 1e6); }

void Simulator::reset(const Scenario& scenario, int64_t seed) {
  // Time keeps going forward across resets, so no process sees it jump back.
  if (episode_ > 0 || world_->time() > 0) episode_start_utime_ = utime() + 1000000;
  world_->reset(scenario);
  seed_ = seed;
  ++episode_;
  frame_ = 0;
  step_index_ = 0;
  next_capture_ = 0;
  pending_.clear();
  ahead_.valid = false;
  fps_ = std::isnan(options_.fps) ? scenario.camera_fps : options_.fps;
  latency_ = std::isnan(options_.latency) ? scenario.image_latency : options_.latency;
  arm_->reset();
  head_->reset();
  base_.reset();
  hand_.reset(world_->hand_target());
  answer_.reset();
  monitor_.reset();
  sensor_.reset(reported_, scenario.calibration_sigma, scenario.encoder_noise, static_cast<uint64_t>(seed));
  image_rng_ = cv::RNG(static_cast<uint64_t>(seed) * 7919 + 17);
  if (renderer_) renderer_->set_plate_kind(scenario.hand_plate);
  scheduled_push_done_ = false;
  last_push_time_ = std::numeric_limits<double>::quiet_NaN();
  last_push_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  message_ = "reset, seed " + std::to_string(seed);
}

template <class Gate, class Msg>
bool Simulator::accept(Gate& gate, const Msg& cmd, const char* channel) {
  std::string why;
  if (gate.accept(cmd, utime(), &why)) return true;
  message_ = std::string(channel) + " rejected: " + why;
  return false;
}

// An answer to a frame already published (never one from the future, which
// would answer every frame to come).
void Simulator::heard(LockstepAnswer::Stream stream, int64_t source_utime) {
  if (source_utime > 0 && source_utime <= utime()) answer_.heard(stream, source_utime);
}

bool Simulator::on_arm_command(const joint_command_t& cmd) {
  heard(LockstepAnswer::kArm, cmd.source_utime);
  return accept(*arm_, cmd, "ARM_COMMAND");
}
bool Simulator::on_head_command(const joint_command_t& cmd) {
  heard(LockstepAnswer::kHead, cmd.source_utime);
  return accept(*head_, cmd, "HEAD_COMMAND");
}
bool Simulator::on_base_command(const base_command_t& cmd) {
  heard(LockstepAnswer::kBase, cmd.source_utime);
  return accept(base_, cmd, "BASE_COMMAND");
}
bool Simulator::on_hand_command(const hand_command_t& cmd) {
  heard(LockstepAnswer::kHand, cmd.source_utime);
  return accept(hand_, cmd, "HAND_COMMAND");
}

bool Simulator::on_control(const sim_control_t& msg, std::string* why) {
  switch (msg.command) {
    case sim_control_t::COMMAND_RESET: {
      try {
        reset(scenario_from_message(msg.scenario, msg.seed, options_.default_profile), msg.seed);
      } catch (const std::exception& e) {
        ++rejected_controls_;
        message_ = std::string("reset rejected: ") + e.what();
        if (why) *why = message_;
        return false;
      }
      paused_ = false;
      step_frames_ = 0;
      return true;
    }
    case sim_control_t::COMMAND_PAUSE:
      paused_ = true;
      ahead_.capture_wall = 0;  // the paused time is no latency: stamped when captured
      return true;
    case sim_control_t::COMMAND_RESUME:
      paused_ = false;
      step_frames_ = 0;
      return true;
    case sim_control_t::COMMAND_STEP:
      if (msg.nsteps <= 0) {
        ++rejected_controls_;
        if (why) *why = "STEP needs nsteps > 0";
        return false;
      }
      paused_ = false;
      step_frames_ = msg.nsteps;
      return true;
    case sim_control_t::COMMAND_PUSH: {
      const std::string refused = world_->push_box(msg.push_dx, msg.push_dy, msg.push_speed);
      if (!refused.empty()) {
        ++rejected_controls_;
        ++refused_pushes_;
        message_ = "push refused: " + refused;
        if (why) *why = message_;
        return false;
      }
      ++pushes_;
      last_push_time_ = world_->time();
      last_push_ = Eigen::Vector2d(msg.push_dx, msg.push_dy);
      message_ = "pushing the box";
      return true;
    }
    default:
      ++rejected_controls_;
      if (why) *why = "unknown SIM_CONTROL command " + std::to_string(msg.command);
      return false;
  }
}

uint64_t Simulator::rejected_commands() const {
  return arm_->counters().rejected + head_->counters().rejected + base_.counters().rejected + hand_.counters().rejected +
         rejected_controls_;
}

uint64_t Simulator::watchdog_stops() const {
  return arm_->counters().watchdog_stops + head_->counters().watchdog_stops + base_.counters().watchdog_stops;
}

uint64_t Simulator::late_commands() const {
  return arm_->counters().late + head_->counters().late + base_.counters().late;
}

uint64_t Simulator::stale_commands() const {
  return arm_->counters().stale + head_->counters().stale + base_.counters().stale;
}

joint_state_t Simulator::robot_state() {
  joint_state_t m;
  m.utime = utime();
  m.num_joints = static_cast<int32_t>(reported_.size());
  m.name = reported_;
  for (const auto& j : reported_) {
    m.position.push_back(sensor_.read(j, world_->encoder_position(j)));
    m.velocity.push_back(world_->joint_velocity(j));
    m.effort.push_back(world_->joint_effort(j));
  }
  const Eigen::Vector3d p = world_->base_pose(), v = world_->base_velocity();
  for (int i = 0; i < 3; ++i) {
    m.base_odometry[i] = p[i];
    m.base_velocity[i] = v[i];
  }
  return m;
}

sim_truth_t Simulator::truth() const {
  sim_truth_t t;
  t.utime = utime();
  t.frame_utime = last_frame_utime_;
  t.wMo = to_pose(world_->box_pose());
  t.wMh = to_pose(world_->link_pose("r_gripper"));
  t.wMe = to_pose(world_->link_pose("r_wrist"));
  t.wMm = to_pose(world_->link_pose("RHandPlate"));
  t.wMc = to_pose(world_->link_pose(options_.camera_spec.link));
  t.wMt = to_pose(world_->link_pose("torso"));
  t.num_joints = static_cast<int32_t>(reported_.size());
  t.name = reported_;
  for (const auto& j : reported_) {
    t.position.push_back(world_->joint_position(j));
    t.velocity.push_back(world_->joint_velocity(j));
    t.calibration_offset.push_back(sensor_.offset(j));
  }
  for (const Contact& c : world_->contacts()) {
    if (c.body_a != "box" && c.body_b != "box") continue;
    contact_t ct;
    ct.body_a = c.body_a;
    ct.body_b = c.body_b;
    for (int i = 0; i < 3; ++i) {
      ct.position[i] = c.position[i];
      ct.normal[i] = c.normal[i];
    }
    ct.normal_force = c.normal_force;
    t.contacts.push_back(ct);
  }
  t.ncontacts = static_cast<int32_t>(t.contacts.size());
  return t;
}

sim_status_t Simulator::status() const {
  sim_status_t s;
  s.utime = utime();
  s.run_mode = run_mode_;
  s.paused = paused_;
  s.seed = seed_;
  s.episode = episode_;
  s.frame = frame_;
  s.real_time_factor = rtf_;
  s.grasp_outcome = static_cast<int8_t>(monitor_.outcome());
  s.box_lift = monitor_.lift();
  s.hold_time = monitor_.hold_time();
  s.rejected_commands = static_cast<int64_t>(rejected_commands());
  s.watchdog_stops = static_cast<int64_t>(watchdog_stops());
  s.lockstep_timeouts = static_cast<int64_t>(lockstep_timeouts_);
  s.stale_commands = static_cast<int64_t>(stale_commands());
  s.late_commands = static_cast<int64_t>(late_commands());
  s.message = message_;
  return s;
}

image_t Simulator::camera_image() {
  if (!renderer_) return image_t();
  const Scenario& s = world_->scenario();
  ImageEffects fx;
  fx.exposure_gain = s.exposure_gain;
  fx.blur_sigma = s.blur_sigma;
  fx.noise_sigma = s.image_noise_sigma;
  // A GRAY camera's image is rendered gray (the luma at read-back, lens and
  // sensor on one channel), not converted from a BGR image afterwards.
  const cv::Mat m = options_.pixelformat == image_t::PIXEL_FORMAT_GRAY ? renderer_->render_gray(*world_, fx, image_rng_)
                                                                       : renderer_->render(*world_, fx, image_rng_);
  return from_mat(m, options_.pixelformat, utime(), options_.jpeg_quality);
}

void Simulator::render_ahead(int64_t capture_wall) {
  if (!renderer_ || paused_ || world_->time() + 1e-9 < next_capture_) return;
  if (ahead_.valid && ahead_.episode == episode_ && ahead_.utime == utime()) return;
  // Behind the wall clock (the instant has passed), the capture is now, as without rendering ahead.
  const int64_t now = std::chrono::duration_cast<std::chrono::microseconds>(
                          std::chrono::system_clock::now().time_since_epoch()).count();
  ahead_.image = camera_image();
  ahead_.valid = true;
  ahead_.episode = episode_;
  ahead_.utime = utime();
  ahead_.capture_wall = std::max(capture_wall, now);
}

void Simulator::capture() {
  const int64_t t = utime();
  // The wall instant of the capture, for the loop latency in real time
  // (vsgrasp-trials --latency): image metadata "capture_wall_utime". Rendered
  // ahead, the image's capture instant is the wall instant of its step.
  int64_t wall = std::chrono::duration_cast<std::chrono::microseconds>(
                     std::chrono::system_clock::now().time_since_epoch()).count();
  image_t img;
  if (ahead_.valid && ahead_.episode == episode_ && ahead_.utime == t) {
    img = std::move(ahead_.image);
    if (ahead_.capture_wall > 0) wall = ahead_.capture_wall;
  } else {
    img = camera_image();
  }
  ahead_.valid = false;
  img.utime = t;
  image_metadata_t stamp;
  stamp.key = "capture_wall_utime";
  const std::string text = std::to_string(wall);
  stamp.value.assign(text.begin(), text.end());
  stamp.n = static_cast<int32_t>(stamp.value.size());
  img.metadata.push_back(std::move(stamp));
  img.nmetadata = static_cast<int32_t>(img.metadata.size());
  sim_truth_t truth_then = truth();
  truth_then.frame_utime = t;
  pending_.push_back({world_->time() + latency_, std::move(img), std::move(truth_then)});
}

void Simulator::publish_frame() {
  Pending p = std::move(pending_.front());
  pending_.erase(pending_.begin());
  last_frame_utime_ = p.image.utime;
  ++frame_;
  if (renderer_ && out_.camera) {
    // The wall instant of the hand-over to LCM (metadata "publish_wall_utime"):
    // splits the loop latency's camera stage into the render (capture to here,
    // with the scenario's image latency) and the transport (here to the bus).
    image_metadata_t stamp;
    stamp.key = "publish_wall_utime";
    const std::string text = std::to_string(std::chrono::duration_cast<std::chrono::microseconds>(
                                                std::chrono::system_clock::now().time_since_epoch()).count());
    stamp.value.assign(text.begin(), text.end());
    stamp.n = static_cast<int32_t>(stamp.value.size());
    p.image.metadata.push_back(std::move(stamp));
    p.image.nmetadata = static_cast<int32_t>(p.image.metadata.size());
    camera_info_t info = info_;
    info.utime = p.image.utime;
    out_.camera(p.image, info);
  }
  if (out_.truth) out_.truth(p.truth);
  if (out_.status) out_.status(status());
}

// The scenario's push: at its time, or once the hand comes near enough the box.
void Simulator::scheduled_push() {
  const Scenario& s = world_->scenario();
  if (scheduled_push_done_ || !s.push_scheduled()) return;
  const double t = world_->time();
  bool due = s.push_time > 0 && t >= s.push_time;
  if (!due && s.push_hand_distance > 0)
    due = (world_->link_pose("r_gripper").translation() - world_->box_pose().translation()).norm() <= s.push_hand_distance;
  if (!due) return;
  scheduled_push_done_ = true;
  if (!world_->push_box(s.push_xy[0], s.push_xy[1], s.push_speed).empty()) {
    ++refused_pushes_;  // checked with the scenario: not reached
    return;
  }
  ++pushes_;
  last_push_time_ = t;
  last_push_ = Eigen::Vector2d(s.push_xy[0], s.push_xy[1]);
  message_ = "pushing the box (scenario)";
}

bool Simulator::step() {
  const double dt = world_->dt();
  // Capture at the frame instants (exact in steps: 1/240 s physics, 15 or 10 fps camera).
  bool published = false;
  if (world_->time() + 1e-9 >= next_capture_) {
    capture();
    next_capture_ += 1.0 / fps_;
    // Without latency the image goes out at once, before this step's physics,
    // gates and ROBOT_STATE (its SIM_TRUTH is then the world it was captured in).
    while (!pending_.empty() && pending_.front().publish_at <= world_->time() + 1e-9) {
      publish_frame();
      published = true;
    }
  }
  const Scenario& s = world_->scenario();
  arm_->update(utime(), dt, s.velocity_lag);
  head_->update(utime(), dt, s.velocity_lag);
  base_.update(utime(), dt, s.velocity_lag);
  for (const auto& [j, v] : arm_->velocities()) world_->set_joint_velocity(j, v);
  for (const auto& [j, v] : head_->velocities()) world_->set_joint_velocity(j, v);
  const double* bv = base_.velocity();
  world_->set_base_velocity(bv[0], bv[1], bv[2]);
  world_->set_hand_target(hand_.target());
  scheduled_push();
  world_->step();
  ++step_index_;
  const Eigen::Isometry3d wMo = world_->box_pose();
  const double tx = wMo.translation().x(), ty = wMo.translation().y();
  const bool over_table = tx > s.table_near_x && tx < s.table_near_x + s.table_depth && std::abs(ty) < s.table_width / 2;
  monitor_.update(wMo, s.box_size[2], s.table_height, over_table, dt);
  if (step_index_ % steps_per_state_ == 0 && out_.robot_state) out_.robot_state(robot_state());
  while (!pending_.empty() && pending_.front().publish_at <= world_->time() + 1e-9) {
    publish_frame();
    published = true;
  }
  return published;
}

int64_t Simulator::advance_frame() {
  for (int guard = 0; guard < 100000; ++guard)
    if (step()) return last_frame_utime_;
  return last_frame_utime_;
}

}  // namespace vsgrasp::sim
