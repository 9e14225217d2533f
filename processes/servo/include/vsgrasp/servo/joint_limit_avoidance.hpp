#pragma once
// Joint-limit avoidance as a secondary task through the large projection
// operator of Marey and Chaumette ("A new large projection operator for the
// redundancy framework", ICRA 2010), written here because ViSP 3.5's
// vpServo::secondaryTaskJointLimitAvoidance skips the correction of a joint
// whenever |qdot_i| / |(P g)_i| >= 1 (docs/architecture.md, "Departures from the paper").
//
// The primary task e (size k) with Jacobian J (k x n) commands q1 = -lambda J^+ e.
// The projector onto motions that leave the decrease of ||e|| unchanged is
//   P_||e|| = I - J^T e e^T J / (e^T J J^T e),
// of rank n - 1 even when J has full rank n, so one redundant direction is
// always left while the error is not zero. Near convergence the operator is
// blended into the classical projector P_e = I - J^+ J, which keeps the
// primary task's exponential decay:
//   P = s(||e||) P_||e|| + (1 - s(||e||)) P_e,  s = 1 / (1 + exp(-12 (||e|| / e0 - 0.5)))
// The avoidance for joint i: with the range [qmin, qmax], activation zone
// rho * range from each limit, and a critical bound rho1 inside it, a joint in
// its activation zone that moves towards its limit gets
//   q2 = c_i P e_i,  c_i = -f_i (q1)_i / (P e_i)_i
// where f_i rises smoothly from 0 at the start of the zone to (1 + lambda_tune)
// at the critical bound, so that the joint's velocity towards the limit is
// cancelled, then reversed, before it reaches the critical bound. A joint whose
// (P e_i)_i is too small for a correction is reported as not correctable.
#include <Eigen/Core>
#include <vector>

namespace vsgrasp::servo {

struct JointLimitAvoidanceOptions {
  double rho = 0.1;           // activation zone: fraction of the range at each end
  double rho1 = 0.3;          // critical bound: this fraction of the way into the activation zone
  double lambda_tune = 0.7;   // how strongly the velocity is reversed at the critical bound
  double e0 = 0.01;           // ||e|| below which the classical projector takes over
  double min_projection = 1e-3;  // |(P e_i)_i| below which a joint cannot be corrected
};
// Zones of joint i with range d = qmax - qmin:
//   activation starts at qmin + rho d (lower) and qmax - rho d (upper);
//   critical bound at qmin + rho (1 - rho1) d and qmax - rho (1 - rho1) d.

struct JointLimitAvoidanceResult {
  Eigen::VectorXd q2;                 // secondary term added to q1
  Eigen::MatrixXd P;                  // projector used
  std::vector<int> active;            // joints corrected this cycle
  std::vector<int> not_correctable;   // in the zone, moving towards the limit, no correction possible
};

// The large projection operator P_||e|| alone (identity for e = 0 or J^T e = 0).
Eigen::MatrixXd large_projection_operator(const Eigen::MatrixXd& J, const Eigen::VectorXd& e);
// The blended projector of the header comment.
Eigen::MatrixXd blended_projection_operator(const Eigen::MatrixXd& J, const Eigen::VectorXd& e, double e0);

JointLimitAvoidanceResult joint_limit_avoidance(const Eigen::MatrixXd& J, const Eigen::VectorXd& e,
                                                const Eigen::VectorXd& q, const Eigen::VectorXd& q1,
                                                const Eigen::VectorXd& qmin, const Eigen::VectorXd& qmax,
                                                const JointLimitAvoidanceOptions& o = {});

// The rates of a task J qdot = v (ARM_PREPARE's resolved-rate moves) kept off
// the limits: a joint heading towards a limit may close at most
// gain * (distance - margin) per second (none within margin of it); each joint
// that the bound clamps is held at its bound and the rest of v is solved again
// on the other joints (least squares), until no free joint breaks its bound.
// The projector of the secondary task above does not apply: with 5 joints and
// a 6-row task there is no null space to move in.
Eigen::VectorXd rates_off_limits(const Eigen::MatrixXd& J, const Eigen::VectorXd& v, const Eigen::VectorXd& qdot,
                                 const Eigen::VectorXd& q, const Eigen::VectorXd& qmin, const Eigen::VectorXd& qmax,
                                 double margin, double gain);

// Smallest distance of q to its limits (rad), over all joints.
double min_joint_limit_margin(const Eigen::VectorXd& q, const Eigen::VectorXd& qmin, const Eigen::VectorXd& qmax);
// The critical bounds of the options, per joint.
void critical_bounds(const Eigen::VectorXd& qmin, const Eigen::VectorXd& qmax, const JointLimitAvoidanceOptions& o,
                     Eigen::VectorXd* lower, Eigen::VectorXd* upper);

}  // namespace vsgrasp::servo
