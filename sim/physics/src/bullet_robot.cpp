#include "vsgrasp/sim_physics/bullet_robot.hpp"

#include <urdf_model/model.h>

#include "vsgrasp/robot_model/urdf_pose.hpp"

#include <cmath>
#include <algorithm>
#include <deque>

namespace vsgrasp::sim {

Eigen::Isometry3d to_eigen(const btTransform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) T.linear()(i, j) = b[i][j];
  T.translation() = Eigen::Vector3d(t.getOrigin().x(), t.getOrigin().y(), t.getOrigin().z());
  return T;
}

btTransform to_bullet(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  btMatrix3x3 b(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(b, btVector3(T.translation().x(), T.translation().y(), T.translation().z()));
}

namespace {

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

btQuaternion bt_quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}


// Everything gathered for one Bullet link (or the base, index 0).
struct LinkBuild {
  std::string link;                 // URDF link carrying the moving joint (or the root)
  int parent_build = -1;            // index in the build list
  const JointInfo* joint = nullptr;
  Eigen::Isometry3d parent_M_joint = Eigen::Isometry3d::Identity();  // in the parent's link frame
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about com, link axes
  struct Shape {
    std::string link;
    Eigen::Isometry3d link_M_shape;
    urdf::GeometrySharedPtr geometry;
  };
  std::vector<Shape> shapes;
  std::vector<std::pair<std::string, Eigen::Isometry3d>> members;  // URDF links and their pose here
};

bool has_physics(const urdf::Link& l) { return l.inertial || !l.collision_array.empty(); }

bool subtree_physical(const urdf::Link& l) {
  if (has_physics(l)) return true;
  for (const auto& c : l.child_links)
    if (subtree_physical(*c)) return true;
  return false;
}

void add_mass(LinkBuild& b, const urdf::Link& l, const Eigen::Isometry3d& link_M_member) {
  if (!l.inertial || l.inertial->mass <= 0) return;
  const auto& in = *l.inertial;
  const Eigen::Isometry3d Ti = link_M_member * urdf_pose(in.origin);
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Matrix3d Ir = Ti.linear() * I * Ti.linear().transpose();
  const double m0 = b.mass, m1 = in.mass;
  const Eigen::Vector3d c0 = b.com, c1 = Ti.translation();
  const Eigen::Vector3d c = (m0 * c0 + m1 * c1) / (m0 + m1);
  auto shift = [](double m, const Eigen::Vector3d& d) {
    return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  b.inertia = b.inertia + shift(m0, c0 - c) + Ir + shift(m1, c1 - c);
  b.mass = m0 + m1;
  b.com = c;
}

std::unique_ptr<btCollisionShape> make_shape(const urdf::Geometry& g, const std::string& link, const std::string& src) {
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      return std::make_unique<btBoxShape>(btVector3(b.dim.x / 2, b.dim.y / 2, b.dim.z / 2));
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      return std::make_unique<btCylinderShapeZ>(btVector3(c.radius, c.radius, c.length / 2));
    }
    case urdf::Geometry::SPHERE:
      return std::make_unique<btSphereShape>(static_cast<const urdf::Sphere&>(g).radius);
    default:
      throw RobotModelError(src + ": link '" + link + "': only box, cylinder and sphere collision shapes are supported");
  }
}

}  // namespace

