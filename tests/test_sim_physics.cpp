// The simulated lab's physics: the URDF builder agrees with the kinematic
// model, the box rests, a closed hand lifts the box and an open one does not.
#include <gtest/gtest.h>

#include <random>

#include "sim_fixtures.hpp"
#include "vsgrasp/sim_physics/bullet_robot.hpp"
#include "vsgrasp/sim_physics/sim_world.hpp"

using namespace vsgrasp;
using namespace vsgrasp::sim;

TEST(SimPhysics, BulletLinkPosesMatchTheKinematicModel) {
  SimWorld world(test::pepper_model());
  const RobotModel& m = *test::pepper_model();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    for (const std::string& tip : {"r_wrist", "r_gripper", "CameraBottom_optical_frame", "RFinger23_link", "RThumb2_link"}) {
      const KinematicChain c = m.chain("odom", tip);
      Eigen::VectorXd q(c.dof());
      for (std::size_t i = 0; i < c.dof(); ++i) {
        const JointInfo& j = c.joint(i);
        const double lo = std::isfinite(j.lower) ? std::max(j.lower, -1.0) : -1.0;
        const double hi = std::isfinite(j.upper) ? std::min(j.upper, 1.0) : 1.0;
        q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(lo, hi)(rng);
        world.robot().reset_joint(j.name, q[static_cast<Eigen::Index>(i)]);
      }
      world.robot().update_poses();
      const Eigen::Isometry3d expected = c.fk(q), got = world.link_pose(tip);
      EXPECT_LT((expected.translation() - got.translation()).norm(), 1e-9) << tip;
      EXPECT_LT((expected.linear() - got.linear()).norm(), 1e-9) << tip;
    }
  }
}

TEST(SimPhysics, BoxRestsStillOnTheTableForTenSeconds) {
  SimWorld world(test::pepper_model());
  const Eigen::Isometry3d start = world.box_pose();
  for (int i = 0; i < static_cast<int>(10.0 / world.dt()); ++i) world.step();
  const Eigen::Isometry3d end = world.box_pose();
  EXPECT_LT((end.translation() - start.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(end.linear() * start.linear().transpose()).angle(), 0.01);
  EXPECT_NEAR(end.translation().z(), world.table_top() + world.scenario().box_size[2] / 2, 1e-3);
}

namespace {
// Box at a reachable spot, hand over its top; close (or not), then raise the arm.
double lift_with_hand(bool close_hand, double dx = 0.0, double dy = 0.0, double dz = 0.0) {
  Scenario s;
  // The right hand's comfortable reach: 0.28 m ahead, 0.22 m right of the torso.
  s.box_x = 0.28;
  s.box_y = -0.22;
  s.table_near_x = 0.18;
  double yaw = 0;
  s.start_joints = test::grasp_pose_over_box(s, s.box_x + dx, s.box_y + dy, &yaw, dz);
  s.start_joints["RHand"] = 1.0;
  s.box_yaw = yaw;
  SimWorld world(test::pepper_model());
  world.reset(s);
  const double z0 = world.box_pose().translation().z();
  auto run = [&](double seconds) {
    for (int i = 0; i < static_cast<int>(seconds / world.dt()); ++i) world.step();
  };
  run(0.5);
  if (close_hand) world.set_hand_target(0.0);
  run(1.5);
  world.set_joint_velocity("RShoulderPitch", -0.25);  // arm up
  run(0.8);
  world.set_joint_velocity("RShoulderPitch", 0.0);
  run(2.5);
  return world.box_pose().translation().z() - z0;
}
}  // namespace

TEST(SimPhysics, ClosedHandLiftsTheBox) { EXPECT_GT(lift_with_hand(true), 0.05); }

TEST(SimPhysics, OpenHandDoesNotLiftTheBox) { EXPECT_LT(std::abs(lift_with_hand(false)), 0.01); }

TEST(SimPhysics, GraspToleratesAFewMillimetres) {
  EXPECT_GT(lift_with_hand(true, 0.01, 0.01, 0.005), 0.05);
  EXPECT_GT(lift_with_hand(true, -0.01, -0.01, 0.0), 0.05);
}

TEST(SimPhysics, SloppyGraspFails) {
  EXPECT_LT(lift_with_hand(true, 0.0, 0.035, 0.0), 0.02);   // beside the box
  EXPECT_LT(lift_with_hand(true, 0.0, -0.035, 0.0), 0.02);  // beside, other side
  EXPECT_LT(lift_with_hand(true, 0.0, 0.0, 0.035), 0.02);   // too high
}
