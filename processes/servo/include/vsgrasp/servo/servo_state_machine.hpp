#pragma once
// The servo's state machine (processes/README.md, vsgrasp-servo, has the map of files):
//   IDLE -> ACQUIRE -> BASE_APPROACH (stage 1) -> ARM_PREPARE -> ARM_SERVO
//   (stage 2) -> GRASP -> LIFT -> DONE,
// with HOLD (an input the state needs is LOST, stale or contradictory: zero
// velocity at once, resume when it is back, FAILED after hold_timeout), and
// FAILED / STOPPED as safe stops (zero velocity; the hand keeps its grip).
// ServoMode::OpenLoop shares every state and safety rule; only BASE_APPROACH,
// ARM_PREPARE and ARM_SERVO differ: one look at the object, the grasp pose
// through the nominal model, hand motion on that model without tracking the
// hand (the paper's MoveIt-only baseline).
//
// What it remembers is one value, ServoState (servo_state.hpp); each stage is
// a function of its own file (src/stages/); what each state needs is the table
// of stage_needs.hpp. No LCM here: the process feeds the latest messages in and
// calls step() once per camera image (PosePairing says when); step() returns
// the commands, stamped with that image's utime, and the status.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "vsgrasp/grasp_offset/grasp_offset.hpp"
#include "vsgrasp/servo/arm_pbvs.hpp"
#include "vsgrasp/servo/base_pbvs.hpp"
#include "vsgrasp/servo/nominal_kinematics.hpp"
#include "vsgrasp/servo/servo_commands.hpp"
#include "vsgrasp/servo/servo_config.hpp"
#include "vsgrasp/servo/servo_inputs.hpp"
#include "vsgrasp/servo/servo_state.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"

namespace vsgrasp::servo {

struct ServoCycle {
  ServoCommands commands;
  servo_status_t status;
  bool transitioned = false;  // the state changed in this cycle (or by a control message since the last one)
};

class ServoStateMachine {
 public:
  // Throws std::invalid_argument on a bad configuration. Without a grasp
  // offset, START fails at once (only TEACH works).
  ServoStateMachine(std::shared_ptr<const RobotModel> model, ServoConfig config, std::optional<GraspOffset> offset);
  ~ServoStateMachine();

  // Inputs: "" when accepted, else the reason (the message is refused whole
  // and counted). `now` is the servo's clock (sim or wall, us); an input
  // stamped more than config().future_bound after a known `now` is refused.
  // The caller checks every utime against its Clock before it calls these.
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

  State state() const { return s_.state; }
  ServoMode mode() const { return config_.mode; }
  const ServoConfig& config() const { return config_; }
  const ServoState& servo_state() const { return s_; }
  const InputRefusals& refusals() const { return s_.inputs.refusals; }
  const std::optional<GraspOffset>& grasp_offset() const { return offset_; }
  const PoseInput& object() const { return s_.inputs.object; }
  const PoseInput& hand() const { return s_.inputs.hand; }
  const RobotInput& robot() const { return s_.inputs.robot; }
  // Status text of the last teach ("" before any).
  const std::string& teach_result() const { return s_.teach.result; }

 private:
  std::string on_pose(const tracked_pose_t& m, int64_t now, bool object);
  std::string refuse(uint64_t& count, const char* channel, const std::string& why);
  void transition(State to, const std::string& reason, int64_t now, bool resume = false);
  void fail(const std::string& reason, int64_t now, State to = servo_status_t::STATE_FAILED);
  void guard(int64_t now);             // HOLD and the time-outs, before the state's body
  void follow(int64_t now);            // follow mode's object, before the guard (stages/follow.hpp)
  void count_follow(const ServoCommands& c, int64_t now);  // the cycle's follow counts (GraspRun::follow)
  void run_stage(int64_t now, ServoCommands& c);  // the state's body

  std::shared_ptr<const RobotModel> model_;
  NominalKinematics kin_;
  ServoConfig config_;
  std::optional<GraspOffset> offset_;
  ArmPbvs arm_pbvs_;
  BasePbvs base_pbvs_;
  Eigen::VectorXd q_carry_;  // the carry posture (IK of config.carry_hand)
  ServoState s_;
};

}  // namespace vsgrasp::servo
