#pragma once
// Follow mode's cycle (latch_object false, PBVS), run by the machine before
// the guard from ARM_PREPARE's Rise to the end of ARM_SERVO, HOLD included:
// the object tracker's new pose goes to the plan's ObjectFollow
// (object_follow.hpp), carried into the torso frame with the head angles of
// its image's capture; the pre-grasp waypoints and the grasp pose move with
// the followed object; when it leaves the arm's reach, BASE_APPROACH again.
#include <optional>
#include <string>

#include "stages/stage.hpp"

namespace vsgrasp::servo::stages {

// Whether the follow cycle runs in `state` (the held state in HOLD) at `phase`.
bool follows_object(const ServoConfig& config, State state, Phase phase);

// One follow cycle: anchors plan.follow at the plan's look if it is not yet,
// gives it the object pose of a new image (TRACKING and fresh), counts the
// contradictions and re-anchors, and checks the reach each time the followed
// object has moved follow_reach_check_distance. A transition when it is out
// of reach: BASE_APPROACH (the re-approach), or FAILED after
// follow_max_reapproaches of them.
std::optional<Transition> follow_object(const StageContext& c, GraspPlan& plan, FollowCounts& counts);

// Follow mode's gate in stage 1 (BASE_APPROACH, PBVS, latch_object false),
// run by the machine before the guard, in HOLD too: each new object pose
// (TRACKING and fresh) carried into the odometry frame with the head angles
// and the odometry read when its image was captured, given to the scratch's
// ObjectFollow (anchored at the first; its speed bounds widened by
// base_max_linear and base_max_angular). The base's law still uses the live
// pose; a pose that contradicts the followed one holds the base (HOLD)
// instead, until one agrees again or follow_reanchor_images agree among
// themselves.
bool gates_base_approach(const ServoConfig& config, State state);
void gate_base_object(const StageContext& c, BaseApproachScratch& s, FollowCounts& counts);

// The contradiction that holds `state` (the held state in HOLD): "" unless
// follow mode, ARM_SERVO or BASE_APPROACH, and the latest object pose
// contradicted the followed one.
std::string follow_contradiction(const ServoState& s, const ServoConfig& config, State state);

// ARM_SERVO's Approach made no progress (arm_servo.cpp asks for
// BASE_APPROACH, `stall` saying why): the re-approach when it can gain
// anything, else FAILED. It can in follow mode, within
// follow_max_reapproaches, when the followed object has moved more than
// base_tolerance_translation from the plan's look: stage 1 then stands the
// base elsewhere. Latched, or with a box that has not moved, stage 1 would
// stand the base where it stands, and the arm would stall again.
Transition approach_stalled(const StageContext& c, const GraspPlan& plan, FollowCounts& counts, const std::string& stall);

// BASE_APPROACH's cycles after a re-approach, the base still: the hand up by
// follow_retreat_height (cartesian moves), then the arm to q_carry (joint
// moves, to follow_retreat_carry_tolerance), each for at most
// follow_retreat_time; true when both are done.
bool retreat(const StageContext& c, FollowRetreat& r, const Eigen::VectorXd& q_carry, Motion* m);

}  // namespace vsgrasp::servo::stages
