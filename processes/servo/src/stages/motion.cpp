#include "stages/motion.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "vsgrasp/robot_model/inverse_kinematics.hpp"
#include "vsgrasp/servo/hand_prediction.hpp"
#include "vsgrasp/servo/velocity_saturation.hpp"

namespace vsgrasp::servo::stages {

vpHomogeneousMatrix tz(double d) { return vpHomogeneousMatrix(0, 0, d, 0, 0, 0); }

vpHomogeneousMatrix planar_pose(const vpHomogeneousMatrix& M) {
  return vpHomogeneousMatrix(M[0][3], M[1][3], 0, 0, 0, std::atan2(M[1][0], M[0][0]));
}

vpHomogeneousMatrix wMb(const RobotInput& r) {
  return vpHomogeneousMatrix(r.odometry[0], r.odometry[1], 0, 0, 0, r.odometry[2]);
}

Eigen::Vector2d head_to(const StageContext& c, const Eigen::Vector2d& target, double gain) {
  const Eigen::Vector2d v = (gain > 0 ? gain : c.config.head_track_gain) * (target - c.in.robot.head);
  return saturate_keep_direction(v, Eigen::Vector2d::Constant(c.config.head_max_speed));
}

Eigen::Vector2d head_look_at(const StageContext& c, const Eigen::Vector3d& p) {
  double err = 0;
  Eigen::Vector2d v = c.kin.head_pointing_velocity(c.in.robot.head, p, c.config.head_track_gain, &err);
  if (err < c.config.head_dead_band) v.setZero();  // the head stays still while the target is near the centre
  return saturate_keep_direction(v, Eigen::Vector2d::Constant(c.config.head_max_speed));
}

Eigen::Vector2d head_look_at_object(const StageContext& c) {
  const vpHomogeneousMatrix tMo = c.kin.tMc(c.in.robot.head) * c.in.object.M;
  return head_look_at(c, Eigen::Vector3d(tMo[0][3], tMo[1][3], tMo[2][3]));
}

Eigen::VectorXd joint_move(const StageContext& c, const Eigen::VectorXd& target) {
  const Eigen::VectorXd v = c.config.prepare_joint_gain * (target - c.in.robot.arm);
  return saturate_keep_direction(v, Eigen::VectorXd::Constant(5, c.config.arm_max_speed));
}

Eigen::VectorXd cartesian_move(const StageContext& c, const vpHomogeneousMatrix& tMh_target, double* distance) {
  const ServoConfig& k = c.config;
  const Eigen::Isometry3d now = c.kin.gripper().fk(c.in.robot.arm);
  const Eigen::Matrix<double, 6, 1> e = pose_error(now, to_eigen(tMh_target));
  *distance = e.head<3>().norm();
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = k.cartesian_gain * e.head<3>();
  if (v.head<3>().norm() > k.cartesian_speed) v.head<3>() *= k.cartesian_speed / v.head<3>().norm();
  v.tail<3>() = k.cartesian_gain * e.tail<3>();
  // The tilt's rate bounded too: a large tilt error (an arm still on its way
  // to the carry posture) would otherwise ask for joint rates that the joint
  // saturation, keeping the direction, pays for by slowing the whole move.
  if (v.tail<3>().norm() > k.cartesian_angular_speed) v.tail<3>() *= k.cartesian_angular_speed / v.tail<3>().norm();
  const Eigen::Matrix<double, 6, 1> w = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(k.hand_move_weights);
  const Eigen::MatrixXd J = w.asDiagonal() * c.kin.gripper().jacobian_base(c.in.robot.arm);
  const Eigen::VectorXd qdot = J.completeOrthogonalDecomposition().solve((w.asDiagonal() * v).eval());
  return saturate_keep_direction(qdot, Eigen::VectorXd::Constant(5, k.arm_max_speed));
}

vpHomogeneousMatrix stage2_cMo(const StageContext& c, const GraspPlan& plan) {
  if (!c.config.latch_object) {
    // Follow mode: the followed object (torso frame, stages/follow.cpp) in the
    // current camera; the tracker's own pose before the first one is followed.
    if (plan.follow.anchored()) return c.kin.tMc(c.in.robot.head).inverse() * plan.follow.tMo();
    return c.in.object.M;
  }
  // Exact while the head is at the latch angles; if it has moved, the nominal
  // head model carries the latched pose into the current camera.
  return c.kin.tMc(c.in.robot.head).inverse() * c.kin.tMc(plan.head_at_latch) * plan.cMo_latched;
}

vpHomogeneousMatrix stage2_cMh(const StageContext& c) {
  if (!c.config.predict_hand) return c.in.hand.M;
  const std::optional<JointSample> then = c.in.joints.at(c.in.hand.source_utime);
  if (!then) return c.in.hand.M;
  const JointSample now{c.in.robot.utime, c.in.robot.arm, c.in.robot.head};
  return predict_cMh(c.kin, c.in.hand.M, *then, now);
}

Eigen::Vector2d head_at(const StageContext& c, int64_t source_utime) {
  const std::optional<JointSample> then = c.in.joints.at(source_utime);
  return then ? then->head : c.in.robot.head;
}

Eigen::Vector2d stage2_head(const StageContext& c, const GraspPlan& plan) {
  // Eye-to-hand, the error does not depend on the camera's pose; a latched
  // object is carried into the moved camera by the nominal head model, which
  // costs about (head motion) x (head calibration error) x (distance): 2 mm
  // for 0.15 rad of motion with 2 deg of error at 0.4 m.
  if (!c.config.latch_object && !plan.follow.anchored() && !c.in.object.tracking()) return Eigen::Vector2d::Zero();
  const vpHomogeneousMatrix tMc = c.kin.tMc(c.in.robot.head);
  const vpHomogeneousMatrix tMg = tMc * stage2_cMo(c, plan) * plan.oMh_star;  // the grasp point
  // The hand as tracked, else where the nominal model puts it.
  const vpHomogeneousMatrix tMh = c.in.hand.tracking() ? tMc * c.in.hand.M : c.kin.tMh(c.in.robot.arm);
  return head_look_at(c, Eigen::Vector3d(0.5 * (tMg[0][3] + tMh[0][3]), 0.5 * (tMg[1][3] + tMh[1][3]),
                                         0.5 * (tMg[2][3] + tMh[2][3])));
}

}  // namespace vsgrasp::servo::stages
