#include "vsgrasp/sim_physics/sim_world.hpp"

#include <algorithm>
#include <cmath>

#include "vsgrasp/sim_physics/bullet_robot.hpp"

namespace vsgrasp::sim {

namespace {
constexpr int kGroupStatic = 1, kGroupRobot = 2, kGroupBox = 4, kGroupDistractor = 8;
constexpr double kDistractorMass = 0.15;  // kg
constexpr double kEffortFilter = 0.1;     // s, time constant of the load the sag follows
// The arm joints whose gears have play, and those that sag under the arm's weight.
bool has_backlash(const std::string& j) { return j.rfind("RShoulder", 0) == 0 || j.rfind("RElbow", 0) == 0 || j == "RWristYaw"; }
bool sags(const std::string& j) { return j == "RShoulderPitch" || j == "RElbowRoll"; }
constexpr double kHandRate = 1.2;         // RHand units per second (about 0.8 s to close)
constexpr double kFingerGain = 25.0;      // 1/s, finger position loop
constexpr double kFingerMaxVel = 4.0;     // rad/s
constexpr double kTrackGain = 20.0;       // 1/s, joint servo position loop
constexpr double kMaxLead = 0.05;         // rad or m
const std::vector<std::string> kBase = {"BaseX", "BaseY", "BaseYaw"};
}  // namespace

struct SimWorld::Bullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion;
  btRigidBody* box = nullptr;
  btRigidBody* distractor = nullptr;
  std::map<const btCollisionObject*, std::string> names;
};

SimWorld::SimWorld(std::shared_ptr<const RobotModel> model, const WorldOptions& options)
    : model_(std::move(model)), options_(options) {
  for (const auto& [name, j] : model_->joints()) {
    if (!j.moving() || !j.mimic_joint.empty()) continue;
    if (name.rfind("Base", 0) == 0 || name == "RHand") continue;
    actuated_.push_back(name);
  }
  for (const auto& [name, j] : model_->joints())
    if (j.mimic_joint == "RHand") fingers_.push_back(name);
  reset(scenario_);
}

SimWorld::~SimWorld() { teardown(); }

void SimWorld::teardown() {
  robot_.reset();
  if (bt_)
    for (auto& b : bt_->bodies) bt_->world.removeRigidBody(b.get());
  bt_.reset();
}

void SimWorld::reset(const Scenario& s) {
  teardown();
  scenario_ = s;
  time_ = 0;
  joint_velocity_targets_.clear();
  reference_.clear();
  gear_.clear();
  base_cmd_[0] = base_cmd_[1] = base_cmd_[2] = 0;
  pusher_.stop();
  build();
}

