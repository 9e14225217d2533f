#include "vsgrasp/robot_model/robot_model.hpp"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "vsgrasp/robot_model/urdf_pose.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace vsgrasp {


Eigen::Isometry3d to_isometry(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = xyz;
  return T;
}

Eigen::Isometry3d joint_motion(const JointInfo& j, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (j.type == JointInfo::Type::Prismatic)
    M.translation() = j.axis * q;
  else if (j.type == JointInfo::Type::Revolute || j.type == JointInfo::Type::Continuous)
    M.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  return M;
}

std::shared_ptr<const RobotModel> RobotModel::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RobotModelError(path + ": cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), path);
}

namespace {
// Refuses joints that do not form a tree (a link with two parent joints, or a
// cycle) before urdfdom sees them: urdfdom refuses them too, but only after
// linking the cycle with shared pointers, which it then leaks.
void check_joint_tree(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) return;  // urdfdom reports it
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) return;
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (const auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const auto* p = j->FirstChildElement("parent");
    const auto* c = j->FirstChildElement("child");
    const char* pl = p ? p->Attribute("link") : nullptr;
    const char* cl = c ? c->Attribute("link") : nullptr;
    if (!pl || !cl) continue;  // urdfdom reports it
    if (!parent_of.emplace(cl, pl).second)
      throw RobotModelError(source + ": link '" + std::string(cl) + "' is the child of more than one joint");
  }
  for (const auto& kv : parent_of) {
    std::string link = kv.first;
    for (std::size_t steps = 0;; ++steps) {
      auto it = parent_of.find(link);
      if (it == parent_of.end()) break;
      if (steps > parent_of.size() || it->second == kv.first)
        throw RobotModelError(source + ": the joints form a cycle through link '" + kv.first + "'");
      link = it->second;
    }
  }
}
}  // namespace

std::shared_ptr<const RobotModel> RobotModel::from_string(const std::string& xml, const std::string& source) {
  check_joint_tree(xml, source);
  urdf::ModelInterfaceSharedPtr u;
  try {
    u = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw RobotModelError(source + ": invalid URDF: " + e.what());
  }
  if (!u) throw RobotModelError(source + ": invalid URDF (urdfdom could not parse it; see its message above)");
  if (!u->getRoot()) throw RobotModelError(source + ": URDF has no root link");

  auto m = std::shared_ptr<RobotModel>(new RobotModel());
  m->name_ = u->getName();
  m->source_ = source;
  m->root_ = u->getRoot()->name;
  for (const auto& kv : u->joints_) {
    const urdf::Joint& uj = *kv.second;
    JointInfo j;
    j.name = uj.name;
    j.parent_link = uj.parent_link_name;
    j.child_link = uj.child_link_name;
    j.origin = urdf_pose(uj.parent_to_joint_origin_transform);
    Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    switch (uj.type) {
      case urdf::Joint::REVOLUTE: j.type = JointInfo::Type::Revolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointInfo::Type::Continuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointInfo::Type::Prismatic; break;
      case urdf::Joint::FIXED: j.type = JointInfo::Type::Fixed; break;
      default: j.type = JointInfo::Type::Other; break;
    }
    if (j.type == JointInfo::Type::Other)
      throw RobotModelError(source + ": joint '" + j.name + "': only revolute, continuous, prismatic and fixed joints are supported");
    if (j.moving()) {
      if (axis.norm() < 1e-9) throw RobotModelError(source + ": joint '" + j.name + "' has a zero axis");
      j.axis = axis.normalized();
    }
    if (uj.limits) {
      j.lower = uj.limits->lower;
      j.upper = uj.limits->upper;
      j.max_velocity = uj.limits->velocity;
      j.max_effort = uj.limits->effort;
    }
    if (j.type == JointInfo::Type::Continuous) {
      j.lower = -std::numeric_limits<double>::infinity();
      j.upper = std::numeric_limits<double>::infinity();
    }
    if ((j.type == JointInfo::Type::Revolute || j.type == JointInfo::Type::Prismatic) && !(j.lower <= j.upper))
      throw RobotModelError(source + ": joint '" + j.name + "' has lower limit above upper limit");
    if (uj.dynamics) j.damping = uj.dynamics->damping;
    if (uj.mimic) {
      j.mimic_joint = uj.mimic->joint_name;
      j.mimic_multiplier = uj.mimic->multiplier;
      j.mimic_offset = uj.mimic->offset;
    }
    m->parent_joint_of_link_[j.child_link] = j.name;
    m->joints_[j.name] = j;
  }
  for (const auto& kv : m->joints_)
    if (!kv.second.mimic_joint.empty() && !m->joints_.count(kv.second.mimic_joint))
      throw RobotModelError(source + ": joint '" + kv.first + "' mimics unknown joint '" + kv.second.mimic_joint + "'");
  m->urdf_ = u;
  return m;
}

