#pragma once
// What one trial produced: its outcome, times, errors, failure cause, and
// one sample per servo cycle for the plots.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "vsgrasp/trial_result_t.hpp"
#include "vsgrasp/trials/trial_plan.hpp"

namespace vsgrasp::trials {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The arm joints of ARM_COMMAND, in the order of the plots and the CSV.
constexpr std::array<const char*, 5> kArmJointNames = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll",
                                                       "RWristYaw"};

struct CycleSample {
  double t = 0;                    // s since START (servo clock = sim time)
  int8_t state = 0;
  std::array<double, 6> error{};   // t (m), theta u (rad)
  double error_translation = kNaN, error_rotation = kNaN, gain = kNaN;
  std::array<double, 5> arm_velocity{};  // rad/s, kArmJointNames order (0 when not commanded)
};

// One OBJECT_POSE received during ARM_SERVO (objects/trial<K>.csv): its
// image's time, the tracker's status, and for a TRACKING pose its errors
// against SIM_TRUTH at that image (NaN otherwise, or when no truth was near);
// the hand's grasp frame's distance to the box then (the truth's), and what
// the tracker used (features, projection error).
struct ObjectSample {
  double t = 0;                   // s since START, of the image (source_utime)
  int8_t status = 0;              // tracked_pose_t STATUS_*
  double error = kNaN;            // m, translation of cMo against the truth
  std::array<double, 3> error_xyz{kNaN, kNaN, kNaN};  // m, its components in the camera frame (z: depth)
  double rotation_error = kNaN;   // rad
  double hand_distance = kNaN;    // m, |wMh.t - wMo.t| of the truth
  int nfeatures = 0;
  double projection_error = kNaN;  // deg (the object tracker's)
  std::string reason;             // why not TRACKING
};

struct StageTime {
  std::string name;   // servo_status_t state_name
  double seconds = 0;
};

// The disturbances the simulator drew for the trial (--disturb; the
// scenario of its reset, sim/README.md "Disturbances"): scheduled times in
// sim seconds after the reset, NaN when off; the push's onset as SIM_STATUS
// showed it, in seconds since START like the stage times.
struct TrialDisturbances {
  double push_time = kNaN;           // s after the reset (stage 1)
  double push_hand_distance = kNaN;  // m: or when the hand came this near the box (stage 2)
  double push_dx = kNaN, push_dy = kNaN;  // m, world frame
  double push_onset = kNaN;          // s since START, when the box began to be pushed
  double light_drop_time = kNaN;     // s after the reset
  double occluder_time = kNaN;       // s after the reset
};

