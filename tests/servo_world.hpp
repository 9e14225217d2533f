#pragma once
// A kinematics-only world for the servo tests: the robot moves exactly as
// commanded (joint velocities integrated, limits clamped, base velocity in the
// base frame), its reported joints differ from the true ones by calibration
// offsets, the camera sees through the true head, and the trackers are
// perfect pinhole observers (LOST when the object or the hand leaves the
// image). No rendering, no physics: it tests the control, not the vision.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "sim_fixtures.hpp"
#include "vsgrasp/grasp_offset/grasp_offset.hpp"
#include "vsgrasp/hand_command_t.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/servo/nominal_kinematics.hpp"
#include "vsgrasp/servo/servo_state_machine.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::test {

struct ServoWorld {
  servo::NominalKinematics kin{pepper_model()};
  // True joint = reported joint + offset.
  Eigen::VectorXd arm_offset = Eigen::VectorXd::Zero(5);
  Eigen::Vector2d head_offset = Eigen::Vector2d::Zero();
  Eigen::VectorXd arm = Eigen::VectorXd::Zero(5);  // true
  Eigen::Vector2d head = Eigen::Vector2d::Zero();   // true
  double hand = 1.0;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // x, y, yaw in the world
  vpHomogeneousMatrix wMo;                          // the box's centre
  bool grasped = false;
  vpHomogeneousMatrix hMo_grasped;
  int64_t utime = 1000000;
  double dt = 1.0 / 15.0;
  double box_half_height = 0.0705;

  ServoWorld() {
    const auto rest = sim::Scenario::rest_pose();
    for (std::size_t i = 0; i < servo::kArmJoints.size(); ++i) arm[static_cast<Eigen::Index>(i)] = rest.at(servo::kArmJoints[i]);
    head << 0.0, -0.05;
  }

  vpHomogeneousMatrix wMb() const {
    return vpHomogeneousMatrix(base[0], base[1], 0, 0, 0, base[2]);
  }
  vpHomogeneousMatrix wMc() const { return wMb() * kin.bMc(head); }
  vpHomogeneousMatrix wMh() const { return wMb() * kin.bMt() * kin.tMh(arm); }
  vpHomogeneousMatrix cMo() const { return wMc().inverse() * wMo; }
  vpHomogeneousMatrix cMh() const { return wMc().inverse() * wMh(); }

  static bool in_image(const vpHomogeneousMatrix& cMx) {
    const double z = cMx[2][3];
    if (z < 0.1) return false;
    const double u = 617.42 * cMx[0][3] / z + 323.59, v = 615.75 * cMx[1][3] / z + 248.27;
    return u > 20 && u < 620 && v > 20 && v < 460;
  }

  tracked_pose_t pose_msg(const vpHomogeneousMatrix& M, const char* child, bool visible) const {
    tracked_pose_t m{};
    m.utime = utime;
    m.source_utime = utime;
    m.parent_frame = "c";
    m.child_frame = child;
    m.status = visible ? tracked_pose_t::STATUS_TRACKING : tracked_pose_t::STATUS_LOST;
    m.reason = visible ? "" : "out of view";
    m.pose = visible ? to_pose(M) : identity_pose();
    return m;
  }
  tracked_pose_t object_pose() const { return pose_msg(cMo(), "o", in_image(cMo())); }
  tracked_pose_t hand_pose() const { return pose_msg(cMh(), "h", in_image(cMh())); }

  joint_state_t state() const {
    joint_state_t m{};
    m.utime = utime;
    auto add = [&](const std::string& n, double p) {
      m.name.push_back(n);
      m.position.push_back(p);
      m.velocity.push_back(0);
      m.effort.push_back(0);
    };
    for (std::size_t i = 0; i < 5; ++i)
      add(servo::kArmJoints[i], arm[static_cast<Eigen::Index>(i)] - arm_offset[static_cast<Eigen::Index>(i)]);
    for (std::size_t i = 0; i < 2; ++i)
      add(servo::kHeadJoints[i], head[static_cast<Eigen::Index>(i)] - head_offset[static_cast<Eigen::Index>(i)]);
    add("RHand", hand);
    m.num_joints = static_cast<int32_t>(m.name.size());
    for (int i = 0; i < 3; ++i) m.base_odometry[i] = base[i];
    return m;
  }

