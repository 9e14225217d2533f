#pragma once
// The nominal kinematic model of the robot, read from its URDF (urdfdom):
// joint limits and velocity limits, forward kinematics and Jacobians of any
// serial chain (torso -> r_wrist for the arm's eJe, torso -> camera through the
// head). The servo uses it; the simulator builds its physics from the same URDF.
#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace vsgrasp {

class RobotModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct JointInfo {
  enum class Type { Revolute, Continuous, Prismatic, Fixed, Other };
  std::string name;
  Type type = Type::Fixed;
  std::string parent_link, child_link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link -> joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();            // in the joint frame, unit
  double lower = 0, upper = 0;    // position limits (rad or m); +-inf for continuous
  double max_velocity = 0;        // rad/s or m/s
  double max_effort = 0;          // N m or N
  double damping = 0;
  std::string mimic_joint;        // non-empty: q = multiplier * q_mimic + offset
  double mimic_multiplier = 1, mimic_offset = 0;
  bool moving() const { return type == Type::Revolute || type == Type::Continuous || type == Type::Prismatic; }
};

// A serial chain from a base link to a tip link; its moving joints in order.
class KinematicChain {
 public:
  struct Element {
    Eigen::Isometry3d before = Eigen::Isometry3d::Identity();  // fixed transform before the joint
    const JointInfo* joint = nullptr;                           // the moving joint
  };

  const std::string& base_link() const { return base_; }
  const std::string& tip_link() const { return tip_; }
  std::size_t dof() const { return elements_.size(); }
  const std::vector<std::string>& joint_names() const { return names_; }
  const JointInfo& joint(std::size_t i) const { return *elements_.at(i).joint; }
  Eigen::VectorXd lower() const;
  Eigen::VectorXd upper() const;
  Eigen::VectorXd max_velocity() const;

  // base_M_tip for joint values q (size dof()). Throws on a wrong size.
  Eigen::Isometry3d fk(const Eigen::VectorXd& q) const;
  // Geometric Jacobian: twist (v of the tip origin, omega) in the base frame.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_base(const Eigen::VectorXd& q) const;
  // ViSP's eJe: the tip's twist expressed in the tip frame.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_tip(const Eigen::VectorXd& q) const;

 private:
  friend class RobotModel;
  std::string base_, tip_;
  std::vector<Element> elements_;
  Eigen::Isometry3d tail_ = Eigen::Isometry3d::Identity();  // fixed transform after the last joint
  std::vector<std::string> names_;
};

class RobotModel {
 public:
  // Parses the URDF; throws RobotModelError naming the file and the problem.
  static std::shared_ptr<const RobotModel> load(const std::string& urdf_path);
  static std::shared_ptr<const RobotModel> from_string(const std::string& xml, const std::string& name);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::string& root_link() const { return root_; }
  bool has_link(const std::string& link) const;
  bool has_joint(const std::string& joint) const { return joints_.count(joint) > 0; }
  const JointInfo& joint(const std::string& name) const;  // throws if unknown
  const std::map<std::string, JointInfo>& joints() const { return joints_; }
  // Joint that has `link` as child, or nullptr for the root.
  const JointInfo* parent_joint(const std::string& link) const;

  // The chain from base_link down to tip_link (base must be an ancestor).
  KinematicChain chain(const std::string& base_link, const std::string& tip_link) const;
  // Fixed transform base_M_tip when no moving joint lies between them.
  Eigen::Isometry3d fixed_transform(const std::string& base_link, const std::string& tip_link) const;

  std::shared_ptr<const urdf::ModelInterface> urdf() const { return urdf_; }

 private:
  std::string name_, source_, root_;
  std::map<std::string, JointInfo> joints_;
  std::map<std::string, std::string> parent_joint_of_link_;
  std::shared_ptr<const urdf::ModelInterface> urdf_;
};

// Rotation or translation of a moving joint for position q.
Eigen::Isometry3d joint_motion(const JointInfo& j, double q);
Eigen::Isometry3d to_isometry(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

}  // namespace vsgrasp
