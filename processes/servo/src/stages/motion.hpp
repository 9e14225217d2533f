#pragma once
// The moves the stages share, all on the nominal model: head pointing, joint
// moves, the hand's Cartesian moves, and where stage 2 sees the object.
#include <Eigen/Core>
#include <vector>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "stages/stage.hpp"

namespace vsgrasp::servo::stages {

// Pure translation along z (the hand's approach axis).
vpHomogeneousMatrix tz(double d);
// The pose projected on the floor plane: (x, y, 0) and the yaw of its x axis.
vpHomogeneousMatrix planar_pose(const vpHomogeneousMatrix& M);
// The base in the odometry frame w.
vpHomogeneousMatrix wMb(const RobotInput& r);

// The head to joint angles `target` (gain: head_track_gain unless given; speed limit).
Eigen::Vector2d head_to(const StageContext& c, const Eigen::Vector2d& target, double gain = 0);
// The optical axis towards a torso-frame point, still inside head_dead_band.
Eigen::Vector2d head_look_at(const StageContext& c, const Eigen::Vector3d& torso_point);
Eigen::Vector2d head_look_at_object(const StageContext& c);
// The arm to joint angles `target` (prepare_joint_gain, arm_max_speed).
Eigen::VectorXd joint_move(const StageContext& c, const Eigen::VectorXd& target);
// Resolved rate of the nominal hand towards tMh_target (torso frame): the
// position error (gain, speed limit) and the tilt, weighted by
// hand_move_weights; *distance is the position error (m).
Eigen::VectorXd cartesian_move(const StageContext& c, const vpHomogeneousMatrix& tMh_target, double* distance);

// Stage 2's object in the current camera: the latched look carried along the
// head's motion by the nominal head model (latch_object), else the followed
// object (plan.follow, carried likewise), else the tracker's.
vpHomogeneousMatrix stage2_cMo(const StageContext& c, const GraspPlan& plan);
// Stage 2's hand in the current camera at the latest joint readings: the
// tracked cMh carried from its image's capture time by the joints' motion
// since (predict_hand, hand_prediction.hpp), else the tracked pose as it is.
vpHomogeneousMatrix stage2_cMh(const StageContext& c);
// The head angles read when the image `source_utime` was captured (the
// latest reading if the history does not reach back that far).
Eigen::Vector2d head_at(const StageContext& c, int64_t source_utime);
// The head keeping the hand and the grasp point in view (their midpoint).
Eigen::Vector2d stage2_head(const StageContext& c, const GraspPlan& plan);

}  // namespace vsgrasp::servo::stages
