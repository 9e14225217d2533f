#pragma once
// The reach check of the nominal model, one for every stage that asks whether
// a hand pose is within the arm's reach from where the base stands: ARM_PREPARE
// (the plan's grasp and pre-grasp poses) and follow mode (the same poses moved
// with a followed object, stages/follow.hpp).
#include <visp3/core/vpHomogeneousMatrix.h>

#include "stages/stage.hpp"

namespace vsgrasp::servo::stages {

// The IK position error (m) of the nominal gripper at tMh (torso frame): the
// taught arm posture as the seed (arm_ik_seed when the grasp file has none),
// the taught yaw first held, then nearly free (grasp_ik_free_yaw_weight; the
// hand's yaw about the vertical is not servoed with 5 DOF unless
// control_rotation_z). Within reach when it is at most reach_tolerance.
double reach_error(const StageContext& c, const vpHomogeneousMatrix& tMh);

}  // namespace vsgrasp::servo::stages
