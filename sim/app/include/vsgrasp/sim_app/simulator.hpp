#pragma once
// The simulator without its transport: it takes command and control messages,
// steps the physics, renders the camera and hands out the messages a real
// Pepper and its camera would send (plus the ground truth and its own status).
// vsgrasp-sim wires it to LCM; tests drive it directly.
#include <functional>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/sim_app/command_gate.hpp"
#include "vsgrasp/sim_app/grasp_monitor.hpp"
#include "vsgrasp/sim_app/joint_sensor.hpp"
#include "vsgrasp/sim_app/lockstep_answer.hpp"
#include "vsgrasp/sim_app/scene_renderer.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_physics/sim_world.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/sim_truth_t.hpp"

namespace vsgrasp::sim {

struct SimulatorOptions {
  std::string urdf = "models/pepper.urdf";
  std::string box_texture = "models/box_texture.png";
  std::string plate_layout = "models/hand_plate.yaml";
  bool camera = true;
  // Camera rate and latency; NaN (the default): each reset's scenario's
  // camera_fps and image_latency (the profile's), a number: that, always.
  double fps = std::numeric_limits<double>::quiet_NaN();
  double latency = std::numeric_limits<double>::quiet_NaN();  // s from capture to publication (sim time)
  std::string default_profile = "lab";  // of a reset whose scenario leaves `profile` empty
  double state_rate = 50.0;     // ROBOT_STATE per second
  int32_t pixelformat = image_t::PIXEL_FORMAT_BGR;
  int jpeg_quality = 90;
  int render_samples = 1;       // MSAA samples
  CameraSpec camera_spec;       // Pepper's bottom camera by default (see pepper_camera())
  WorldOptions world;
  double watchdog = 0.2;        // s
  double stale_bound = kDefaultStaleBound;  // s: a moving command computed from an older image is counted stale
  int64_t start_utime = 1000000;
};

// Options with the URDF, box texture and plate layout of a models folder and
// Pepper's camera (with or without its lens distortion).
SimulatorOptions options_for_models(const std::string& models_dir, bool distortion = true);

// The published calibration of Pepper's bottom camera at 640x480 (docs/architecture.md, "Pepper facts").
CameraSpec pepper_camera(bool distortion = true);
camera_info_t camera_info_of(const CameraSpec& spec);

struct SimOutputs {
  std::function<void(const image_t&, const camera_info_t&)> camera;
  std::function<void(const joint_state_t&)> robot_state;
  std::function<void(const sim_truth_t&)> truth;
  std::function<void(const sim_status_t&)> status;
};

class Simulator {
 public:
  // Throws RobotModelError, ConfigError or RenderError (files named) on bad inputs.
  Simulator(const SimulatorOptions& options, SimOutputs outputs);
  ~Simulator();

  // Command channels. Each returns false for a rejected message (counted).
  bool on_arm_command(const joint_command_t& cmd);
  bool on_head_command(const joint_command_t& cmd);
  bool on_base_command(const base_command_t& cmd);
  bool on_hand_command(const hand_command_t& cmd);
  // SIM_CONTROL: reset (seed, scenario), pause, resume, step, push (the box,
  // through the physics: sim_world.hpp). False + reason on a bad one (counted
  // in rejected_commands; a refused push also in refused_pushes).
  bool on_control(const sim_control_t& msg, std::string* why = nullptr);

  // One physics step (publishes what falls due). Returns true if an image was published.
  bool step();
  // Steps until the next image is published (or the next frame time without
  // a camera). Returns the utime of that frame.
  int64_t advance_frame();

  // Real time: renders now the image the next step() captures, if it
  // captures one, so that the render runs in the wait for that step's wall
  // instant instead of after it. capture_wall: that instant (system clock,
  // us), stamped as the image's capture_wall_utime (now instead, if that
  // instant has passed: the simulator is behind). The world the next step
  // captures is the one of now (commands act from that step's physics on).
  void render_ahead(int64_t capture_wall);

