#pragma once
// The servo's state as one value: everything the state machine remembers
// between two cycles, grouped by how long it lives.
//
//   inputs    the latest accepted pose of each tracker and robot state
//   where     the state, why and when it was entered, HOLD's memory
//   run       one grasp's: made afresh by START (the hand order, the open
//             loop's one look, ARM_PREPARE's plan for stage 2)
//   scratch   one stage's: made afresh on entering the stage (enter_stage,
//             servo_state.cpp, the one place), kept through HOLD
//   task      the last task error and gain, for SERVO_STATUS
//   teach     a pending TEACH and the result of the last one
//
// ServoStateMachine owns one; the stage functions (src/stages/) read it and
// return what they decide.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/servo/servo_inputs.hpp"
#include "vsgrasp/servo/object_follow.hpp"
#include "vsgrasp/servo/servo_mode.hpp"
#include "vsgrasp/servo/stage_phase.hpp"
#include "vsgrasp/servo_status_t.hpp"

namespace vsgrasp::servo {

using State = int8_t;  // servo_status_t::STATE_*
const char* state_name(State s);
// IDLE, DONE, FAILED and STOPPED are not running; HOLD is.
bool is_running(State s);

// HOLD's memory: the state to resume, since when, and how long that state
// had run (its time-out does not count the time in HOLD).
struct Hold {
  State resume = servo_status_t::STATE_IDLE;
  int64_t since = 0;         // us
  int64_t resume_entry = 0;  // the held state's entry time when HOLD began
  std::string reason;        // the unmet need
};

// ARM_PREPARE's plan for stage 2, on the nominal model.
struct GraspPlan {
  vpHomogeneousMatrix oMh_star;      // the taught oMh*, in its symmetric version closest to the taught hand
  Eigen::Vector2d head_at_latch = Eigen::Vector2d::Zero();  // head angles of the latched look
  vpHomogeneousMatrix cMo_latched;   // the object of the looks, averaged, in the camera at head_at_latch
  vpHomogeneousMatrix tMh_up;        // torso frame: the rise via point
  vpHomogeneousMatrix tMh_pre;       // the pre-grasp pose (approach_height above the grasp)
  vpHomogeneousMatrix tMh_grasp;     // the grasp pose
  // Follow mode (latch_object false): the object followed from the plan's
  // look on (stages/follow.cpp); the waypoints and the grasp pose above move with it.
  ObjectFollow follow;
  vpHomogeneousMatrix tMo_reach_checked;  // the followed pose at the last reach check
};

// Follow mode's counts over one grasp (in the HOLD reasons of SERVO_STATUS).
struct FollowCounts {
  uint64_t contradicted = 0;       // object poses that contradicted the followed one (not used)
  uint64_t held_cycles = 0;        // cycles in HOLD on a contradicted pose
  uint64_t reanchors = 0;          // the followed pose started afresh (the box knocked)
  uint64_t reapproaches = 0;       // back to BASE_APPROACH: the box out of the arm's reach
  uint64_t redescents = 0;         // ARM_SERVO's descent started again (the box moved under the hand)
  uint64_t bad_pose_commands = 0;  // cycles that moved the robot on a LOST, stale or contradicted object pose (0)
};

// A re-approach's retreat (stages/follow.hpp), in BASE_APPROACH before the
// base moves: the hand straight up from where it was over the box, then the
// arm to the carry posture.
struct FollowRetreat {
  bool up = false;              // the hand is up
  vpHomogeneousMatrix tMh_up;   // torso frame: where the hand rises to
  int64_t since = 0;            // us: when the current move began
};

// One grasp (from START to the next START).
struct GraspRun {
  bool hand_ordered = false;  // a hand order exists (START opens the hand)
  int8_t hand_mode = 0;       // hand_command_t::MODE_OPEN / MODE_CLOSE
  // Open loop: the object in the odometry frame w, from the one look.
  std::optional<vpHomogeneousMatrix> wMo_look;
  std::optional<GraspPlan> plan;
  FollowCounts follow;
  std::optional<FollowRetreat> retreat;  // a re-approach's retreat still to do
};

// Why ACQUIRE refuses an object tracker's far fix (stages/acquire.cpp): its
// ray does not go down to the box's plane; its own point (the ray at its
// range) under the floor, or far above the table; the plane met far from its
// range; there farther from the base than the start can put the box; near a
// goal abandoned before.
enum class FarRefusal { RayAbovePlane, BelowFloor, AboveTable, RangeDisagrees, BeyondReach, Abandoned, Count };

// Per-stage scratch.
struct AcquireScratch {
  int frames = 0;                  // consecutive TRACKING object images
  int64_t last_counted_utime = 0;  // the last image counted
  // The head search (acquire.cpp): look directions taken centre out, the head
  // held at each until search_dwell_images images captured there have come back.
  int look = 0;                    // index of the direction looked at
  int scans = 0;                   // times every direction was looked at
  int64_t arrived_utime = 0;       // when the head reached it (0: on its way)
  int dwell_images = 0;            // object poses of images captured since
  int64_t last_dwell_utime = 0;
  // The base turning (odometry yaw it turns to): towards the object found, or
  // a search turn after search_scans_before_base scans without it.
  std::optional<double> turn_to;
  bool turn_to_object = false;
  // The far approach (acquire.cpp): the object tracker's far fixes (x, y of
  // the box in the odometry frame), the base driven towards two that agree
  // until near enough for the model-based initialiser.
  std::optional<Eigen::Vector2d> far_goal;
  int far_agreeing = 0;                 // consecutive far fixes within far_agreement of far_goal
  int64_t far_utime = 0;                // source utime of the last far fix
  int64_t far_arrived_utime = 0;        // when the base stopped near far_goal (0: not yet)
  std::vector<Eigen::Vector2d> far_abandoned;  // goals reached without TRACKING: their fixes are ignored
  // Fixes that do not agree with far_goal: the next goal once enough agree.
  std::optional<Eigen::Vector2d> far_candidate;
  int far_candidate_fixes = 0;
  // The far fixes read, and those refused by FarRefusal (ACQUIRE's transition
  // reason names them).
  int far_fixes = 0;
  std::array<int, static_cast<std::size_t>(FarRefusal::Count)> far_refused{};
};
struct BaseApproachScratch {
  Phase phase = Phase::Measure;           // Measure (PBVS), or LookOnce then OnOdometry (open loop)
  std::vector<vpHomogeneousMatrix> looks; // open loop: wMo of the images of the one look
  int64_t last_look_utime = 0;
  // Follow mode's gate (stages/follow.hpp): the measured object in the
  // odometry frame, and the odometry readings of the last second (utime, x, y, yaw).
  ObjectFollow follow;
  std::vector<std::pair<int64_t, Eigen::Vector3d>> odometry;
  std::optional<vpHomogeneousMatrix> wMo_seen;  // PBVS: the last tracked object (odometry frame), HOLD looks there
};
struct ArmPrepareScratch {
  Phase phase = Phase::HeadToTaught;      // HeadToTaught, Look, Rise, Across
  std::vector<vpHomogeneousMatrix> looks; // tMo of the images looked at
  int64_t last_look_utime = 0;
  double best_distance = INFINITY;        // Rise: nearest the hand came to the via point (m)
  int64_t progress_utime = 0;             // Rise: when it last came nearer
  int64_t hand_wait_since = 0;            // Across: at the pre-grasp pose waiting for the hand (0: not yet)
};
struct ArmServoScratch {
  Phase phase = Phase::Approach;   // Approach then Descent (PBVS), None (open loop)
  int64_t descent_since = 0;       // us (0: not descending)
  // Nearest the hand came to its target in the phase (m): across the approach
  // axis in Approach, the whole translation in the descent.
  double best_error = INFINITY;
  int64_t progress_utime = 0;      // when it last came nearer
  int64_t contact_since = 0;       // us: resting on the object's top since (0: not yet)
};
struct LiftScratch {
  double z0 = 0;             // torso-frame height of the hand when the lift began (m)
  int64_t top_since = 0;     // us at lift_height (0: not yet)
};
using StageScratch =
    std::variant<std::monostate, AcquireScratch, BaseApproachScratch, ArmPrepareScratch, ArmServoScratch, LiftScratch>;

// The last task quantities, for SERVO_STATUS.
struct TaskStatus {
  Eigen::Matrix<double, 6, 1> error = Eigen::Matrix<double, 6, 1>::Zero();  // (t, theta u)
  double error_translation = 0, error_rotation = 0;  // m, rad
  double gain = 0;
};

struct TeachState {
  bool pending = false;
  std::string file;    // where the pending teach writes
  int64_t since = 0;   // us: when it was ordered
  std::string result;  // of the last teach ("" before any)
};

struct ServoState {
  ServoInputs inputs;

  // Where the machine is.
  State state = servo_status_t::STATE_IDLE;
  State previous = servo_status_t::STATE_IDLE;
  std::string transition_reason = "started";
  std::string failure_reason;  // of the last safe stop; cleared by START and RESET
  int64_t entry = 0;           // us: when `state` was entered (HOLD excluded)
  bool transitioned = false;   // a transition since the last cycle's status
  int64_t iteration = 0;       // cycles since START
  int converged_cycles = 0;    // consecutive cycles a convergence test held; every transition (also a resume) restarts it
  Hold hold;

  GraspRun run;
  StageScratch scratch;
  TaskStatus task;
  TeachState teach;

  bool running() const { return is_running(state); }
  // The stage the status reports: the state's, or in HOLD that of the held state.
  int8_t stage() const;
  // The phase of the current (or, in HOLD, the held) stage.
  Phase phase() const;
  double time_in_state(int64_t now) const { return static_cast<double>(now - entry) * 1e-6; }
};

// The scratch of stage `s` as it starts; hand_height is the nominal hand's
// torso-frame height now (where LIFT measures from).
StageScratch enter_stage(State s, ServoMode mode, int64_t now, double hand_height);

}  // namespace vsgrasp::servo
