#pragma once
// Every tunable of the servo, with the defaults of the paper's reference code
// where it has one. A YAML file (processes/servo/servo.yaml is the shipped
// one) overrides any subset; unknown keys and bad values are errors that name
// the file, line and key.
#include <string>

#include "vsgrasp/servo/adaptive_gain.hpp"
#include "vsgrasp/servo/joint_limit_avoidance.hpp"

namespace vsgrasp::servo {

struct ServoConfig {
  // Inputs.
  double stale_bound = 0.2;        // s: an input older than this is stale
  double pair_bound = 0.1;         // s: hand and object poses further apart than this are not used together
  double hold_timeout = 10.0;      // s in HOLD before giving up (the object tracker re-detects within it)

  // ACQUIRE.
  int acquire_frames = 3;          // consecutive TRACKING object poses
  double search_pitch = -0.05;     // rad
  double search_yaw_min = -1.0, search_yaw_max = 0.6;  // rad
  double search_head_speed = 0.3;  // rad/s
  int search_sweeps_before_base = 2;
  double search_base_wz = 0.3;     // rad/s
  double acquire_timeout = 40;     // s

  // Stage 1 (BASE_APPROACH).
  AdaptiveGainParams base_gain{0.6, 0.07, 3.0};
  bool base_single_dof = false;
  double base_max_linear = 0.15;   // m/s (Pepper: 0.35 default, 0.55 max; slower keeps the tracker on)
  double base_max_angular = 0.25;  // rad/s
  double base_tolerance_translation = 0.01;  // m
  double base_tolerance_rotation = 0.035;    // rad (2 deg)
  int base_converged_cycles = 3;
  // While the base drives, the arm is carried with the hand here (base frame,
  // m, palm down): above the object's top (the open fingers point forward at
  // palm height), 10 cm right of where the object will be (outside the
  // camera's lines of sight to it); the rest pose's hanging arm would catch the table.
  double carry_hand[3] = {0.16, -0.32, 0.90};
  double head_track_gain = 1.5;    // 1/s, head pointing at the object
  double head_max_speed = 0.3;     // rad/s (at 15 fps: 20 mrad, 12 px per frame at most)
  double head_dead_band = 0.08;    // rad: the head stays still while the target is this close to the optical axis
  double base_timeout = 40;        // s

  // ARM_PREPARE.
  double approach_height = 0.07;   // m above the grasp pose, along h* z
  double prepare_joint_gain = 1.5; // 1/s (joint moves: the carry posture)
  double cartesian_gain = 1.5;     // 1/s (hand moves of the nominal model)
  double cartesian_speed = 0.08;   // m/s
  double cartesian_tolerance = 0.01; // m: waypoint reached
  double approach_back = 0.05;     // m: the rise waypoint stops this far short of the pre-grasp pose
  double prepare_tolerance = 0.03; // rad
  double head_tolerance = 0.02;    // rad
  double prepare_timeout = 20;     // s

  // Stage 2 (ARM_SERVO).
  AdaptiveGainParams arm_gain{0.6, 0.1, 3.0};
  bool control_rotation_z = false; // the 6th feature (rotation about the vertical)
  bool joint_limit_avoidance = true;
  // Stage 2 uses the object pose seen (averaged over open_loop_object_frames)
  // before the hand comes near, carried along the head's motion by the nominal
  // head model, instead of the tracker's
  // later poses, which the hand occludes and drags. The object is static
  // (the base has stopped); false follows the tracker throughout.
  bool latch_object = true;
  JointLimitAvoidanceOptions avoidance;
  double arm_max_speed = 0.4;      // rad/s per joint, direction kept
  double approach_tolerance = 0.004; // m: pre-grasp reached, descend (a hand further off catches the top's edge)
  double arm_tolerance_translation = 0.001;  // m (reference code: 1 mm)
  double arm_tolerance_rotation = 0.0175;    // rad (1 deg)
  int arm_converged_cycles = 3;
  double settle_time = 10.0;       // s in descent after which the looser bounds below are accepted
  double settle_translation = 0.004;  // m
  double settle_rotation = 0.07;      // rad (4 deg)
  double stall_time = 2.0;            // s without progress in descent, resting on the object: grasp
  double stall_translation = 0.012;   // m: ... if the hand is this close (and above the target)
  double joint_danger_margin = 0.005; // rad from a limit: safe stop
  double arm_timeout = 60;          // s

  // GRASP and LIFT.
  double grasp_close_time = 1.5;   // s after the close order before checking
  double hand_closed_empty = 0.08; // RHand below this after closing: nothing in the hand
  double lift_height = 0.08;       // m
  double lift_speed = 0.04;        // m/s
  double lift_hold = 2.5;          // s held still at the top before DONE
  double grasp_timeout = 5, lift_timeout = 12;

  // Open-loop baseline.
  int open_loop_object_frames = 5; // object poses averaged for the one look (and the latch)

  std::string grasp_offset_file;   // models/grasp_offset.yaml
  std::string mode = "pbvs";       // "pbvs" | "open-loop"

  void validate() const;  // throws std::invalid_argument
};

// Defaults overridden by the file's keys; throws vsgrasp::ConfigError.
ServoConfig load_servo_config(const std::string& path, ServoConfig defaults = {});

}  // namespace vsgrasp::servo
