#pragma once
// Bookkeeping of one trial from the message stream, without LCM: feed it the
// SERVO_STATUS and SIM_STATUS messages in the order they arrive and it says
// when the trial is over and what it gave.
//
//  - start(t): START was sent at sim time t. Statuses still IDLE are from
//    before START and ignored; the first other status starts the clock.
//  - Stage times: sim time between the servo's transitions, per state name.
//  - Time to grasp: START to the first status in GRASP. Final errors: the
//    last ARM_SERVO cycle before GRASP.
//  - Success only by the simulator: SIM_STATUS.grasp_outcome == SUCCESS
//    (at any time). After the servo's DONE the simulator gets `verdict_grace`
//    sim seconds to say SUCCESS. FAILED / STOPPED end the trial with the
//    servo's failure_reason; KNOCKED / DROPPED end it at once; so does
//    `timeout` sim seconds (SIM_STATUS.utime) after START, and a status of
//    another servo run (boot_utime changed: "servo restarted during STATE").
#include <cstdint>
#include <deque>
#include <string>

#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/sim_truth_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/trials/trial_record.hpp"

namespace vsgrasp::trials {

struct RecorderLimits {
  double timeout_s = 120.0;
  double verdict_grace_s = 4.0;
};

class TrialRecorder {
 public:
  enum class Phase { NotStarted, Running, AwaitingVerdict, Finished };

  TrialRecorder(TrialSpec spec, RecorderLimits limits);

  void start(int64_t sim_utime);
  // The simulator's counters at START: the record keeps what the trial added
  // (without it, the first SIM_STATUS after START is the baseline).
  void set_sim_baseline(const sim_status_t& m);
  void on_servo_status(const servo_status_t& m);
  void on_sim_status(const sim_status_t& m);
  // The object error during ARM_SERVO (TrialRecord::object_errors): the
  // truths kept a few frames back, each OBJECT_POSE of ARM_SERVO compared.
  void on_sim_truth(const sim_truth_t& m);
  void on_object_pose(const tracked_pose_t& m);
  // Ends the trial because the harness failed (a process died, silence...).
  void abort(const std::string& cause);
  // The wall seconds the reset before START took (TrialRecord::reset_wall_seconds).
  void set_reset_wall_seconds(double s) { record_.reset_wall_seconds = s; }
  // What the reset asked the simulator to disturb (the onset is found in SIM_STATUS).
  void set_disturbances(const TrialDisturbances& d) { record_.disturbances = d; }

  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::Finished; }
  const TrialRecord& record() const { return record_; }

 private:
  void close_stage(int64_t utime);
  void finish(int64_t utime, const std::string& cause);
  double since_start(int64_t utime) const;

  RecorderLimits limits_;
  TrialRecord record_;
  Phase phase_ = Phase::NotStarted;
  int64_t start_sim_ = 0;        // START sent
  int64_t start_utime_ = 0;      // first non-IDLE status (0 before)
  int64_t last_sim_ = 0, last_servo_ = 0;
  int64_t boot_utime_ = 0;       // SERVO_STATUS.boot_utime of the run that took START
  int64_t verdict_deadline_ = 0, terminal_utime_ = 0;
  bool servo_started_ = false, stage_open_ = false;
  int8_t state_ = 0;
  std::string state_name_;
  int64_t state_entry_ = 0;
  bool have_baseline_ = false;
  int64_t base_stale_ = 0, base_late_ = 0, base_watchdog_ = 0, base_lockstep_ = 0;
  double rtf_sum_ = 0;
  int rtf_n_ = 0;
  std::deque<sim_truth_t> truths_;
  std::deque<std::pair<int64_t, int8_t>> object_status_;  // (source_utime, status) of the last OBJECT_POSEs
};

}  // namespace vsgrasp::trials
