#pragma once
// Shared set-ups of the simulator tests.
#include <cmath>

#include "support/test_support.hpp"
#include "vsgrasp/robot_model/inverse_kinematics.hpp"
#include "vsgrasp/sim/scenario.hpp"

namespace vsgrasp::test {

inline std::shared_ptr<const RobotModel> pepper_model() {
  static auto m = RobotModel::load(source_path("models/pepper.urdf"));
  return m;
}

// Arm joints that put the grasp frame (r_gripper) at the top centre of a box
// standing at (x, y) on the table, hand level (z up), with the robot at the
// world origin. Returns the joints and writes the hand's yaw (the box's yaw
// for a square grasp) to *yaw.
inline std::map<std::string, double> grasp_pose_over_box(const sim::Scenario& s, double x, double y, double* yaw,
                                                         double z_above_top = 0.0) {
  const RobotModel& m = *pepper_model();
  const KinematicChain arm = m.chain("odom", "r_gripper");
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(x, y, s.table_height + s.box_size[2] + z_above_top);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(arm.dof()));
  // Base joints first in the chain: keep them at zero with tiny steps.
  const auto names = arm.joint_names();
  IkOptions o;
  o.weights << 1, 1, 1, 0.3, 0.3, 0.0;  // hand level; yaw free
  // Freeze the base by clamping: the chain's base joints are bounded to 0 below.
  KinematicChain torso_arm = m.chain("torso", "r_gripper");
  const Eigen::Isometry3d wMt = m.chain("odom", "torso").fk(Eigen::VectorXd::Zero(3));
  Eigen::VectorXd qa(5);
  qa << 0.3, -0.3, 0.0, 0.5, 0.0;
  const IkResult r = solve_ik(torso_arm, wMt.inverse() * target, qa, o);
  const Eigen::Isometry3d reached = wMt * torso_arm.fk(r.q);
  if (yaw) *yaw = std::atan2(reached.linear()(1, 0), reached.linear()(0, 0));
  std::map<std::string, double> out;
  for (std::size_t i = 0; i < torso_arm.dof(); ++i) out[torso_arm.joint_names()[i]] = r.q[static_cast<Eigen::Index>(i)];
  (void)names;
  (void)q0;
  return out;
}

}  // namespace vsgrasp::test
