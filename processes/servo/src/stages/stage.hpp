#pragma once
// The stages of the servo's state machine, one file each:
//   acquire.cpp            ACQUIRE: find the object (head sweep, then base turn)
//   base_approach.cpp      BASE_APPROACH, stage 1: PBVS of the base
//   arm_prepare.cpp        ARM_PREPARE: look, latch, plan, waypoints to the pre-grasp pose
//   arm_servo.cpp          ARM_SERVO, stage 2: PBVS of the hand on the arm
//   open_loop_descent.cpp  ARM_SERVO of the open-loop baseline: the nominal model alone
//   grasp.cpp, lift.cpp    GRASP, LIFT
//   hold.cpp               HOLD and the time-outs, checked before any stage runs
// A stage function runs one cycle of its stage: it reads the context, changes
// only its own scratch and the parts of the state it is handed, and returns
// the motion and, when the stage is over, the next state and why. The machine
// (servo_state_machine.cpp) makes the transitions.
#include <Eigen/Core>
#include <cstdint>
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

namespace vsgrasp::servo::stages {

// What a stage reads in one cycle.
struct StageContext {
  const ServoConfig& config;
  const NominalKinematics& kin;
  const GraspOffset& offset;  // START guarantees one
  const ServoInputs& in;
  int64_t now;                // us
  double time_in_state;       // s, HOLD excluded
  bool open_loop() const { return config.mode == ServoMode::OpenLoop; }
};

struct Transition {
  State to;
  std::string reason;  // also the failure reason when `to` is FAILED
};

// What a stage decides in one cycle.
struct StageStep {
  Motion motion;
  std::optional<Transition> next;
  std::optional<int8_t> hand_mode;  // a new hand order
};

StageStep acquire(const StageContext& c, AcquireScratch& s);
// q_carry: the arm posture carried while the base drives.
StageStep base_approach(const StageContext& c, BaseApproachScratch& s, GraspRun& run, BasePbvs& pbvs,
                        const Eigen::VectorXd& q_carry, TaskStatus& task, int& converged_cycles);
// q_carry: the carry posture, finished first if the base stopped before the arm reached it.
StageStep arm_prepare(const StageContext& c, ArmPrepareScratch& s, GraspRun& run, const Eigen::VectorXd& q_carry);
StageStep arm_servo(const StageContext& c, ArmServoScratch& s, const GraspPlan& plan, ArmPbvs& pbvs,
                    TaskStatus& task, int& converged_cycles);
StageStep open_loop_descent(const StageContext& c, ArmServoScratch& s, const GraspPlan& plan, TaskStatus& task);
StageStep grasp(const StageContext& c);
StageStep lift(const StageContext& c, LiftScratch& s);

}  // namespace vsgrasp::servo::stages