BulletRobot::BulletRobot(std::shared_ptr<const RobotModel> model, btMultiBodyDynamicsWorld* world,
                         const Eigen::Isometry3d& world_M_root, const RobotBuildOptions& opt)
    : model_(std::move(model)), world_(world) {
  const urdf::ModelInterface& u = *model_->urdf();
  const std::string& src = model_->source();
  std::vector<LinkBuild> builds(1);
  builds[0].link = u.getRoot()->name;

  struct Item {
    urdf::LinkConstSharedPtr link;
    int owner;
    Eigen::Isometry3d owner_M_link;
  };
  std::deque<Item> queue{{u.getRoot(), 0, Eigen::Isometry3d::Identity()}};
  while (!queue.empty()) {
    const Item it = queue.front();
    queue.pop_front();
    {
      LinkBuild& b = builds[static_cast<std::size_t>(it.owner)];
      b.members.emplace_back(it.link->name, it.owner_M_link);
      add_mass(b, *it.link, it.owner_M_link);
      for (const auto& c : it.link->collision_array)
        if (c && c->geometry) b.shapes.push_back({it.link->name, it.owner_M_link * urdf_pose(c->origin), c->geometry});
    }
    for (const auto& child : it.link->child_links) {
      const JointInfo& j = *model_->parent_joint(child->name);
      if (j.moving() && subtree_physical(*child)) {
        LinkBuild nb;
        nb.link = child->name;
        nb.parent_build = it.owner;
        nb.joint = &j;
        nb.parent_M_joint = it.owner_M_link * j.origin;
        builds.push_back(std::move(nb));
        queue.push_back({child, static_cast<int>(builds.size()) - 1, Eigen::Isometry3d::Identity()});
      } else {
        // Fixed joints merge into the owner; a moving joint with nothing
        // physical below it (the virtual RHand) is a frame at q = 0.
        queue.push_back({child, it.owner, it.owner_M_link * j.origin});
      }
    }
  }

  const int n_links = static_cast<int>(builds.size()) - 1;
  const LinkBuild& base = builds[0];
  auto diag = [](const LinkBuild& b) {
    // Bullet wants principal moments; links are built with diagonal inertias
    // in link axes, merged ones keep only the diagonal (small coupling lost).
    Eigen::Vector3d d = b.inertia.diagonal();
    for (int i = 0; i < 3; ++i) d[i] = std::max(d[i], 1e-7);
    return btVector3(d.x(), d.y(), d.z());
  };
  body_ = new btMultiBody(n_links, base.mass, diag(base), /*fixedBase=*/true, /*canSleep=*/false);
  Eigen::Isometry3d world_M_basecom = world_M_root * Eigen::Translation3d(base.com);
  body_->setBaseWorldTransform(to_bullet(world_M_basecom));

  for (int i = 1; i <= n_links; ++i) {
    const LinkBuild& b = builds[static_cast<std::size_t>(i)];
    const LinkBuild& p = builds[static_cast<std::size_t>(b.parent_build)];
    if (b.mass <= 0) throw RobotModelError(src + ": link '" + b.link + "' on moving joint '" + b.joint->name + "' has no mass");
    const int parent_index = b.parent_build - 1;
    // Link COM frame: the link frame translated to its COM (same axes).
    const Eigen::Matrix3d parent_R_this = b.parent_M_joint.linear();
    const btQuaternion rot_parent_to_this = bt_quat(parent_R_this.transpose());
    const btVector3 parent_com_to_pivot = bt(b.parent_M_joint.translation() - p.com);
    const btVector3 pivot_to_com = bt(b.com);
    const btVector3 axis = bt(b.joint->axis);
    if (b.joint->type == JointInfo::Type::Prismatic)
      body_->setupPrismatic(i - 1, b.mass, diag(b), parent_index, rot_parent_to_this, axis, parent_com_to_pivot,
                            pivot_to_com, true);
    else
      body_->setupRevolute(i - 1, b.mass, diag(b), parent_index, rot_parent_to_this, axis, parent_com_to_pivot,
                           pivot_to_com, true);
  }
  body_->finalizeMultiDof();
  body_->setHasSelfCollision(false);
  body_->setLinearDamping(0.0);
  body_->setAngularDamping(0.0);
  body_->setUseGyroTerm(true);
  world_->addMultiBody(body_);

  // Anchors: every URDF link relative to the COM frame it moves with.
  for (int i = 0; i <= n_links; ++i)
    for (const auto& [name, owner_M_link] : builds[static_cast<std::size_t>(i)].members)
      anchors_[name] = {i - 1, Eigen::Translation3d(-builds[static_cast<std::size_t>(i)].com) * owner_M_link};

  // Colliders.
  for (int i = 0; i <= n_links; ++i) {
    const LinkBuild& b = builds[static_cast<std::size_t>(i)];
    if (b.shapes.empty()) continue;
    auto compound = std::make_unique<btCompoundShape>();
    for (const auto& s : b.shapes) {
      auto shape = make_shape(*s.geometry, s.link, src);
      compound->addChildShape(to_bullet(Eigen::Translation3d(-b.com) * s.link_M_shape), shape.get());
      shapes_.push_back(std::move(shape));
    }
    auto* col = new btMultiBodyLinkCollider(body_, i - 1);
    col->setCollisionShape(compound.get());
    shapes_.push_back(std::move(compound));
    const bool finger = b.link.find("Finger") != std::string::npos || b.link.find("Thumb") != std::string::npos;
    col->setFriction(finger ? opt.finger_friction : opt.friction);
    col->setRollingFriction(0.0);
    col->setRestitution(0.0);
    world_->addCollisionObject(col, opt.collision_group, opt.collision_mask);
    if (i == 0)
      body_->setBaseCollider(col);
    else
      body_->getLink(i - 1).m_collider = col;
    colliders_.push_back(col);
    collider_link_[col] = b.link;
  }

  // Joints: limit constraints and motors.
  for (int i = 1; i <= n_links; ++i) {
    const LinkBuild& b = builds[static_cast<std::size_t>(i)];
    Joint j;
    j.info = b.joint;
    j.link = i - 1;
    if (b.joint->type != JointInfo::Type::Continuous && std::isfinite(b.joint->lower) && std::isfinite(b.joint->upper)) {
      auto lim = std::make_unique<btMultiBodyJointLimitConstraint>(body_, j.link, b.joint->lower, b.joint->upper);
      j.limit = lim.get();
      world_->addMultiBodyConstraint(lim.get());
      constraints_.push_back(std::move(lim));
    }
    auto motor = std::make_unique<btMultiBodyJointMotor>(body_, j.link, 0.0, 0.0);
    j.motor = motor.get();
    world_->addMultiBodyConstraint(motor.get());
    constraints_.push_back(std::move(motor));
    joints_[b.joint->name] = j;
    joint_names_.push_back(b.joint->name);
  }
  world_M_com_.assign(static_cast<std::size_t>(n_links) + 1, Eigen::Isometry3d::Identity());
  update_poses();
}

