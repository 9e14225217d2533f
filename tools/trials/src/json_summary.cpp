#include "vsgrasp/trials/json_summary.hpp"

#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/trials/job.hpp"

namespace vsgrasp::trials {

namespace {

using report::Json;

Json gain_json(const Gain& g) { return Json::array({g.l0, g.linf, g.l0_slope}); }

Json mean_median(const Stats& s) { return {{"n", s.n}, {"mean", s.mean}, {"median", s.median}}; }

Json group_json(const GroupSummary& g) {
  Json j;
  j["group"] = g.group;
  j["mode"] = g.mode;
  j["arm_gain"] = g.override_gain ? gain_json(g.arm_gain) : Json(nullptr);
  if (g.sweep) j["linf"] = g.linf;
  j["n"] = g.n;
  j["successes"] = g.successes;
  j["success_rate"] = g.success_rate;
  j["reached_grasp"] = g.reached_grasp;
  j["harness_errors"] = g.harness_errors;
  j["time_to_grasp"] = mean_median(g.time_to_grasp);
  j["final_error"] = {{"n", g.final_error_mm.n},
                      {"mean_mm", g.final_error_mm.mean},
                      {"mean_deg", g.final_error_deg.mean},
                      {"median_mm", g.final_error_mm.median},
                      {"median_deg", g.final_error_deg.median}};
  j["convergence_time"] = mean_median(g.convergence_time);
  j["total_time"] = mean_median(g.total_time);
  j["failure_causes"] = Json::object();
  for (const auto& [cause, count] : g.failure_causes) j["failure_causes"][cause] = count;
  return j;
}

}  // namespace

void write_summary_json(std::ostream& os, const TrialsOptions& o, const std::vector<GroupSummary>& groups,
                        const CampaignInfo& info) {
  Json c;
  c["trials"] = o.trials;
  c["seed"] = o.seed;
  c["mode"] = o.mode;
  c["profile"] = o.profile;
  c["start"] = o.start.empty() ? o.profile : o.start;
  c["disturb"] = o.disturb;
  c["servo_config"] = o.servo_config;
  c["compare_open_loop"] = o.compare_open_loop;
  c["jobs"] = o.jobs;
  c["arm_gain"] = o.gain ? gain_json(*o.gain) : Json(nullptr);
  c["base_gain"] = gain_json(o.base_gain);
  c["sweep_linf"] = o.sweep_linf;
  c["sweep_only"] = o.sweep_only;
  c["image_format"] = o.relay ? "bgr" : o.image_format;
  c["hand_plate"] = o.hand_plate.empty() ? "roundel" : o.hand_plate;
  c["hand_detector"] = hand_detector_for(o.hand_plate, o.hand_detector);
  c["latency"] = o.latency;
  c["timeout_per_trial_s"] = o.timeout_per_trial;
  c["verdict_grace_s"] = o.verdict_grace;
  c["keep_logs"] = o.keep_logs;
  c["simulator"] = o.realtime ? "realtime" : "lockstep";
  c["relay"] = o.relay;
  c["faults"] = o.faults;
  c["fault_seed"] = o.fault_seed;
  c["success_criterion"] = "SIM_STATUS.grasp_outcome == OUTCOME_SUCCESS (box lifted 5 cm and held 2 s)";
  Json j;
  j["configuration"] = c;
  j["campaign"] = {{"planned", info.planned},
                   {"completed", info.completed},
                   {"interrupted", info.interrupted},
                   {"wall_seconds", info.wall_seconds},
                   {"started", info.started}};
  j["modes"] = Json::object();
  j["sweep"] = Json::array();
  for (const auto& g : groups) {
    if (g.sweep) j["sweep"].push_back(group_json(g));
    else j["modes"][g.mode] = group_json(g);
  }
  report::write_json(os, j);
}

}  // namespace vsgrasp::trials