void SimWorld::build() {
  bt_ = std::make_unique<Bullet>();
  btMultiBodyDynamicsWorld& w = bt_->world;
  w.setGravity(btVector3(0, 0, -9.81));
  btContactSolverInfo& si = w.getSolverInfo();
  si.m_numIterations = options_.solver_iterations;
  si.m_leastSquaresResidualThreshold = options_.solver_residual;
  si.m_timeStep = options_.dt;

  auto add_static_box = [&](const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
    auto shape = std::make_unique<btBoxShape>(btVector3(size.x() / 2, size.y() / 2, size.z() / 2));
    btRigidBody::btRigidBodyConstructionInfo ci(0, nullptr, shape.get());
    ci.m_startWorldTransform.setIdentity();
    ci.m_startWorldTransform.setOrigin(btVector3(centre.x(), centre.y(), centre.z()));
    ci.m_friction = 0.8;
    auto body = std::make_unique<btRigidBody>(ci);
    w.addRigidBody(body.get(), kGroupStatic, kGroupRobot | kGroupBox | kGroupDistractor);
    bt_->names[body.get()] = name;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = centre;
    scene_boxes_.push_back({name, pose, size});
    bt_->shapes.push_back(std::move(shape));
    bt_->bodies.push_back(std::move(body));
  };
  scene_boxes_.clear();
  // Floor: a thick static slab (top at z = 0).
  add_static_box("floor", {0, 0, -0.05}, {20, 20, 0.1});
  const Scenario& s = scenario_;
  const double top_t = 0.03, cx = s.table_near_x + s.table_depth / 2;
  add_static_box("table", {cx, 0, s.table_height - top_t / 2}, {s.table_depth, s.table_width, top_t});
  const double leg = 0.04, lh = s.table_height - top_t;
  for (int i = 0; i < 4; ++i) {
    const double lx = (i & 1) ? s.table_near_x + s.table_depth - 0.05 : s.table_near_x + 0.05;
    const double ly = (i & 2) ? s.table_width / 2 - 0.05 : -s.table_width / 2 + 0.05;
    add_static_box("table_leg", {lx, ly, lh / 2}, {leg, leg, lh});
  }

  // The box, standing on the table.
  {
    auto shape = std::make_unique<btBoxShape>(btVector3(s.box_size[0] / 2, s.box_size[1] / 2, s.box_size[2] / 2));
    btVector3 inertia;
    shape->calculateLocalInertia(s.box_mass, inertia);
    btTransform start;
    start.setIdentity();
    start.setOrigin(btVector3(s.box_x, s.box_y, s.table_height + s.box_size[2] / 2 + 1e-4));
    start.setRotation(btQuaternion(btVector3(0, 0, 1), s.box_yaw));
    auto ms = std::make_unique<btDefaultMotionState>(start);
    btRigidBody::btRigidBodyConstructionInfo ci(s.box_mass, ms.get(), shape.get(), inertia);
    ci.m_friction = s.box_friction;
    ci.m_rollingFriction = 0.0;
    ci.m_restitution = 0.0;
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(DISABLE_DEACTIVATION);
    w.addRigidBody(body.get(), kGroupBox, kGroupStatic | kGroupRobot | kGroupDistractor);
    bt_->box = body.get();
    bt_->names[body.get()] = "box";
    bt_->shapes.push_back(std::move(shape));
    bt_->motion.push_back(std::move(ms));
    bt_->bodies.push_back(std::move(body));
  }
  // The distractor (a box or an upright cylinder), standing on the table.
  if (s.distractor != sim_scenario_t::DISTRACTOR_NONE) {
    const double* d = s.distractor_size;
    std::unique_ptr<btCollisionShape> shape;
    if (s.distractor == sim_scenario_t::DISTRACTOR_CYLINDER)
      shape = std::make_unique<btCylinderShapeZ>(btVector3(d[0] / 2, d[0] / 2, d[2] / 2));
    else
      shape = std::make_unique<btBoxShape>(btVector3(d[0] / 2, d[1] / 2, d[2] / 2));
    btVector3 inertia;
    shape->calculateLocalInertia(kDistractorMass, inertia);
    btTransform start;
    start.setIdentity();
    start.setOrigin(btVector3(s.distractor_x, s.distractor_y, s.table_height + d[2] / 2 + 1e-4));
    start.setRotation(btQuaternion(btVector3(0, 0, 1), s.distractor_yaw));
    auto ms = std::make_unique<btDefaultMotionState>(start);
    btRigidBody::btRigidBodyConstructionInfo ci(kDistractorMass, ms.get(), shape.get(), inertia);
    ci.m_friction = 0.8;
    ci.m_restitution = 0.0;
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(DISABLE_DEACTIVATION);
    w.addRigidBody(body.get(), kGroupDistractor, kGroupStatic | kGroupRobot | kGroupBox);
    bt_->distractor = body.get();
    bt_->names[body.get()] = "distractor";
    bt_->shapes.push_back(std::move(shape));
    bt_->motion.push_back(std::move(ms));
    bt_->bodies.push_back(std::move(body));
  }

  RobotBuildOptions ro;
  ro.collision_group = kGroupRobot;
  ro.collision_mask = kGroupStatic | kGroupBox | kGroupDistractor;
  robot_ = std::make_unique<BulletRobot>(model_, &w, Eigen::Isometry3d::Identity(), ro);

  // Start pose: base placed through its virtual joints, joints at rest.
  base_ref_[0] = s.robot_x;
  base_ref_[1] = s.robot_y;
  base_ref_[2] = s.robot_yaw;
  base_world_vel_[0] = base_world_vel_[1] = base_world_vel_[2] = 0;
  impose_base();
  std::map<std::string, double> pose = Scenario::rest_pose();
  for (const auto& [n, q] : s.start_joints) pose[n] = q;
  hand_target_ = hand_ramped_ = std::clamp(pose.count("RHand") ? pose["RHand"] : 1.0, 0.0, 1.0);
  for (const auto& [n, q] : pose) {
    if (n == "RHand") continue;
    if (!robot_->has_joint(n)) throw std::invalid_argument("start joint '" + n + "' is not a simulated joint");
    const JointInfo& j = model_->joint(n);
    robot_->reset_joint(n, std::clamp(q, j.lower, j.upper));
  }
  for (const auto& f : fingers_) {
    const JointInfo& j = model_->joint(f);
    robot_->reset_joint(f, std::clamp(j.mimic_multiplier * hand_ramped_ + j.mimic_offset, j.lower, j.upper));
  }
  robot_->update_poses();
  apply_actuators();
}