  bool paused() const { return paused_; }
  int pending_steps() const { return step_frames_; }  // frames left of a STEP order
  void consume_step_frame() {
    if (step_frames_ > 0 && --step_frames_ == 0) paused_ = true;
  }
  int64_t utime() const;
  // The camera's rate and latency of this episode (options or scenario).
  double fps() const { return fps_; }
  double latency() const { return latency_; }
  int64_t last_frame_utime() const { return last_frame_utime_; }
  // Lockstep: true once the controller has answered frame t on every
  // command stream it is using (see lockstep_answer.hpp).
  bool lockstep_answered(int64_t t) const { return answer_.answered(t); }
  void count_lockstep_timeout() { ++lockstep_timeouts_; }
  void set_run_mode(int8_t mode) { run_mode_ = mode; }
  void set_real_time_factor(double rtf) { rtf_ = rtf; }

  SimWorld& world() { return *world_; }
  SceneRenderer* renderer() { return renderer_.get(); }
  const SimulatorOptions& options() const { return options_; }
  const std::vector<std::string>& reported_joints() const { return reported_; }
  uint64_t rejected_commands() const;
  uint64_t watchdog_stops() const;
  // Arm, head and base commands refused as late / counted as stale (command_gate.hpp).
  uint64_t late_commands() const;
  uint64_t stale_commands() const;
  // Pushes of the box: made (commanded or scheduled by the scenario), refused;
  // and the sim time (s, episode) and displacement of the last one (NaN: none).
  uint64_t pushes() const { return pushes_; }
  uint64_t refused_pushes() const { return refused_pushes_; }
  double last_push_time() const { return last_push_time_; }
  Eigen::Vector2d last_push() const { return last_push_; }
  sim_status_t status() const;
  sim_truth_t truth() const;
  joint_state_t robot_state();
  GraspMonitor::Outcome outcome() const { return monitor_.outcome(); }
  void reset(const Scenario& scenario, int64_t seed);

 private:
  void publish_frame();
  void capture();
  image_t camera_image();  // the image of the world now, without stamps
  template <class Gate, class Msg>
  bool accept(Gate& gate, const Msg& cmd, const char* channel);
  void heard(LockstepAnswer::Stream stream, int64_t source_utime);
  void scheduled_push();

  SimulatorOptions options_;
  SimOutputs out_;
  std::shared_ptr<const RobotModel> model_;
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<SceneRenderer> renderer_;
  std::unique_ptr<JointVelocityGate> arm_, head_;
  BaseGate base_;
  HandGate hand_;
  JointSensor sensor_;
  GraspMonitor monitor_;
  cv::RNG image_rng_;
  std::vector<std::string> reported_;
  camera_info_t info_;
  int64_t episode_start_utime_ = 0, seed_ = 0, episode_ = 0, frame_ = 0;
  long step_index_ = 0;
  long steps_per_state_ = 1;
  double next_capture_ = 0;  // sim seconds in the episode
  double fps_ = 15.0, latency_ = 0.0;
  // A captured image waiting out the image latency, with the world as it was
  // at its capture (its SIM_TRUTH: the truth of the instant the image shows,
  // not of the later instant it is published at).
  struct Pending {
    double publish_at;
    image_t image;
    sim_truth_t truth;
  };
  std::vector<Pending> pending_;
  // An image rendered ahead (render_ahead) for the capture at `utime` of `episode`.
  struct Ahead {
    bool valid = false;
    int64_t episode = 0, utime = 0, capture_wall = 0;  // capture_wall 0: stamp at the capture
    image_t image;
  } ahead_;
  int64_t last_frame_utime_ = 0;
  bool paused_ = false;
  int step_frames_ = 0;
  int8_t run_mode_ = sim_status_t::MODE_REALTIME;
  double rtf_ = 0;
  uint64_t lockstep_timeouts_ = 0, rejected_controls_ = 0;
  uint64_t pushes_ = 0, refused_pushes_ = 0;
  bool scheduled_push_done_ = false;
  double last_push_time_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector2d last_push_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  LockstepAnswer answer_;
  std::string message_;
};

}  // namespace vsgrasp::sim
