#include "vsgrasp/trials/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vsgrasp::trials {

Stats stats_of(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  const std::size_t h = v.size() / 2;
  s.median = v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

std::string object_error_line(const GroupSummary& g) {
  if (g.object_errors_mm.empty() && g.object_not_tracking == 0) return "";
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "object pose during ARM_SERVO (OBJECT_POSE against SIM_TRUTH): median %.1f mm, 95th percentile %.1f mm "
                "over %zu TRACKING images (%d not TRACKING)",
                percentile_of(g.object_errors_mm, 0.5), percentile_of(g.object_errors_mm, 0.95), g.object_errors_mm.size(),
                g.object_not_tracking);
  return buf;
}

std::string pose_safety_line(const GroupSummary& g) {
  return "commands computed from a LOST object pose: " + std::to_string(g.lost_pose_commands_base) +
         " in BASE_APPROACH, " + std::to_string(g.lost_pose_commands_arm) + " in ARM_SERVO (the latched mode does not "
         "use the live pose there); " + std::to_string(g.contradicted_holds) +
         " HOLD cycles on an object pose that contradicted the followed one";
}

std::vector<GroupSummary> summarise(const std::vector<TrialRecord>& records) {
  std::vector<GroupSummary> out;
  std::vector<std::string> order;
  for (const auto& r : records)
    if (std::find(order.begin(), order.end(), r.spec.group) == order.end()) order.push_back(r.spec.group);
  for (const auto& g : order) {
    GroupSummary s;
    s.group = g;
    std::vector<double> ttg, emm, edeg, conv, total;
    for (const auto& r : records) {
      if (r.spec.group != g) continue;
      s.mode = r.spec.mode;
      s.sweep = r.spec.sweep;
      if (r.spec.sweep) s.linf = r.spec.linf;
      s.override_gain = r.spec.override_gain;
      s.arm_gain = r.spec.arm_gain;
      if (r.harness_error) {
        ++s.harness_errors;
        continue;
      }
      ++s.n;
      if (r.success) ++s.successes;
      else s.failure_causes[failure_category(r.failure_cause)]++;
      total.push_back(r.total_time);
      for (double e : r.object_errors) s.object_errors_mm.push_back(e * 1e3);
      s.object_not_tracking += r.object_not_tracking;
      s.lost_pose_commands_base += r.lost_pose_commands_base;
      s.lost_pose_commands_arm += r.lost_pose_commands_arm;
      s.contradicted_holds += r.contradicted_holds;
      if (r.reached_grasp) {
        ++s.reached_grasp;
        ttg.push_back(r.time_to_grasp);
        emm.push_back(r.final_error_translation * 1e3);
        edeg.push_back(r.final_error_rotation * 180.0 / M_PI);
        conv.push_back(stage_seconds(r, "ARM_SERVO"));
      }
    }
    s.success_rate = s.n > 0 ? static_cast<double>(s.successes) / s.n : kNaN;
    s.time_to_grasp = stats_of(ttg);
    s.final_error_mm = stats_of(emm);
    s.final_error_deg = stats_of(edeg);
    s.convergence_time = stats_of(conv);
    s.total_time = stats_of(total);
    out.push_back(s);
  }
  return out;
}

}  // namespace vsgrasp::trials
