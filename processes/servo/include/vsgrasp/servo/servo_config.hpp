#pragma once
// Every tunable of the servo, with the defaults of the paper's reference code
// where it has one: no tuning value is written anywhere else in the servo. A
// YAML file (processes/servo/servo.yaml is the shipped one) overrides any
// subset, each key named as the member here; unknown keys and bad values are
// errors that name the file, line and key.
#include <string>

#include "vsgrasp/servo/adaptive_gain.hpp"
#include "vsgrasp/servo/joint_limit_avoidance.hpp"
#include "vsgrasp/servo/object_follow.hpp"
#include "vsgrasp/servo/servo_mode.hpp"

namespace vsgrasp::servo {

struct ServoConfig {
  // Inputs.
  double stale_bound = 0.2;        // s: an input older than this is stale
  double pair_bound = 0.1;         // s: hand and object poses further apart than this are not used together
  double hold_timeout = 10.0;      // s in HOLD before giving up (the object tracker re-detects within it)
  // s: an input stamped more than this after the servo's now is refused. A
  // simulator reset starts the next episode 1 s later in sim time, and its
  // first images may reach the servo before the ROBOT_STATE that moves the
  // clock (on the wall clock, the process's own 1 s bound is checked first).
  double future_bound = 2.0;
  // The process's cycle (wall time): it runs when both poses of an image are
  // in, or pair_wait after the first of them; without poses, every
  // idle_cycle_period, so that stale inputs stop the robot.
  double pair_wait = 0.15;         // s (--pair-wait overrides it)
  double idle_cycle_period = 0.2;  // s

  // ACQUIRE: a step-and-dwell head search (acquire.cpp), then the base turned
  // towards the object found.
  int acquire_frames = 3;          // consecutive TRACKING object poses
  // rad: the head pitched up so that the bottom camera (40 deg down in the
  // head) sees from 2 deg above to 44 deg below the horizon: the box at 0.4
  // to 1.8 m from the camera.
  double search_pitch = -0.30;
  double search_yaw_min = -1.2, search_yaw_max = 1.2;  // rad, within the joint limits
  double search_yaw_step = 0.4;    // rad between look directions (the camera sees 57 deg across)
  double search_head_speed = 1.0;  // rad/s between look directions
  double search_head_gain = 4.0;   // 1/s, proportional near a direction
  int search_dwell_images = 3;     // images captured at a direction that the tracker answers before moving on
  double search_dwell_timeout = 2.0;  // s at a direction at most (a tracker that does not answer)
  int search_scans_before_base = 1;   // scans of every direction before the base turns
  double search_base_turn = 3.0;   // rad the base turns for a new scan (a scan sees about 195 deg)
  double search_base_wz = 0.6;     // rad/s, the base's turns in ACQUIRE
  // The base turns towards the object when its bearing (base frame) is
  // beyond acquire_turn_threshold, to within acquire_turn_tolerance, on
  // odometry (the same turn in both modes).
  double acquire_turn_threshold = 0.35;  // rad
  double acquire_turn_min_distance = 0.8;  // m (base frame): nearer, no turn (the taught pose has it off to the side)
  double acquire_turn_tolerance = 0.08;  // rad
  double acquire_turn_gain = 2.0;        // 1/s
  double acquire_timeout = 40;     // s