struct TrialRecord {
  TrialSpec spec;
  bool success = false;         // SIM_STATUS.grasp_outcome == OUTCOME_SUCCESS, nothing else
  bool reached_grasp = false;   // the servo entered GRASP
  double time_to_grasp = kNaN;  // s, START to entering GRASP
  double total_time = kNaN;     // s, START to the outcome
  std::vector<StageTime> stages;  // non-terminal states in order of first visit
  double final_error_translation = kNaN;  // m, last ARM_SERVO cycle before GRASP
  double final_error_rotation = kNaN;     // rad
  double min_joint_limit_margin = kNaN;   // rad, over the trial
  std::string final_state;      // last servo state name
  int8_t sim_outcome = 0;       // last SIM_STATUS.grasp_outcome
  double box_lift = kNaN;       // m, last SIM_STATUS.box_lift
  std::string failure_cause;    // "" on success
  bool timed_out = false;
  bool harness_error = false;   // the trial could not be run properly (process died, no answer)
  // From SIM_STATUS, counted by the simulator's command gates over the trial
  // (command_gate.hpp): moving commands computed from an image older than the
  // stale bound (must be 0), commands refused as older than the watchdog on
  // arrival, watchdog stops. Mean real-time factor (realtime runs: < 1 means
  // the machine could not keep up).
  int64_t stale_commands = 0, late_commands = 0, watchdog_stops = 0;
  double real_time_factor = kNaN;
  // Frames a lockstep simulator stepped past without the controller's answer
  // (SIM_STATUS.lockstep_timeouts over the trial): the trackers or the servo
  // took longer than --lockstep-timeout of wall time, so the trial ran on as
  // a slower machine's would (not 0 = its times depend on the load).
  int64_t lockstep_timeouts = 0;
  // Wall seconds of the trial as the runner saw it: the whole of it (process
  // restarts, resets and the episode), and the reset alone (RESET to the
  // servo's IDLE in the new episode).
  double wall_seconds = kNaN, reset_wall_seconds = kNaN;
  int holds = 0;                // entries into HOLD (the time is stage_seconds(r, "HOLD"))
  // stale_commands by the servo state of the last SERVO_STATUS before the
  // SIM_STATUS that counted them: by arrival order, so a command computed
  // less than the command channel's latency before a transition is counted
  // in the next state (at +150 ms: ACQUIRE's last head commands show up in
  // BASE_APPROACH). Only the states that act on vision (kVisionStates) must
  // never have any: ACQUIRE's head sweep, ARM_PREPARE after its look (the
  // head to the taught angles and the arm along waypoints on the nominal
  // model, the object latched), GRASP and LIFT move without new images.
  std::vector<std::pair<std::string, int64_t>> stale_by_state;
  std::vector<CycleSample> cycles;
  TrialDisturbances disturbances;
  // The object tracker during ARM_SERVO (the hand over the box), against the
  // simulator's truth: OBJECT_POSE's cMo of each TRACKING image against
  // SIM_TRUTH's wMc^-1 wMo nearest that image's capture (within 50 ms),
  // translation error in m; and the OBJECT_POSEs of ARM_SERVO not TRACKING.
  std::vector<double> object_errors;
  int object_not_tracking = 0;
  // Every OBJECT_POSE of ARM_SERVO, TRACKING or not, with its errors.
  std::vector<ObjectSample> object_samples;
  // Commands computed from a LOST object pose: SERVO_STATUS cycles of
  // BASE_APPROACH (stage 1) and of ARM_SERVO (stage 2) with a non-zero
  // command while the OBJECT_POSE of their image (source_utime) was not
  // TRACKING. Stage 1 must have none; stage 2 none in follow mode (the
  // latched mode does not use the live pose there). And the HOLD cycles on an
  // object pose that contradicted the servo's followed one (its HOLD reason).
  int lost_pose_commands_base = 0, lost_pose_commands_arm = 0;
  int contradicted_holds = 0;
};
// Median and 95th percentile (nearest rank) of finite values; NaN when none.
double percentile_of(std::vector<double> v, double q);

// The servo states whose commands are computed from the trackers' poses of
// the cycle: the two PBVS stages.
constexpr std::array<const char*, 2> kVisionStates = {"BASE_APPROACH", "ARM_SERVO"};
// kVisionStates' counts in a "STATE:n;STATE:n" list (format_stale_by_state).
int64_t stale_in_vision_states(const std::string& stale_by_state);
// stale_commands counted in kVisionStates.
int64_t stale_in_vision_states(const TrialRecord& r);
// "ACQUIRE:3;LIFT:1" ("" when none).
std::string format_stale_by_state(const TrialRecord& r);

// Seconds spent in the state `name` (0 if never visited).
double stage_seconds(const TrialRecord& r, const std::string& name);
// A failure cause with its numbers replaced by '#', so that causes can be counted.
std::string failure_category(const std::string& cause);
// OUTCOME_* as text ("NONE", "LIFTING", "SUCCESS", "DROPPED", "KNOCKED").
std::string outcome_name(int8_t outcome);
// The TRIAL_RESULT message of a record (gain NaN when the servo's own was used).
trial_result_t to_trial_result(const TrialRecord& r, int64_t utime);

}  // namespace vsgrasp::trials
