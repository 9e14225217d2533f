#include "vsgrasp/sim_app/grasp_monitor.hpp"

namespace vsgrasp::sim {

void GraspMonitor::update(const Eigen::Isometry3d& wMo, double box_height, double table_top, bool on_table_area,
                          double dt) {
  // Bottom of the box: its lowest corner would do for a tilted box, the
  // centre minus half its height is what matters for an upright one.
  const double up = wMo.linear()(2, 2);  // cos of the tilt of the long axis
  lift_now_ = wMo.translation().z() - box_height / 2 - table_top;
  if (outcome_ == Outcome::Success || outcome_ == Outcome::Knocked) return;
  const bool lifted = lift_now_ >= lift_;
  if (lifted) {
    held_ += dt;
    outcome_ = held_ >= hold_ ? Outcome::Success : Outcome::Lifting;
    return;
  }
  held_ = 0;
  if (wMo.translation().z() < table_top - 0.05 || (!on_table_area && lift_now_ < 0.0) || (lift_now_ < 0.02 && up < 0.7)) {
    outcome_ = Outcome::Knocked;  // fell off the table or toppled over
    return;
  }
  if (outcome_ == Outcome::Lifting) outcome_ = Outcome::Dropped;
}

}  // namespace vsgrasp::sim