  // Stage 1 (BASE_APPROACH).
  // Gain schedule (l0 at zero error, linf, l0'): saturated at base_max_linear
  // beyond about 0.8 m, 1.4 1/s over the last centimetres (the reference
  // code's {0.6, 0.07, 3} took 8.8 s for a few centimetres).
  AdaptiveGainParams base_gain{1.5, 0.4, 3.0};
  bool base_single_dof = false;
  double base_max_linear = 0.35;   // m/s (Pepper: 0.35 default, 0.55 max)
  double base_max_angular = 0.6;   // rad/s (Pepper: 2 max)
  double base_tolerance_translation = 0.01;  // m
  double base_tolerance_rotation = 0.035;    // rad (2 deg)
  int base_converged_cycles = 3;
  // The converged cycles are counted while the error is within the
  // tolerances and restart only above this multiple of them (tracker noise
  // around the bound does not keep the base creeping).
  double base_converged_hysteresis = 1.5;
  // m/s: below it, outside the tolerance, the base moves at this speed along
  // the law's direction (the exponential tail does not creep).
  double base_min_linear = 0.02;
  // While the base drives, the arm is carried with the hand here (base frame,
  // m, palm down): above the object's top (the open fingers point forward at
  // palm height), 10 cm right of where the object will be (outside the
  // camera's lines of sight to it); the rest pose's hanging arm would catch the table.
  double carry_hand[3] = {0.16, -0.32, 0.90};
  // rad, RShoulderPitch .. RWristYaw: where the IK of the carry posture starts,
  // and that of the grasp when the grasp file has no taught arm.
  double arm_ik_seed[5] = {0.3, -0.3, 0.0, 0.5, 0.0};
  // m: an IK position error above this puts a pose out of the arm's reach
  // (carry_hand at construction; the pre-grasp and grasp poses in ARM_PREPARE).
  double reach_tolerance = 0.01;
  // Weights of (x, y, z, rotation x, y, z) in the torso frame for the nominal
  // hand's moves (ARM_PREPARE's waypoints, the open loop's descent, the carry
  // IK): the tilt matters less than the position, the yaw about the vertical
  // is left free (5 joints).
  double hand_move_weights[6] = {1, 1, 1, 0.3, 0.3, 0.0};
  double head_track_gain = 1.5;    // 1/s, head pointing at the object
  double head_max_speed = 0.3;     // rad/s (at 15 fps: 20 mrad, 12 px per frame at most)
  double head_dead_band = 0.08;    // rad: the head stays still while the target is this close to the optical axis
  double base_timeout = 40;        // s

  // ARM_PREPARE.
  double approach_height = 0.07;   // m above the grasp pose, along h* z
  double prepare_joint_gain = 1.5; // 1/s (joint moves: the carry posture)
  // 1/s, head to the taught angles (HeadToTaught; head_track_gain's 1.5 took
  // 1.5 s for the last 0.2 rad), head_max_speed still bounds it.
  double prepare_head_gain = 4.0;
  double cartesian_gain = 3.0;     // 1/s (hand moves of the nominal model)
  double cartesian_speed = 0.15;   // m/s
  double cartesian_angular_speed = 0.5;  // rad/s
  double cartesian_tolerance = 0.01; // m: waypoint reached
  double approach_back = 0.05;     // m: the rise waypoint stops this far short of the pre-grasp pose
  double approach_back_max_fraction = 0.5;  // ... and at most this fraction of the hand's horizontal distance to the torso
  double head_tolerance = 0.02;    // rad
  // The reachability IK of the pre-grasp and grasp poses: a first pass with
  // these weights (x, y, z, rotation x, y, z) holds the taught yaw, a second
  // leaves the yaw nearly free (this weight; with control_rotation_z the yaw
  // weighs as the tilt, grasp_ik_weights[3]).
  double grasp_ik_weights[6] = {1, 1, 1, 0.5, 0.5, 0.3};
  double grasp_ik_free_yaw_weight = 0.01;
  // The rise waypoint is a via point: passed when the hand is within
  // via_point_tolerance of it, or when it has not come via_point_progress
  // nearer for via_point_stall_time (the arm's reach).
  double via_point_tolerance = 0.03;   // m
  double via_point_progress = 0.002;   // m
  double via_point_stall_time = 1.0;   // s
  double hand_wait_timeout = 3.0;      // s at the pre-grasp pose without the hand TRACKING: FAILED
  // PBVS: stage 2 takes over from the nominal moves as soon as the hand is
  // TRACKING within this of the pre-grasp pose (in Rise or Across): its
  // straight path at the pre-grasp height is the one Across takes, measured
  // instead of modelled. The open loop still goes to cartesian_tolerance.
  double handover_distance = 0.06;     // m
  // ARM_PREPARE's moves keep every arm joint this far from its limits (rad,
  // beyond the 2 deg of calibration error), closing at most
  // prepare_limit_gain x (distance - margin) per second (rates_off_limits):
  // the rise's via point pulled back to the torso bent the elbow (RElbowRoll)
  // onto its limit, and stage 2 then stopped at once on joint-limit danger.
  double prepare_limit_margin = 0.06;
  double prepare_limit_gain = 3.0;     // 1/s
  // m: a hand further than this below the rise's via point rises straight up
  // before it moves across (it starts low when the base stops before the arm
  // reached the carry posture).
  double rise_first_tolerance = 0.02;
  // rad: ARM_PREPARE first finishes the carry posture (joint moves) while some
  // joint is further than this from it and the hand is below the via point.
  double carry_tolerance = 0.1;
  double prepare_timeout = 20;     // s

