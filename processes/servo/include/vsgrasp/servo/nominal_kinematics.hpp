#pragma once
// What the servo knows of the robot's geometry: the nominal model of
// models/pepper.urdf (never the simulator's truth). Chains: the arm
// torso -> r_wrist (5 joints, eJe), the grasp frame torso -> r_gripper (IK of
// the open-loop baseline and ARM_PREPARE), the head torso -> camera optical
// frame (HeadYaw, HeadPitch), and the fixed base -> torso and wrist -> hand.
#include <Eigen/Geometry>
#include <array>
#include <map>
#include <memory>
#include <string>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/robot_model/robot_model.hpp"

namespace vsgrasp::servo {

constexpr std::array<const char*, 5> kArmJoints = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll",
                                                   "RWristYaw"};
constexpr std::array<const char*, 2> kHeadJoints = {"HeadYaw", "HeadPitch"};

// Eigen's isometries and ViSP's homogeneous matrices (vpEigenConversion on their 4x4 matrices).
vpHomogeneousMatrix to_vp(const Eigen::Isometry3d& T);
Eigen::Isometry3d to_eigen(const vpHomogeneousMatrix& M);

class NominalKinematics {
 public:
  explicit NominalKinematics(std::shared_ptr<const RobotModel> model);
  const RobotModel& model() const { return *model_; }
  const KinematicChain& arm() const { return arm_; }        // torso -> r_wrist
  const KinematicChain& gripper() const { return grip_; }   // torso -> r_gripper
  const KinematicChain& head() const { return head_; }      // torso -> CameraBottom_optical_frame
  vpHomogeneousMatrix eMh() const { return eMh_; }          // r_wrist -> r_gripper
  vpHomogeneousMatrix bMt() const { return bMt_; }          // base_footprint -> torso

  vpHomogeneousMatrix tMc(const Eigen::Vector2d& head_q) const { return to_vp(head_.fk(head_q)); }
  vpHomogeneousMatrix bMc(const Eigen::Vector2d& head_q) const { return bMt_ * tMc(head_q); }
  vpHomogeneousMatrix tMh(const Eigen::VectorXd& arm_q) const { return to_vp(grip_.fk(arm_q)); }

  // Head joint velocities (rad/s) that turn the optical axis towards the point
  // t_p (torso frame): gain times the pointing error, mapped through the head's
  // rotational Jacobian. The pointing error angle (rad) is written to *error.
  Eigen::Vector2d head_pointing_velocity(const Eigen::Vector2d& head_q, const Eigen::Vector3d& t_p, double gain,
                                         double* error = nullptr) const;

 private:
  std::shared_ptr<const RobotModel> model_;
  KinematicChain arm_, grip_, head_;
  vpHomogeneousMatrix eMh_, bMt_;
};

}  // namespace vsgrasp::servo
