// The nominal model's reach check (reach.hpp).
#include "stages/reach.hpp"

#include "vsgrasp/robot_model/inverse_kinematics.hpp"

namespace vsgrasp::servo::stages {

double reach_error(const StageContext& c, const vpHomogeneousMatrix& tMh) {
  const ServoConfig& k = c.config;
  Eigen::VectorXd seed = Eigen::Map<const Eigen::VectorXd>(k.arm_ik_seed, 5);
  if (c.offset.arm_taught.size() == 5)
    for (Eigen::Index i = 0; i < 5; ++i) seed[i] = c.offset.arm_taught[static_cast<std::size_t>(i)];
  IkOptions o;
  o.weights = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(k.grasp_ik_weights);
  const IkResult holding_yaw = solve_ik(c.kin.gripper(), to_eigen(tMh), seed, o);
  o.weights[5] = k.control_rotation_z ? k.grasp_ik_weights[3] : k.grasp_ik_free_yaw_weight;
  return solve_ik(c.kin.gripper(), to_eigen(tMh), holding_yaw.q, o).position_error;
}

}  // namespace vsgrasp::servo::stages