  // Stage 2 (ARM_SERVO). The gain schedule (l0 at zero error, linf, l0') is
  // chosen from the loop's measured latency (processes/README.md, "Arm gain
  // schedule"); the reference code's was {0.6, 0.1, 3.0}.
  AdaptiveGainParams arm_gain{3.0, 1.0, 30.0};
  // The hand pose the law uses: the tracked one carried to the command's time
  // by the arm and head joint readings since the image's capture
  // (hand_prediction.hpp); false uses the tracked pose as it is.
  bool predict_hand = true;
  bool control_rotation_z = false; // the 6th feature (rotation about the vertical)
  bool joint_limit_avoidance = true;
  // Stage 2 uses the object pose seen (averaged over open_loop_object_frames)
  // before the hand comes near, carried along the head's motion by the nominal
  // head model, instead of the tracker's
  // later poses, which the hand occludes and drags. The object is static
  // (the base has stopped); false follows the tracker throughout.
  bool latch_object = true;
  // Follow mode (latch_object false): stage 2 servos to the object the
  // tracker sees, followed in the torso frame (object_follow.hpp): a pose
  // further from the followed one than follow_gate_translation +
  // follow_max_speed x (time since the last accepted image), or
  // follow_gate_rotation + follow_max_angular_speed x that time, contradicts
  // it and holds the arm (HOLD) instead of moving it; follow_reanchor_images
  // contradicting poses in a row that agree among themselves start the
  // followed pose afresh (a box knocked faster than the bound). Accepted poses
  // are low-pass filtered with follow_filter_time. The pre-grasp waypoints and
  // the grasp pose follow it; when the followed object leaves the arm's reach
  // (the IK of reach_tolerance, checked each time it has moved
  // follow_reach_check_distance since the last check), BASE_APPROACH again, at
  // most follow_max_reapproaches times in a grasp.
  double follow_filter_time = 0.15;       // s (0: unfiltered)
  double follow_gate_translation = 0.012; // m
  double follow_gate_rotation = 0.15;     // rad
  double follow_max_speed = 0.15;         // m/s (the simulator pushes at 0.10 m/s)
  double follow_max_angular_speed = 2.0;  // rad/s (a push off the box's centre turns it)
  int follow_reanchor_images = 5;
  double follow_reach_check_distance = 0.005;  // m
  int follow_max_reapproaches = 2;
  // A re-approach first retreats, the base still: the hand up by this (m),
  // then the arm to the carry posture (every joint within
  // follow_retreat_carry_tolerance, rad), each move for at most
  // follow_retreat_time (s); then stage 1 drives.
  double follow_retreat_height = 0.08;
  double follow_retreat_carry_tolerance = 0.1;
  double follow_retreat_time = 3.0;
  // m: in ARM_SERVO's descent, a hand this far across the approach axis (h*
  // x, y) from the followed object's grasp pose (the box moved under it)
  // starts the descent again from approach_height above the grasp pose: the
  // hand lifts off the box instead of dragging it along at its top.
  double follow_redescent_error = 0.01;
  JointLimitAvoidanceOptions avoidance;  // file keys avoidance_rho, _rho1, _lambda_tune, _e0, _min_projection
  double arm_max_speed = 0.8;      // rad/s per joint, direction kept (Pepper's arm: 7-9 rad/s; 0.4 held the elbow back in ARM_PREPARE)
  // m: pre-grasp reached, descend (a hand further off catches the top's
  // edge): the error across the approach axis (h* x, y) and the tilt below
  // settle_rotation; the rest of the height error is taken in the descent.
  double approach_tolerance = 0.004;
  double arm_tolerance_translation = 0.001;  // m (reference code: 1 mm)
  double arm_tolerance_rotation = 0.0175;    // rad (1 deg)
  int arm_converged_cycles = 3;
  double descent_progress = 0.0005;  // m: in the descent (also the open loop's), nearer by this counts as progress
  double settle_time = 10.0;       // s in descent after which the looser bounds below are accepted
  double settle_translation = 0.004;  // m
  double settle_rotation = 0.07;      // rad (4 deg)
  double stall_time = 2.0;            // s without progress in the open loop's descent, resting on the object: grasp (PBVS: contact_time)
  double stall_translation = 0.012;   // m: ... if the hand is this close (and above the target)
  // PBVS: contact_time without progress in the descent, above the target and
  // within stall_translation: the palm rests on the object's top (the
  // trackers place the target a few mm low: the simulator's truth puts the
  // hand 0.2 mm from the grasp height while the servo measures 2-3 mm). The
  // height is then left to the contact (no pushing down, which dragged the
  // hand 3-4 mm sideways and tilted it in 2 s) while the law aligns the hand
  // across the approach axis and in tilt: GRASP once that is within the arm
  // tolerances, or after contact_settle_time.
  double contact_time = 0.4;          // s
  double contact_settle_time = 1.5;   // s
  // Both stall rules of stage 2 (the contact above, the Approach's below)
  // read "no progress" only when the law commanded clearly more than it got:
  // the window without progress is at least stall_margin times the time the
  // law's exponential decay, at the gain in force (scaled by the saturation),
  // takes to make the progress that counts. At the servo's schedule that time
  // is a few hundredths of a second (the windows stay contact_time and
  // approach_stall_time); at the paper's lambda of 0.06 and 12 mm of error the
  // hand descends 0.7 mm/s, and the contact window stretches to about 2 s
  // instead of reading the slow descent as the palm resting on the box.
  double stall_margin = 3.0;
  // PBVS Approach without progress: the error across the approach axis not
  // approach_progress smaller than its best for approach_stall_time (a joint
  // held in the joint-limit avoidance's zone, the arm at its reach). Follow
  // mode goes back to BASE_APPROACH (the re-approach, within
  // follow_max_reapproaches) when the followed object has moved since the
  // plan's look by more than base_tolerance_translation; otherwise nothing
  // can be gained (stage 1 would stand the base where it stands): FAILED.
  double approach_progress = 0.001;   // m
  double approach_stall_time = 3.0;   // s
  double joint_danger_margin = 0.005; // rad from a limit: safe stop
  double arm_timeout = 60;          // s

