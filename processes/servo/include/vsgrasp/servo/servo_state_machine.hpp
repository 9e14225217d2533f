#pragma once
// The servo's state machine (processes/README.md has the diagram):
//   IDLE -> ACQUIRE -> BASE_APPROACH (stage 1) -> ARM_PREPARE -> ARM_SERVO
//   (stage 2) -> GRASP -> LIFT -> DONE,
// with HOLD (an input the state needs is LOST, stale or contradictory: zero
// velocity at once, resume when it is back, FAILED after hold_timeout), and
// FAILED / STOPPED as safe stops (zero velocity; the hand keeps its grip).
// `--mode open-loop` shares every state and safety rule; only ARM_PREPARE and
// ARM_SERVO differ: one look at the object, the grasp pose through the nominal
// model, hand motion on that model without tracking the hand (the paper's MoveIt-only baseline).
//
// No LCM here: the process feeds the latest messages in and calls step() once
// per camera image; step() returns the commands (stamped with that image's
// utime) and the status.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vsgrasp/servo/arm_pbvs.hpp"
#include "vsgrasp/servo/base_pbvs.hpp"
#include "vsgrasp/servo/grasp_offset.hpp"
#include "vsgrasp/servo/nominal_kinematics.hpp"
#include "vsgrasp/servo/servo_config.hpp"
#include "vsgrasp/servo/servo_inputs.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"

namespace vsgrasp::servo {

using State = int8_t;  // servo_status_t::STATE_*
const char* state_name(State s);

struct ServoCommands {
  int64_t source_utime = 0;
  Eigen::VectorXd arm = Eigen::VectorXd::Zero(5);    // kArmJoints, rad/s
  Eigen::Vector2d head = Eigen::Vector2d::Zero();    // HeadYaw, HeadPitch, rad/s
  Eigen::Vector3d base = Eigen::Vector3d::Zero();    // vx, vy, wz
  bool send_hand = false;                            // a hand order exists
  int8_t hand_mode = 0;                              // hand_command_t::MODE_OPEN / MODE_CLOSE
};

struct ServoCycle {
  ServoCommands commands;
  servo_status_t status;
  bool transitioned = false;  // the state changed in this cycle
};

struct InputRefusals {
  uint64_t object = 0, hand = 0, robot = 0, control = 0;
  std::string last;
};

class ServoStateMachine {
 public:
  // Throws std::invalid_argument on a bad configuration. Without a grasp
  // offset, START fails at once (only TEACH works).
  ServoStateMachine(std::shared_ptr<const RobotModel> model, ServoConfig config, std::optional<GraspOffset> offset);
  ~ServoStateMachine();

  // Inputs: "" when accepted, else the reason (the message is refused whole
  // and counted). `now` is the servo's clock (sim or wall, us); an input
  // stamped more than kFutureBound after a known `now` is refused. The
  // caller checks every utime against its Clock before it calls these.
  // 2 s: a simulator reset starts the next episode 1 s later in sim time, and
  // its first images may reach the servo before the ROBOT_STATE that moves
  // the clock (on the wall clock, Clock's own 1 s bound is checked first).
  static constexpr int64_t kFutureBound = 2000000;  // us
  std::string on_object_pose(const tracked_pose_t& m, int64_t now);
  std::string on_hand_pose(const tracked_pose_t& m, int64_t now);
  std::string on_robot_state(const joint_state_t& m, int64_t now);
  // A TEACH's teach_file must be "" (the configured grasp_offset_file) or a
  // bare file name ending in .yaml: it is written beside grasp_offset_file,
  // never anywhere a message names.
  std::string on_control(const servo_control_t& m, int64_t now);
  // The clock went back (the simulator or the robot restarted): every input
  // is forgotten and a running grasp fails, since the world it knew is gone.
  void on_clock_restart(int64_t now);

  // One control cycle for the image `source_utime` at time `now`.
  ServoCycle step(int64_t now, int64_t source_utime);

  State state() const { return state_; }
  const std::string& mode() const { return config_.mode; }
  const ServoConfig& config() const { return config_; }
  const InputRefusals& refusals() const { return refusals_; }
  const std::optional<GraspOffset>& grasp_offset() const { return offset_; }
  const PoseInput& object() const { return object_; }
  const PoseInput& hand() const { return hand_; }
  const RobotInput& robot() const { return robot_; }
  // The taught oMh* actually used in stage 2 (symmetric version), once chosen.
  const vpHomogeneousMatrix& selected_offset() const { return oMh_sel_; }
  // Status text of the last teach ("" before any).
  const std::string& teach_result() const { return teach_result_; }