bool RobotModel::has_link(const std::string& link) const { return urdf_->getLink(link) != nullptr; }

const JointInfo& RobotModel::joint(const std::string& name) const {
  auto it = joints_.find(name);
  if (it == joints_.end()) throw RobotModelError(source_ + ": no joint '" + name + "'");
  return it->second;
}

const JointInfo* RobotModel::parent_joint(const std::string& link) const {
  auto it = parent_joint_of_link_.find(link);
  return it == parent_joint_of_link_.end() ? nullptr : &joints_.at(it->second);
}

KinematicChain RobotModel::chain(const std::string& base_link, const std::string& tip_link) const {
  if (!has_link(base_link)) throw RobotModelError(source_ + ": no link '" + base_link + "'");
  if (!has_link(tip_link)) throw RobotModelError(source_ + ": no link '" + tip_link + "'");
  std::vector<const JointInfo*> path;  // tip -> base
  std::string link = tip_link;
  while (link != base_link) {
    const JointInfo* j = parent_joint(link);
    if (!j) throw RobotModelError(source_ + ": link '" + base_link + "' is not an ancestor of '" + tip_link + "'");
    path.push_back(j);
    link = j->parent_link;
  }
  KinematicChain c;
  c.base_ = base_link;
  c.tip_ = tip_link;
  Eigen::Isometry3d acc = Eigen::Isometry3d::Identity();
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const JointInfo* j = *it;
    acc = acc * j->origin;
    if (j->moving()) {
      c.elements_.push_back({acc, j});
      c.names_.push_back(j->name);
      acc = Eigen::Isometry3d::Identity();
    }
  }
  c.tail_ = acc;
  return c;
}

Eigen::Isometry3d RobotModel::fixed_transform(const std::string& base_link, const std::string& tip_link) const {
  const KinematicChain c = chain(base_link, tip_link);
  if (c.dof() != 0)
    throw RobotModelError(source_ + ": moving joints between '" + base_link + "' and '" + tip_link + "'");
  return c.fk(Eigen::VectorXd());
}

Eigen::VectorXd KinematicChain::lower() const {
  Eigen::VectorXd v(dof());
  for (std::size_t i = 0; i < dof(); ++i) v[static_cast<Eigen::Index>(i)] = elements_[i].joint->lower;
  return v;
}
Eigen::VectorXd KinematicChain::upper() const {
  Eigen::VectorXd v(dof());
  for (std::size_t i = 0; i < dof(); ++i) v[static_cast<Eigen::Index>(i)] = elements_[i].joint->upper;
  return v;
}
Eigen::VectorXd KinematicChain::max_velocity() const {
  Eigen::VectorXd v(dof());
  for (std::size_t i = 0; i < dof(); ++i) v[static_cast<Eigen::Index>(i)] = elements_[i].joint->max_velocity;
  return v;
}

Eigen::Isometry3d KinematicChain::fk(const Eigen::VectorXd& q) const {
  if (static_cast<std::size_t>(q.size()) != dof())
    throw RobotModelError("chain " + base_ + " -> " + tip_ + " has " + std::to_string(dof()) + " joints, got " +
                          std::to_string(q.size()) + " values");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < dof(); ++i)
    T = T * elements_[i].before * joint_motion(*elements_[i].joint, q[static_cast<Eigen::Index>(i)]);
  return T * tail_;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> KinematicChain::jacobian_base(const Eigen::VectorXd& q) const {
  const Eigen::Isometry3d Ttip = fk(q);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, static_cast<Eigen::Index>(dof()));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < dof(); ++i) {
    const JointInfo& j = *elements_[i].joint;
    T = T * elements_[i].before;  // joint frame; the axis is fixed in it
    const Eigen::Vector3d z = T.linear() * j.axis;
    const Eigen::Index c = static_cast<Eigen::Index>(i);
    if (j.type == JointInfo::Type::Prismatic) {
      J.block<3, 1>(0, c) = z;
      J.block<3, 1>(3, c).setZero();
    } else {
      J.block<3, 1>(0, c) = z.cross(Ttip.translation() - T.translation());
      J.block<3, 1>(3, c) = z;
    }
    T = T * joint_motion(j, q[c]);
  }
  return J;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> KinematicChain::jacobian_tip(const Eigen::VectorXd& q) const {
  const Eigen::Matrix3d Rt = fk(q).linear().transpose();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J = jacobian_base(q);
  if (dof() == 0) return J;  // 6x0: Eigen's row blocks of an empty matrix offset a null pointer
  J.topRows<3>() = Rt * J.topRows<3>();
  J.bottomRows<3>() = Rt * J.bottomRows<3>();
  return J;
}

}  // namespace vsgrasp