  // GRASP and LIFT.
  double grasp_close_time = 1.0;   // s after the close order before checking (the simulated hand closes in 0.8 s)
  double hand_closed_empty = 0.08; // RHand below this after closing: nothing in the hand
  double lift_height = 0.08;       // m
  double lift_speed = 0.06;        // m/s
  double lift_hold = 2.2;          // s held still at the top before DONE (the simulator's success: 5 cm up for 2 s)
  double grasp_timeout = 5, lift_timeout = 12;

  // Open-loop baseline.
  int open_loop_object_frames = 5; // object poses averaged for the one look (and the latch)
  double open_loop_grasp_tolerance = 0.002;  // m: the nominal hand this near the grasp pose: close the hand

  // Teach.
  double teach_timeout = 3.0;      // s a TEACH waits for an image in which both trackers track
  double teach_pair_bound = 0.001; // s: a teach's hand and object poses come from one image

  std::string grasp_offset_file;   // models/grasp_offset.yaml
  ServoMode mode = ServoMode::Pbvs;  // file: "pbvs" | "open-loop"

  void validate() const;  // throws std::invalid_argument
  ObjectFollowOptions follow_options() const;  // the follow_* settings
};

// Defaults overridden by the file's keys; throws vsgrasp::ConfigError.
ServoConfig load_servo_config(const std::string& path, ServoConfig defaults = {});

}  // namespace vsgrasp::servo
