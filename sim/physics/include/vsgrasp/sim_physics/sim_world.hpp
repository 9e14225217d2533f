#pragma once
// The simulated lab: floor, table, the textured box and Pepper, in Bullet.
// Only actuator targets go in (joint velocities, base velocity, hand closure)
// and physics decides the rest: no attach constraint, no teleporting during a
// run. reset() rebuilds the whole Bullet world, so a run is a pure function
// of the scenario, the seed and the commands.
#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/sim_physics/box_pusher.hpp"
#include "vsgrasp/sim_scenario/scenario.hpp"

class btMultiBodyDynamicsWorld;
class btRigidBody;
class btCollisionObject;

namespace vsgrasp::sim {

class BulletRobot;

struct WorldOptions {
  double dt = 1.0 / 240.0;   // physics step (s)
  int solver_iterations = 50;
  // Bullet's early exit: a step's solver stops before solver_iterations once
  // the squared impulse change of an iteration is at most this (0: never).
  double solver_residual = 0.0;
};

struct Contact {
  std::string body_a, body_b;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();    // on body_b
  double normal_force = 0;                              // N
};

// A static box of the scene (table top, legs, walls), for the renderer.
struct SceneBox {
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

class SimWorld {
 public:
  SimWorld(std::shared_ptr<const RobotModel> model, const WorldOptions& options = {});
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  void reset(const Scenario& scenario);
  void step();
  double time() const { return time_; }
  double dt() const { return options_.dt; }
  const Scenario& scenario() const { return scenario_; }
  const RobotModel& model() const { return *model_; }
  BulletRobot& robot() { return *robot_; }
  const BulletRobot& robot() const { return *robot_; }

  // Actuator targets, already validated and limited by the caller.
  void set_joint_velocity(const std::string& joint, double qdot);
  void set_base_velocity(double vx, double vy, double wz);  // base frame
  void set_hand_target(double rhand);                        // 0 closed .. 1 open
  double hand_target() const { return hand_target_; }
  // Pushes the box by (dx, dy) m (world) at `speed` m/s through the physics
  // (box_pusher.hpp). Returns push_refusal()'s reason, "" when started.
  std::string push_box(double dx, double dy, double speed);
  bool pushing() const { return pusher_.active(); }

  // Measured in the simulation (truth).
  double joint_position(const std::string& joint) const;  // includes RHand (from the fingers) and the base
  double joint_velocity(const std::string& joint) const;
  double joint_effort(const std::string& joint) const;
  Eigen::Vector3d base_pose() const;      // x, y, yaw (world)
  Eigen::Vector3d base_velocity() const;  // vx, vy (base frame), wz
  Eigen::Isometry3d link_pose(const std::string& urdf_link) const;
  // What the joint's encoder reads (before its calibration offset and
  // noise): the motor's side of the gear, which differs from the link by the
  // backlash taken up and the sag under load (scenario backlash, gravity_sag).
  double encoder_position(const std::string& joint) const;
  Eigen::Isometry3d box_pose() const;
  bool has_distractor() const;
  Eigen::Isometry3d distractor_pose() const;  // throws std::logic_error without one
  Eigen::Vector3d box_linear_velocity() const;
  Eigen::Vector3d box_angular_velocity() const;
  double table_top() const { return scenario_.table_height; }
  std::vector<Contact> contacts() const;
  const std::vector<SceneBox>& scene_boxes() const { return scene_boxes_; }
  // Arm and head joints that take velocity commands, and the fingers.
  const std::vector<std::string>& actuated_joints() const { return actuated_; }

 private:
  void build();
  void teardown();
  void apply_actuators();
  void track_velocity(const std::string& joint, double qdot);
  void impose_base();
  void apply_push();

  std::shared_ptr<const RobotModel> model_;
  WorldOptions options_;
  Scenario scenario_;
  double time_ = 0;
  struct Bullet;
  std::unique_ptr<Bullet> bt_;
  std::unique_ptr<BulletRobot> robot_;
  std::vector<SceneBox> scene_boxes_;
  std::map<std::string, double> joint_velocity_targets_;
  std::map<std::string, double> reference_;  // joint servo reference positions (the motor's side)
  struct Gear {
    double link;  // where the link's side of a geared joint is driven (backlash)
    double load;  // the motor's effort, low-passed (N m)
  };
  std::map<std::string, Gear> gear_;  // joints with backlash or sag
  double base_cmd_[3] = {0, 0, 0};        // vx, vy, wz in the base frame
  double base_ref_[3] = {0, 0, 0};        // x, y, yaw in the world
  double base_world_vel_[3] = {0, 0, 0};
  double hand_target_ = 1.0;
  double hand_ramped_ = 1.0;
  BoxPusher pusher_;
  std::vector<std::string> actuated_;
  std::vector<std::string> fingers_;
};

}  // namespace vsgrasp::sim