void SimWorld::set_joint_velocity(const std::string& joint, double qdot) { joint_velocity_targets_[joint] = qdot; }

void SimWorld::set_base_velocity(double vx, double vy, double wz) {
  base_cmd_[0] = vx;
  base_cmd_[1] = vy;
  base_cmd_[2] = wz;
}

void SimWorld::set_hand_target(double rhand) { hand_target_ = std::clamp(rhand, 0.0, 1.0); }

void SimWorld::track_velocity(const std::string& joint, double qdot) {
  // A joint servo as on the robot: it integrates the commanded velocity into
  // a reference position and tracks it, so that a zero command holds the
  // joint where it is (no drift under gravity or contact). The reference
  // never runs more than kMaxLead ahead of a joint that is blocked.
  const double dt = options_.dt, q = robot_->position(joint);
  auto it = reference_.find(joint);
  if (it == reference_.end()) it = reference_.emplace(joint, q).first;
  double& ref = it->second;
  ref += qdot * dt;
  const JointInfo& j = model_->joint(joint);
  const double backlash = has_backlash(joint) ? scenario_.backlash : 0.0;
  const double sag = sags(joint) ? scenario_.gravity_sag : 0.0;
  if (backlash == 0 && sag == 0) {
    ref = std::clamp(ref, q - kMaxLead, q + kMaxLead);
    const double v = std::clamp(qdot + kTrackGain * (ref - q), -1.5 * j.max_velocity, 1.5 * j.max_velocity);
    robot_->command_velocity(joint, v, j.max_effort, dt);
    return;
  }
  // A geared joint: `ref` is where the motor is (what the encoder on the
  // motor side reads). The link's side of the gear follows it only once the
  // motor has taken up the play (backlash), and the link sags under the
  // load the motor holds (compliance `sag` per N m, low-passed): it gives
  // way against the motor's effort.
  auto g = gear_.find(joint);
  if (g == gear_.end()) g = gear_.emplace(joint, Gear{ref, 0.0}).first;
  Gear& gear = g->second;
  if (time_ > 0)  // the motor has no applied impulse before the first step
    gear.load += (robot_->effort(joint, dt) - gear.load) * std::min(1.0, dt / kEffortFilter);
  const double half = backlash / 2, deflection = sag * gear.load;
  // Blocked: the motor stays within kMaxLead (and the play) of where the link is.
  ref = std::clamp(ref, q + deflection - half - kMaxLead, q + deflection + half + kMaxLead);
  const double link_before = gear.link;
  if (ref - gear.link > half) gear.link = ref - half;
  else if (ref - gear.link < -half) gear.link = ref + half;
  const double target = gear.link - deflection;
  const double v = std::clamp((gear.link - link_before) / dt + kTrackGain * (target - q), -1.5 * j.max_velocity,
                              1.5 * j.max_velocity);
  robot_->command_velocity(joint, v, j.max_effort, dt);
}