BulletRobot::~BulletRobot() {
  for (auto& c : constraints_) world_->removeMultiBodyConstraint(c.get());
  for (auto* col : colliders_) {
    world_->removeCollisionObject(col);
    delete col;
  }
  world_->removeMultiBody(body_);
  delete body_;
}

const BulletRobot::Joint& BulletRobot::joint(const std::string& name) const {
  auto it = joints_.find(name);
  if (it == joints_.end()) throw RobotModelError("no simulated joint '" + name + "'");
  return it->second;
}

double BulletRobot::position(const std::string& name) const { return body_->getJointPos(joint(name).link); }
double BulletRobot::velocity(const std::string& name) const { return body_->getJointVel(joint(name).link); }

double BulletRobot::effort(const std::string& name, double dt) const {
  const Joint& j = joint(name);
  return j.motor->getAppliedImpulse(0) / dt;
}

void BulletRobot::reset_joint(const std::string& name, double q, double qdot) {
  const Joint& j = joint(name);
  body_->setJointPos(j.link, q);
  body_->setJointVel(j.link, qdot);
}

void BulletRobot::command_velocity(const std::string& name, double qdot, double max_effort, double dt) {
  const Joint& j = joint(name);
  j.motor->setVelocityTarget(qdot, 1.0);
  j.motor->setMaxAppliedImpulse(max_effort * dt);
}

void BulletRobot::command_position(const std::string& name, double q, double gain, double max_velocity,
                                   double max_effort, double dt) {
  const double v = std::clamp(gain * (q - position(name)), -max_velocity, max_velocity);
  command_velocity(name, v, max_effort, dt);
}

void BulletRobot::update_poses() {
  // Colliders follow the joints (after a reset_joint too, not only after a step).
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  body_->forwardKinematics(world_to_local, local_origin);
  body_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  world_M_com_[0] = to_eigen(body_->getBaseWorldTransform());
  for (int i = 0; i < body_->getNumLinks(); ++i) {
    const btMultibodyLink& l = body_->getLink(i);
    // Featherstone keeps each link's rotation (parent -> this) and the COM
    // offset; compose them down the tree (parents come first).
    const int p = l.m_parent;
    const Eigen::Isometry3d& world_M_parent = world_M_com_[static_cast<std::size_t>(p + 1)];
    const btQuaternion& q = l.m_cachedRotParentToThis;  // rotates parent vectors into this frame
    Eigen::Isometry3d parent_M_this = Eigen::Isometry3d::Identity();
    parent_M_this.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix().transpose();
    const btVector3& r = l.m_cachedRVector;  // parent COM -> this COM, in this frame
    parent_M_this.translation() = parent_M_this.linear() * Eigen::Vector3d(r.x(), r.y(), r.z());
    world_M_com_[static_cast<std::size_t>(i + 1)] = world_M_parent * parent_M_this;
  }
}

Eigen::Isometry3d BulletRobot::link_pose(const std::string& urdf_link) const {
  auto it = anchors_.find(urdf_link);
  if (it == anchors_.end()) throw RobotModelError("no link '" + urdf_link + "'");
  return world_M_com_[static_cast<std::size_t>(it->second.bullet_link + 1)] * it->second.com_M_link;
}

std::string BulletRobot::link_of(const btCollisionObject* obj) const {
  auto it = collider_link_.find(obj);
  return it == collider_link_.end() ? std::string() : it->second;
}

}  // namespace vsgrasp::sim
