// LIFT: the hand straight up by lift_height in Cartesian space (the nominal
// Jacobian), then held still for lift_hold; DONE. An RHand that opens below
// hand_closed_empty meanwhile means the object slipped out.
#include <Eigen/SVD>

#include "stages/stage.hpp"
#include "text.hpp"
#include "vsgrasp/servo/velocity_saturation.hpp"

namespace vsgrasp::servo::stages {

StageStep lift(const StageContext& c, LiftScratch& s) {
  using S = servo_status_t;
  const ServoConfig& k = c.config;
  const Eigen::VectorXd& q = c.in.robot.arm;
  StageStep step;
  const double lifted = c.kin.tMh(q)[2][3] - s.z0;
  if (c.in.robot.hand < k.hand_closed_empty) {
    step.next = Transition{S::STATE_FAILED, "the object slipped out of the hand while lifting (RHand " +
                                                fixed(c.in.robot.hand, 3) + ")"};
    return step;
  }
  if (lifted < k.lift_height && s.top_since == 0) {
    Eigen::Matrix<double, 6, 1> v;
    v << 0, 0, k.lift_speed, 0, 0, 0;
    const Eigen::MatrixXd J = c.kin.gripper().jacobian_base(q);
    step.motion.arm = saturate_keep_direction(J.completeOrthogonalDecomposition().solve(v),
                                              Eigen::VectorXd::Constant(5, k.arm_max_speed));
    return step;
  }
  if (s.top_since == 0) s.top_since = c.now;
  if (static_cast<double>(c.now - s.top_since) * 1e-6 >= k.lift_hold)
    step.next = Transition{S::STATE_DONE, "lifted " + fixed(lifted * 1e3, 0) + " mm and held " + fixed(k.lift_hold) + " s"};
  return step;
}

}  // namespace vsgrasp::servo::stages