double SimWorld::encoder_position(const std::string& joint) const {
  // The motor's side: the link plus the play taken up and the deflection.
  auto g = gear_.find(joint);
  if (g == gear_.end()) return joint_position(joint);
  const double sag = sags(joint) ? scenario_.gravity_sag : 0.0;
  const double target = g->second.link - sag * g->second.load;
  const auto r = reference_.find(joint);
  const double motor = r == reference_.end() ? g->second.link : r->second;
  return robot_->position(joint) + (motor - target);
}

void SimWorld::apply_actuators() {
  const double dt = options_.dt;
  for (const auto& name : actuated_) {
    auto it = joint_velocity_targets_.find(name);
    track_velocity(name, it == joint_velocity_targets_.end() ? 0.0 : it->second);
  }
  // Base: kinematic, as Pepper's wheel controller is stiff against anything
  // the arm can push. The planar pose integrates the base-frame command and
  // is imposed on the three virtual joints (see step()).
  const double yaw = base_ref_[2];
  const double c = std::cos(yaw), sn = std::sin(yaw);
  base_world_vel_[0] = c * base_cmd_[0] - sn * base_cmd_[1];
  base_world_vel_[1] = sn * base_cmd_[0] + c * base_cmd_[1];
  base_world_vel_[2] = base_cmd_[2];
  for (int i = 0; i < 3; ++i) base_ref_[i] += base_world_vel_[i] * dt;
  impose_base();
  // Hand: the closure ramps to its target, each finger follows its mimic target
  // with the weak RHand effort; contact stops it, the motor keeps squeezing.
  const double step = kHandRate * dt;
  hand_ramped_ += std::clamp(hand_target_ - hand_ramped_, -step, step);
  for (const auto& f : fingers_) {
    const JointInfo& j = model_->joint(f);
    const double target = std::clamp(j.mimic_multiplier * hand_ramped_ + j.mimic_offset, j.lower, j.upper);
    robot_->command_position(f, target, kFingerGain, kFingerMaxVel, j.max_effort, dt);
  }
}

void SimWorld::impose_base() {
  for (int i = 0; i < 3; ++i) robot_->reset_joint(kBase[static_cast<std::size_t>(i)], base_ref_[i], base_world_vel_[i]);
}

std::string SimWorld::push_box(double dx, double dy, double speed) {
  const std::string why = push_refusal(dx, dy, speed);
  if (!why.empty()) return why;
  const btVector3 p = bt_->box->getWorldTransform().getOrigin();
  pusher_.start({p.x(), p.y()}, {dx, dy}, speed, time_);
  return "";
}

void SimWorld::apply_push() {
  if (!pusher_.active()) return;
  btRigidBody* box = bt_->box;
  const btVector3 p = box->getWorldTransform().getOrigin(), v = box->getLinearVelocity();
  // Bullet's friction between two bodies is the product of theirs (the table's 0.8).
  const double mu = scenario_.box_friction * 0.8;
  const Eigen::Vector2d f = pusher_.force(time_, {p.x(), p.y()}, {v.x(), v.y()}, scenario_.box_mass, mu * 9.81);
  if (f.isZero()) return;
  // Applied 5 mm above the box's bottom face, where the friction acts: no
  // moment that would tip the tall box over.
  const btVector3 bottom = box->getWorldTransform().getBasis() * btVector3(0, 0, -scenario_.box_size[2] / 2 + 0.005);
  box->applyForce(btVector3(f.x(), f.y(), 0), bottom);
}

void SimWorld::step() {
  apply_actuators();
  apply_push();
  bt_->world.stepSimulation(options_.dt, 0, options_.dt);
  impose_base();
  time_ += options_.dt;
  robot_->update_poses();
}

