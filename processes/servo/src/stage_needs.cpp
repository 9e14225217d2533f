#include "vsgrasp/servo/stage_needs.hpp"

#include <cstdlib>
#include <stdexcept>

#include "text.hpp"

namespace vsgrasp::servo {

StageNeeds stage_needs(State s, ServoMode mode, Phase phase) {
  const Modes m = mode == ServoMode::OpenLoop ? Modes::OpenLoop : Modes::Pbvs;
  for (const StageNeedsRow& r : needs_table::kRows)
    if (r.state == s && (r.modes == Modes::Both || r.modes == m) && r.phase == phase) return r.needs;
  throw std::logic_error(std::string("stage_needs: no row for ") + state_name(s) + " (" + mode_name(mode) + ", " +
                         phase_name(phase) + ")");
}

std::string pose_problem(const PoseInput& p, const char* what, int64_t now, double stale_bound) {
  if (!p.received) return std::string("no ") + what + " pose yet";
  if (p.status != tracked_pose_t::STATUS_TRACKING)
    return std::string(what) + " " + (p.status == tracked_pose_t::STATUS_LOST ? "LOST" : "INITIALISING") +
           (p.reason.empty() ? "" : ": " + p.reason);
  const double age = static_cast<double>(now - p.source_utime) * 1e-6;
  if (age > stale_bound) return std::string(what) + " pose stale (" + fixed(age * 1e3, 0) + " ms old)";
  return "";
}

std::string unmet_need(const StageNeeds& needs, const ServoInputs& in, const ServoConfig& config, int64_t now) {
  if (!in.robot.received) return "no robot state yet";
  const double age = static_cast<double>(now - in.robot.utime) * 1e-6;
  if (age > config.stale_bound) return "robot state stale (" + fixed(age * 1e3, 0) + " ms old)";
  const bool object = needs.object == Need::Yes || (needs.object == Need::UnlessLatched && !config.latch_object);
  if (object) {
    const std::string p = pose_problem(in.object, "object", now, config.stale_bound);
    if (!p.empty()) return p;
  }
  if (needs.hand) {
    const std::string p = pose_problem(in.hand, "hand", now, config.stale_bound);
    if (!p.empty()) return p;
  }
  if (needs.same_image) {
    const double skew = static_cast<double>(std::abs(in.object.source_utime - in.hand.source_utime)) * 1e-6;
    if (skew > config.pair_bound)
      return "hand and object poses come from images " + fixed(skew * 1e3, 0) + " ms apart (bound " +
             fixed(config.pair_bound * 1e3, 0) + " ms)";
  }
  return "";
}

}  // namespace vsgrasp::servo
