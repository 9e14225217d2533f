#pragma once
// The simulator's grasp criterion: the box lifted 5 cm or more above the
// table and held there for 2 s is a success; lifted then fallen back is a
// drop; off the table or toppled is knocked over.
#include <Eigen/Geometry>
#include <cstdint>

namespace vsgrasp::sim {

class GraspMonitor {
 public:
  enum class Outcome : int8_t { None = 0, Lifting = 1, Success = 2, Dropped = 3, Knocked = 4 };
  GraspMonitor(double lift_threshold = 0.05, double hold_time = 2.0) : lift_(lift_threshold), hold_(hold_time) {}

  void reset() {
    outcome_ = Outcome::None;
    held_ = 0;
    lift_now_ = 0;
  }
  // box pose (centre), its height, the table top height; dt since the last call.
  void update(const Eigen::Isometry3d& wMo, double box_height, double table_top, bool on_table_area, double dt);
  Outcome outcome() const { return outcome_; }
  double lift() const { return lift_now_; }
  double hold_time() const { return held_; }

 private:
  double lift_, hold_;
  Outcome outcome_ = Outcome::None;
  double held_ = 0, lift_now_ = 0;
};

}  // namespace vsgrasp::sim