 private:
  bool running() const;
  std::string needs(State s, int64_t now) const;
  std::string pose_problem(const PoseInput& p, const char* what, int64_t now) const;
  void transition(State to, const std::string& reason, int64_t now, bool resume = false);
  void fail(const std::string& reason, int64_t now, State to);
  void do_teach(int64_t now);
  void run_acquire(int64_t now, ServoCommands& c);
  void run_base(int64_t now, ServoCommands& c);
  void run_prepare(int64_t now, ServoCommands& c);
  void run_arm(int64_t now, ServoCommands& c);
  void run_grasp(int64_t now, ServoCommands& c);
  void run_lift(int64_t now, ServoCommands& c);
  Eigen::Vector2d head_to(const Eigen::Vector2d& target) const;
  vpHomogeneousMatrix odom_M_base() const;
  Eigen::Vector2d head_look_at_object() const;
  Eigen::Vector2d head_look_at_hand_and_object() const;
  Eigen::Vector2d stage2_head() const;
  vpHomogeneousMatrix stage2_object() const;
  Eigen::Vector2d head_look_at(const Eigen::Vector3d& torso_point) const;
  Eigen::VectorXd joint_move(const Eigen::VectorXd& target) const;
  Eigen::VectorXd cartesian_move(const vpHomogeneousMatrix& tMh_target, double* distance) const;
  double state_time(int64_t now) const;
  double state_timeout(State s) const;

  std::shared_ptr<const RobotModel> model_;
  NominalKinematics kin_;
  ServoConfig config_;
  std::optional<GraspOffset> offset_;
  ArmPbvs arm_pbvs_;
  BasePbvs base_pbvs_;

  PoseInput object_, hand_;
  RobotInput robot_;
  InputRefusals refusals_;

  State state_ = servo_status_t::STATE_IDLE, previous_ = servo_status_t::STATE_IDLE;
  State resume_ = servo_status_t::STATE_IDLE;
  std::string transition_reason_ = "started", failure_reason_;
  int64_t state_entry_ = 0, hold_since_ = 0, last_now_ = 0, state_entry_at_hold_ = 0;
  std::string hold_reason_;
  int64_t iteration_ = 0;
  bool transitioned_ = false;
  bool hand_ordered_ = false;
  int8_t hand_mode_ = 0;

  // Per-state memory.
  int acquire_count_ = 0;
  int64_t last_counted_utime_ = 0;
  int sweep_dir_ = -1, sweeps_ = 0;
  int converged_count_ = 0;
  int prepare_phase_ = 0;
  Eigen::VectorXd q_pre_, q_grasp_, q_carry_;
  vpHomogeneousMatrix tMh_pre_, tMh_grasp_, tMh_up_;
  double best_waypoint_distance_ = 0, best_arm_error_ = 0;
  int64_t arm_progress_utime_ = 0;
  Eigen::Vector2d head_latched_ = Eigen::Vector2d::Zero();
  vpHomogeneousMatrix cMo_latched_;
  int64_t waypoint_progress_utime_ = 0;  // ARM_PREPARE waypoints (torso frame, nominal)
  vpHomogeneousMatrix oMh_sel_;
  std::vector<vpHomogeneousMatrix> looks_;
  std::optional<vpHomogeneousMatrix> one_look_;  // open loop: the object in the odometry frame, seen once
  int64_t last_look_utime_ = 0;
  int64_t hand_wait_since_ = 0;
  int arm_phase_ = 0;  // 0 approach (above), 1 descent
  int64_t descent_since_ = 0;
  double lift_z0_ = 0;
  int64_t lift_top_since_ = 0;

  // Last computed task quantities (for the status).
  Eigen::Matrix<double, 6, 1> error_ = Eigen::Matrix<double, 6, 1>::Zero();
  double error_t_ = 0, error_r_ = 0, gain_ = 0;

  // Teach.
  bool teach_pending_ = false;
  std::string teach_file_;
  int64_t teach_since_ = 0;
  std::string teach_result_;
};

}  // namespace vsgrasp::servo
