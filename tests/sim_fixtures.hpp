#pragma once
// Shared set-ups of the simulator tests.
#include <cmath>

#include "support/test_support.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/robot_model/inverse_kinematics.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_scenario/scenario.hpp"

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

// The default lab with the robot placed so that the box is 0.28 m ahead and
// 0.22 m right of its torso, the hand z_above_top over the box's top (the
// grasp posture of grasp_pose_over_box), the box turned to the hand's yaw.
inline sim::Scenario hand_over_box(double z_above_top) {
  sim::Scenario s;
  s.robot_x = s.box_x - 0.28;
  s.robot_y = s.box_y + 0.22;
  double yaw = 0;
  s.start_joints = grasp_pose_over_box(s, 0.28, -0.22, &yaw, z_above_top);
  s.box_yaw = yaw;
  return s;
}

// The hand held 6 cm above the box, the head turned to see both.
inline sim::Scenario hand_over_box_in_view() {
  sim::Scenario s = hand_over_box(0.06);
  s.start_joints["HeadYaw"] = -0.55;
  s.start_joints["HeadPitch"] = -0.2;
  return s;
}

// SIM_CONTROL reset to exactly this scenario.
inline sim_control_t reset_message(const sim::Scenario& s, int64_t seed) {
  sim_control_t reset;
  reset.utime = wall_utime();
  reset.command = sim_control_t::COMMAND_RESET;
  reset.seed = seed;
  reset.scenario = sim::scenario_to_message(s);
  reset.nsteps = 0;
  return reset;
}

}  // namespace vsgrasp::test
