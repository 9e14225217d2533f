#include "vsgrasp/trials/csv_writer.hpp"

#include <cmath>
#include <cstdio>

namespace vsgrasp::trials {

const std::vector<std::string> kStageColumns = {"ACQUIRE", "BASE_APPROACH", "ARM_PREPARE", "ARM_SERVO",
                                                "GRASP",   "LIFT",          "HOLD"};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void write_trials_csv(std::ostream& os, const std::vector<TrialRecord>& records) {
  os << "trial,group,mode,seed,gain_override,gain_l0,gain_linf,gain_l0_slope,success,reached_grasp,"
        "time_to_grasp_s,total_time_s,final_error_mm,final_error_deg,min_joint_limit_margin_deg,final_state,"
        "sim_outcome,box_lift_mm,timed_out,harness_error,failure_category,failure_cause";
  for (const auto& s : kStageColumns) os << ",time_" << s << "_s";
  os << ",holds,stale_commands,stale_vision_commands,stale_by_state,late_commands,watchdog_stops,real_time_factor";
  os << ",wall_s,reset_wall_s";
  os << ",push_time_s,push_hand_distance_m,push_dx_m,push_dy_m,push_onset_s,light_drop_time_s,occluder_time_s";
  os << ",object_error_n,object_error_median_mm,object_error_p95_mm,object_not_tracking";
  os << ",lost_pose_commands_base,lost_pose_commands_arm,contradicted_holds,lockstep_timeouts";
  os << "\n";
  for (const auto& r : records) {
    const bool g = r.spec.override_gain;
    os << r.spec.index << "," << csv_field(r.spec.group) << "," << r.spec.mode << "," << r.spec.seed << ","
       << (g ? 1 : 0) << "," << (g ? csv_number(r.spec.arm_gain.l0) : "") << ","
       << (g ? csv_number(r.spec.arm_gain.linf) : "") << "," << (g ? csv_number(r.spec.arm_gain.l0_slope) : "")
       << "," << (r.success ? 1 : 0) << "," << (r.reached_grasp ? 1 : 0) << "," << csv_number(r.time_to_grasp)
       << "," << csv_number(r.total_time) << "," << csv_number(r.final_error_translation * 1e3) << ","
       << csv_number(r.final_error_rotation * 180.0 / M_PI) << ","
       << csv_number(r.min_joint_limit_margin * 180.0 / M_PI) << "," << csv_field(r.final_state) << ","
       << outcome_name(r.sim_outcome) << "," << csv_number(r.box_lift * 1e3) << "," << (r.timed_out ? 1 : 0) << ","
       << (r.harness_error ? 1 : 0) << "," << csv_field(r.success ? "" : failure_category(r.failure_cause)) << ","
       << csv_field(r.failure_cause);
    for (const auto& s : kStageColumns) os << "," << csv_number(stage_seconds(r, s));
    os << "," << r.holds << "," << r.stale_commands << "," << stale_in_vision_states(r) << ","
       << csv_field(format_stale_by_state(r)) << "," << r.late_commands << "," << r.watchdog_stops << ","
       << csv_number(r.real_time_factor);
    os << "," << csv_number(r.wall_seconds) << "," << csv_number(r.reset_wall_seconds);
    const TrialDisturbances& d = r.disturbances;
    for (double v : {d.push_time, d.push_hand_distance, d.push_dx, d.push_dy, d.push_onset, d.light_drop_time,
                     d.occluder_time})
      os << "," << csv_number(v);
    os << "," << r.object_errors.size() << "," << csv_number(percentile_of(r.object_errors, 0.5) * 1e3) << ","
       << csv_number(percentile_of(r.object_errors, 0.95) * 1e3) << "," << r.object_not_tracking;
    os << "," << r.lost_pose_commands_base << "," << r.lost_pose_commands_arm << "," << r.contradicted_holds << ","
       << r.lockstep_timeouts;
    os << "\n";
  }
}

void write_cycles_csv(std::ostream& os, const TrialRecord& r) {
  os << "t_s,state,ex_m,ey_m,ez_m,etux_rad,etuy_rad,etuz_rad,error_translation_m,error_rotation_rad,gain";
  for (const char* j : kArmJointNames) os << ",v_" << j;
  os << "\n";
  for (const auto& c : r.cycles) {
    os << csv_number(c.t) << "," << static_cast<int>(c.state);
    for (double e : c.error) os << "," << csv_number(e);
    os << "," << csv_number(c.error_translation) << "," << csv_number(c.error_rotation) << "," << csv_number(c.gain);
    for (double v : c.arm_velocity) os << "," << csv_number(v);
    os << "\n";
  }
}

void write_objects_csv(std::ostream& os, const TrialRecord& r) {
  os << "t_s,state,error_mm,rot_deg,ex_mm,ey_mm,ez_mm,hand_distance_m,nfeatures,projection_error_deg,reason\n";
  for (const auto& o : r.object_samples)
    os << csv_number(o.t) << "," << static_cast<int>(o.status) << "," << csv_number(o.error * 1e3) << ","
       << csv_number(o.rotation_error * 180.0 / M_PI) << "," << csv_number(o.error_xyz[0] * 1e3) << ","
       << csv_number(o.error_xyz[1] * 1e3) << "," << csv_number(o.error_xyz[2] * 1e3) << ","
       << csv_number(o.hand_distance) << "," << o.nfeatures << ","
       << csv_number(o.projection_error) << "," << csv_field(o.reason) << "\n";
}

}  // namespace vsgrasp::trials
