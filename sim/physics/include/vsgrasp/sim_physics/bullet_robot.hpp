#pragma once
// URDF -> Bullet btMultiBody builder (Debian's Bullet 3.24 has no URDF
// importer). Moving joints become revolute or prismatic multibody links with
// joint-limit constraints and joint motors; links on fixed joints are merged
// into their parent (mass, inertia, collision shapes); geometry-less leaf
// links (sensor frames, the virtual RHand) are kept as frames only.
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vsgrasp/robot_model/robot_model.hpp"

namespace vsgrasp::sim {

Eigen::Isometry3d to_eigen(const btTransform& t);
btTransform to_bullet(const Eigen::Isometry3d& T);

struct RobotBuildOptions {
  double friction = 0.9;             // links' lateral friction
  double finger_friction = 1.2;      // links whose name has "Finger" or "Thumb"
  int collision_group = 2;
  int collision_mask = -1;
};

class BulletRobot {
 public:
  struct Joint {
    const JointInfo* info = nullptr;
    int link = -1;  // Bullet link index
    btMultiBodyJointMotor* motor = nullptr;
    btMultiBodyJointLimitConstraint* limit = nullptr;
  };

  // Builds the robot and adds it to `world` with its base (the URDF root) at
  // `world_M_root`. Throws RobotModelError for a model it cannot build.
  BulletRobot(std::shared_ptr<const RobotModel> model, btMultiBodyDynamicsWorld* world,
              const Eigen::Isometry3d& world_M_root, const RobotBuildOptions& options = {});
  ~BulletRobot();
  BulletRobot(const BulletRobot&) = delete;
  BulletRobot& operator=(const BulletRobot&) = delete;

  const RobotModel& model() const { return *model_; }
  btMultiBody* body() { return body_; }
  // Moving joints that are simulated (not the virtual ones), in Bullet order.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  bool has_joint(const std::string& name) const { return joints_.count(name) > 0; }
  const Joint& joint(const std::string& name) const;

  double position(const std::string& joint) const;
  double velocity(const std::string& joint) const;
  // Applied motor effort of the last step (N m or N).
  double effort(const std::string& joint, double dt) const;
  // Teleports a joint (resets only: never during a run).
  void reset_joint(const std::string& joint, double q, double qdot = 0);

  // Velocity motor: the joint tracks qdot with at most max_effort.
  void command_velocity(const std::string& joint, double qdot, double max_effort, double dt);
  // Position through the velocity motor: qdot = clamp(gain (q - q_now), +-max_velocity).
  void command_position(const std::string& joint, double q, double gain, double max_velocity, double max_effort,
                        double dt);

  // Recomputes every link's world pose (call after stepping, before link_pose).
  void update_poses();
  // World pose of a URDF link's frame (any link, including merged and frames).
  Eigen::Isometry3d link_pose(const std::string& urdf_link) const;
  // URDF link whose collision shape is this collider, or "" if not ours.
  std::string link_of(const btCollisionObject* obj) const;
  const std::vector<btMultiBodyLinkCollider*>& colliders() const { return colliders_; }

 private:
  struct Anchor {
    int bullet_link = -1;  // -1: the base
    Eigen::Isometry3d com_M_link = Eigen::Isometry3d::Identity();
  };
  std::shared_ptr<const RobotModel> model_;
  btMultiBodyDynamicsWorld* world_;
  btMultiBody* body_ = nullptr;
  std::map<std::string, Joint> joints_;
  std::vector<std::string> joint_names_;
  std::map<std::string, Anchor> anchors_;
  std::vector<Eigen::Isometry3d> world_M_com_;  // index 0: base, i + 1: link i
  std::vector<btMultiBodyLinkCollider*> colliders_;
  std::map<const btCollisionObject*, std::string> collider_link_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints_;
};

}  // namespace vsgrasp::sim