  // Distance of the hand's grasp frame to the top centre of the box (m).
  double grasp_miss() const {
    const vpHomogeneousMatrix oMh = wMo.inverse() * wMh();
    return std::hypot(std::hypot(oMh[0][3], oMh[1][3]), oMh[2][3] - box_half_height);
  }

  void apply(const servo::ServoCommands& c) {
    const KinematicChain& a = kin.arm();
    for (Eigen::Index i = 0; i < 5; ++i)
      arm[i] = std::clamp(arm[i] + c.arm[i] * dt, a.lower()[i], a.upper()[i]);
    const KinematicChain& h = kin.head();
    for (Eigen::Index i = 0; i < 2; ++i)
      head[i] = std::clamp(head[i] + c.head[i] * dt, h.lower()[i], h.upper()[i]);
    const double cy = std::cos(base[2]), sy = std::sin(base[2]);
    base[0] += (cy * c.base[0] - sy * c.base[1]) * dt;
    base[1] += (sy * c.base[0] + cy * c.base[1]) * dt;
    base[2] += c.base[2] * dt;
    if (c.send_hand && c.hand_mode == hand_command_t::MODE_CLOSE) {
      const double stop = grasp_miss() < 0.015 ? 0.35 : 0.02;  // the box stops the fingers
      hand = std::max(stop, hand - 2.0 * dt);
      if (stop > 0.1 && hand <= stop + 1e-9 && !grasped) {
        grasped = true;
        hMo_grasped = wMh().inverse() * wMo;
      }
    } else if (c.send_hand) {
      hand = std::min(1.0, hand + 2.0 * dt);
      grasped = false;
    }
    if (grasped) wMo = wMh() * hMo_grasped;
    utime += static_cast<int64_t>(std::llround(dt * 1e6));
  }

  // Feeds the world's measurements and runs one servo cycle.
  servo::ServoCycle cycle(servo::ServoStateMachine& sm, bool feed_object = true, bool feed_hand = true) {
    sm.on_robot_state(state(), utime);
    if (feed_object) sm.on_object_pose(object_pose(), utime);
    if (feed_hand) sm.on_hand_pose(hand_pose(), utime);
    servo::ServoCycle cy = sm.step(utime, utime);
    apply(cy.commands);
    return cy;
  }
};

// The taught grasp of the kinematic world: the robot at the origin, the box
// 0.26 m ahead and 0.20 m right of the torso on a 0.70 m table (where the
// grasp posture keeps 0.2 rad from every limit for +-3 cm of misplacement and
// 6 cm of approach height, and the head sees hand and box), the hand at
// the top grasp (the simulator tests' IK fixture), the head where it sees both.
inline servo::GraspOffset taught_offset_in(ServoWorld& w) {
  sim::Scenario s;
  s.box_x = 0.26;
  s.box_y = -0.20;
  double yaw = 0;
  const auto q = grasp_pose_over_box(s, s.box_x, s.box_y, &yaw);
  for (std::size_t i = 0; i < 5; ++i) w.arm[static_cast<Eigen::Index>(i)] = q.at(servo::kArmJoints[i]);
  w.head << -0.55, -0.2;
  w.base.setZero();
  w.wMo = vpHomogeneousMatrix(s.box_x, s.box_y, s.table_height + s.box_size[2] / 2, 0, 0, yaw);
  servo::GraspOffset g;
  g.oMh_star = w.cMo().inverse() * w.cMh();
  g.cMdBox = w.cMo();
  g.head_yaw = w.head[0];
  g.head_pitch = w.head[1];
  g.symmetry_order = 0;
  g.taught = "kinematic test world";
  g.arm_taught.assign(w.arm.data(), w.arm.data() + 5);
  return g;
}

}  // namespace vsgrasp::test
