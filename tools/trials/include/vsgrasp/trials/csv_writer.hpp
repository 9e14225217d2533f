#pragma once
// trials.csv (one row per trial) and the per-cycle CSV of one trial.
#include <ostream>
#include <string>
#include <vector>

#include "vsgrasp/trials/trial_record.hpp"

namespace vsgrasp::trials {

// The states whose times get a column of their own in trials.csv.
extern const std::vector<std::string> kStageColumns;

// RFC 4180 field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& s);
// A number as CSV ("" for NaN).
std::string csv_number(double v);

void write_trials_csv(std::ostream& os, const std::vector<TrialRecord>& records);
// t, state, error[6], |t|, |theta u|, gain, the 5 arm joint velocities.
void write_cycles_csv(std::ostream& os, const TrialRecord& record);
// objects/trial<K>.csv: one row per OBJECT_POSE of ARM_SERVO (ObjectSample):
// t_s,state,error_mm,rot_deg,ex_mm,ey_mm,ez_mm (camera frame),hand_distance_m,nfeatures,projection_error_deg,reason
// (state: tracked_pose_t STATUS_*; error_mm and rot_deg empty unless TRACKING
// against a truth).
void write_objects_csv(std::ostream& os, const TrialRecord& record);

}  // namespace vsgrasp::trials
