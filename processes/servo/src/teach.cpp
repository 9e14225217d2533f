#include "teach.hpp"

#include <cstdlib>
#include <stdexcept>

#include "text.hpp"
#include "vsgrasp/servo/stage_needs.hpp"

namespace vsgrasp::servo {

void run_teach(TeachState& t, const ServoInputs& in, const ServoConfig& config, std::optional<GraspOffset>* offset,
               int64_t now) {
  const std::string po = pose_problem(in.object, "object", now, config.stale_bound);
  const std::string ph = pose_problem(in.hand, "hand", now, config.stale_bound);
  const double skew = static_cast<double>(std::abs(in.object.source_utime - in.hand.source_utime)) * 1e-6;
  if (!po.empty() || !ph.empty() || !in.robot.received || skew > config.teach_pair_bound) {
    if (static_cast<double>(now - t.since) * 1e-6 > config.teach_timeout) {
      t.pending = false;
      t.result = "teach failed: " + (!po.empty()               ? po
                                     : !ph.empty()             ? ph
                                     : !in.robot.received      ? std::string("no robot state")
                                                               : std::string("hand and object poses not from the same image"));
    }
    return;
  }
  GraspOffset g;
  g.oMh_star = in.object.M.inverse() * in.hand.M;
  g.cMdBox = in.object.M;
  g.head_yaw = in.robot.head[0];
  g.head_pitch = in.robot.head[1];
  g.symmetry_order = *offset ? (*offset)->symmetry_order : 0;
  g.arm_taught.assign(in.robot.arm.data(), in.robot.arm.data() + 5);
  g.taught = "teach mode, image utime " + std::to_string(in.object.source_utime);
  t.pending = false;
  try {
    if (t.file.empty()) throw std::runtime_error("no teach file given and no grasp_offset_file configured");
    save_grasp_offset(g, t.file);
    *offset = g;
    t.result = "taught oMh* |t| " + fixed(g.oMh_star.getTranslationVector().frobeniusNorm() * 1e3, 1) +
               " mm, saved to " + t.file;
  } catch (const std::exception& e) {
    t.result = std::string("teach failed: ") + e.what();
  }
}

}  // namespace vsgrasp::servo
