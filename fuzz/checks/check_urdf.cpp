// The robot's URDF: common/robot_model's RobotModel (urdfdom parses, the model
// builder keeps what it can use), then every chain from the root link, as the
// servo's nominal model and the simulator ask for them. Documented error:
// RobotModelError.
#include <cmath>

#include "contract.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"

namespace vsgrasp::fuzz {

void check_urdf(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  const char* s = "urdf";
  std::shared_ptr<const RobotModel> model;
  if (!value_or_documented_error<RobotModelError>(s, [&] { model = RobotModel::from_string(xml, "fuzz.urdf"); }))
    return;
  require(model != nullptr, s, "no model and no error");
  for (const auto& [name, j] : model->joints()) {
    require(j.origin.matrix().allFinite(), s, "joint '" + name + "': non-finite origin accepted");
    if (j.moving()) require(std::abs(j.axis.norm() - 1) < 1e-9, s, "joint '" + name + "': axis not unit");
    if (j.type == JointInfo::Type::Revolute || j.type == JointInfo::Type::Prismatic)
      require(std::isfinite(j.lower) && std::isfinite(j.upper) && j.lower <= j.upper, s,
              "joint '" + name + "': limits [" + std::to_string(j.lower) + ", " + std::to_string(j.upper) + "] accepted");
    require(std::isfinite(j.max_velocity) && j.max_velocity >= 0, s, "joint '" + name + "': velocity limit accepted");
    require(std::isfinite(j.max_effort) && j.max_effort >= 0, s, "joint '" + name + "': effort limit accepted");
  }
  // Every link below the root: its chain, forward kinematics and Jacobian at
  // the joints' zero (clamped into the limits).
  std::vector<std::string> links = {model->root_link()};
  for (const auto& [name, j] : model->joints()) links.push_back(j.child_link);
  for (const std::string& link_name : links) {
    value_or_documented_error<RobotModelError>(s, [&] {
      const KinematicChain c = model->chain(model->root_link(), link_name);
      Eigen::VectorXd q(static_cast<Eigen::Index>(c.dof()));
      for (std::size_t i = 0; i < c.dof(); ++i) {
        const JointInfo& j = c.joint(i);
        q[static_cast<Eigen::Index>(i)] = std::isfinite(j.lower) ? std::min(std::max(0.0, j.lower), j.upper) : 0.0;
      }
      const Eigen::Isometry3d T = c.fk(q);
      const auto J = c.jacobian_tip(q);
      (void)T;
      (void)J;
    });
  }
}

}  // namespace vsgrasp::fuzz