double SimWorld::joint_position(const std::string& joint) const {
  if (joint == "RHand") {
    // Closure read back from the fingers, as the hand's sensor does.
    double sum = 0;
    for (const auto& f : fingers_) {
      const JointInfo& j = model_->joint(f);
      sum += (robot_->position(f) - j.mimic_offset) / j.mimic_multiplier;
    }
    return std::clamp(sum / static_cast<double>(fingers_.size()), 0.0, 1.0);
  }
  return robot_->position(joint);
}

double SimWorld::joint_velocity(const std::string& joint) const {
  if (joint == "RHand") {
    double sum = 0;
    for (const auto& f : fingers_) sum += robot_->velocity(f) / model_->joint(f).mimic_multiplier;
    return sum / static_cast<double>(fingers_.size());
  }
  return robot_->velocity(joint);
}

double SimWorld::joint_effort(const std::string& joint) const {
  if (joint == "RHand") {
    double sum = 0;
    for (const auto& f : fingers_) sum += std::abs(robot_->effort(f, options_.dt)) / model_->joint(f).max_effort;
    return sum / static_cast<double>(fingers_.size());  // fraction of the maximum
  }
  return robot_->effort(joint, options_.dt);
}

Eigen::Vector3d SimWorld::base_pose() const {
  return {robot_->position("BaseX"), robot_->position("BaseY"), robot_->position("BaseYaw")};
}

Eigen::Vector3d SimWorld::base_velocity() const {
  const double yaw = robot_->position("BaseYaw"), vx = robot_->velocity("BaseX"), vy = robot_->velocity("BaseY");
  return {std::cos(yaw) * vx + std::sin(yaw) * vy, -std::sin(yaw) * vx + std::cos(yaw) * vy,
          robot_->velocity("BaseYaw")};
}

Eigen::Isometry3d SimWorld::link_pose(const std::string& urdf_link) const { return robot_->link_pose(urdf_link); }

Eigen::Isometry3d SimWorld::box_pose() const { return to_eigen(bt_->box->getWorldTransform()); }

bool SimWorld::has_distractor() const { return bt_->distractor != nullptr; }

Eigen::Isometry3d SimWorld::distractor_pose() const {
  if (!bt_->distractor) throw std::logic_error("this scenario has no distractor");
  return to_eigen(bt_->distractor->getWorldTransform());
}

Eigen::Vector3d SimWorld::box_linear_velocity() const {
  const btVector3 v = bt_->box->getLinearVelocity();
  return {v.x(), v.y(), v.z()};
}

Eigen::Vector3d SimWorld::box_angular_velocity() const {
  const btVector3 w = bt_->box->getAngularVelocity();
  return {w.x(), w.y(), w.z()};
}

std::vector<Contact> SimWorld::contacts() const {
  std::vector<Contact> out;
  auto name_of = [&](const btCollisionObject* o) {
    auto it = bt_->names.find(o);
    if (it != bt_->names.end()) return it->second;
    return robot_->link_of(o);
  };
  btCollisionDispatcher& d = const_cast<btCollisionDispatcher&>(bt_->dispatcher);
  for (int i = 0; i < d.getNumManifolds(); ++i) {
    const btPersistentManifold* m = d.getManifoldByIndexInternal(i);
    for (int k = 0; k < m->getNumContacts(); ++k) {
      const btManifoldPoint& p = m->getContactPoint(k);
      if (p.getDistance() > 1e-3) continue;
      Contact c;
      c.body_a = name_of(m->getBody0());
      c.body_b = name_of(m->getBody1());
      const btVector3 pos = p.getPositionWorldOnB(), n = p.m_normalWorldOnB;
      c.position = {pos.x(), pos.y(), pos.z()};
      c.normal = {n.x(), n.y(), n.z()};
      c.normal_force = p.getAppliedImpulse() / options_.dt;
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace vsgrasp::sim
