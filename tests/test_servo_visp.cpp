// Where the servo keeps its own maths instead of ViSP 3.5's, the reason, as
// tests that fail once ViSP behaves (and where it uses ViSP's, that the
// conversion is exact):
// - vpServo::getLargeP() blends the large projection operator into the
//   classical I - J^+J with fixed bounds on ||e|| (0.1 and 0.7): in metres and
//   radians that is every stage-2 error, and stage 2's task is square, so the
//   operator is zero and no secondary task can act. Ours keeps one direction.
// - vpServo::secondaryTaskJointLimitAvoidance() leaves a joint uncorrected
//   when |qdot_i| >= |(P g_i)_i|, i.e. exactly when it moves fast towards its
//   limit. Ours corrects it.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>
#include <visp3/core/vpEigenConversion.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpServo.h>

#include "servo_world.hpp"
#include "vsgrasp/servo/joint_limit_avoidance.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;

namespace {

// Stage 2's task as ArmPbvs builds it: t and theta u x, y of h*Mh, the arm's
// eJe and hVe of the nominal model; 5 features, 5 joints.
struct Stage2Task {
  vpServo task;
  vpFeatureTranslation t{vpFeatureTranslation::cdMc}, td{vpFeatureTranslation::cdMc};
  vpFeatureThetaU tu{vpFeatureThetaU::cdRc}, tud{vpFeatureThetaU::cdRc};
  Stage2Task(const test::ServoWorld& w, const vpHomogeneousMatrix& hsMh) {
    td.buildFrom(vpHomogeneousMatrix());
    tud.buildFrom(vpHomogeneousMatrix());
    t.buildFrom(hsMh);
    tu.buildFrom(hsMh);
    task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
    task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
    task.addFeature(t, td);
    task.addFeature(tu, tud, vpFeatureThetaU::selectTUx() | vpFeatureThetaU::selectTUy());
    task.set_cVe(vpVelocityTwistMatrix(w.kin.eMh().inverse()));
    vpMatrix eJe;
    vp::eigen2visp(Eigen::MatrixXd(w.kin.arm().jacobian_tip(w.arm)), eJe);
    task.set_eJe(eJe);
    task.setLambda(0.5);
    task.computeControlLaw();
  }
  // ViSP's secondary term P de2dt with its large projection operator (which
  // also leaves P for getLargeP()).
  Eigen::VectorXd visp_secondary(const Eigen::VectorXd& de2dt) {
    vpColVector v;
    vp::eigen2visp(de2dt, v);
    Eigen::VectorXd out;
    vp::visp2eigen(task.secondaryTask(v, true), out);
    return out;
  }
  Eigen::MatrixXd visp_P() const {
    Eigen::MatrixXd m;
    vp::visp2eigen(task.getLargeP(), m);
    return m;
  }
  Eigen::MatrixXd J() const {
    Eigen::MatrixXd m;
    vp::visp2eigen(task.getTaskJacobian(), m);
    return m;
  }
  Eigen::VectorXd e() const {
    Eigen::VectorXd v;
    vp::visp2eigen(task.getError(), v);
    return v;
  }
};

int rank(const Eigen::MatrixXd& P) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(P);
  return static_cast<int>((svd.singularValues().array() > 1e-6).count());
}

}  // namespace

TEST(ServoKeepsItsOwn, ViSPsLargeProjectionIsZeroForEveryStage2Error) {
  test::ServoWorld w;
  test::taught_offset_in(w);  // the arm at the grasp posture
  for (double err : {0.003, 0.01, 0.03, 0.07}) {
    // The hand err metres off (and 2 deg tilted), as in stage 2.
    Stage2Task s(w, vpHomogeneousMatrix(0.6 * err, -0.5 * err, 0.6 * err, 0.035, -0.01, 0.2));
    const Eigen::MatrixXd J = s.J();
    const Eigen::VectorXd e = s.e();
    ASSERT_EQ(J.rows(), 5);
    ASSERT_EQ(J.cols(), 5);
    const Eigen::VectorXd push = Eigen::VectorXd::Ones(5);  // any secondary motion
    EXPECT_LT(s.visp_secondary(push).norm(), 1e-9) << "|e| " << e.norm() << ": ViSP's secondary task now acts";
    ASSERT_EQ(s.visp_P().rows(), 5);
    EXPECT_LT(s.visp_P().norm(), 1e-9) << "|e| " << e.norm() << ": ViSP's operator is no longer zero";
    // Ours: rank 4 while the error is not tiny, and motions along it leave the decrease of ||e|| unchanged.
    const Eigen::MatrixXd P = blended_projection_operator(J, e, JointLimitAvoidanceOptions{}.e0);
    if (e.norm() > JointLimitAvoidanceOptions{}.e0) {
      EXPECT_EQ(rank(P), 4) << "|e| " << e.norm();
    }
    EXPECT_LT((e.transpose() * J * large_projection_operator(J, e)).norm(), 1e-9);
  }
  // Above its upper bound (0.7) ViSP's is the same operator as ours: only the blend differs.
  Stage2Task far(w, vpHomogeneousMatrix(0.5, -0.4, 0.4, 0.3, -0.2, 0.2));
  ASSERT_GT(far.e().norm(), 0.7);
  far.visp_secondary(Eigen::VectorXd::Ones(5));
  const Eigen::MatrixXd ours = large_projection_operator(far.J(), far.e());
  ASSERT_EQ(far.visp_P().rows(), 5);
  EXPECT_LT((far.visp_P() - ours).norm(), 1e-9);
  EXPECT_EQ(rank(ours), 4);
}

TEST(ServoKeepsItsOwn, ViSPsJointLimitTaskLeavesAFastJointUncorrected) {
  // A redundant task (2 features, 5 joints): both projectors leave room.
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  vpFeatureTranslation t(vpFeatureTranslation::cdMc), td(vpFeatureTranslation::cdMc);
  t.buildFrom(vpHomogeneousMatrix(0.02, -0.01, 0.0, 0, 0, 0));
  td.buildFrom(vpHomogeneousMatrix());
  vpServo task;
  task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
  task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  task.addFeature(t, td, vpFeatureTranslation::selectTx() | vpFeatureTranslation::selectTy());
  task.set_cVe(vpVelocityTwistMatrix());
  vpMatrix eJe(6, 5);
  for (unsigned r = 0; r < 6; ++r)
    for (unsigned c = 0; c < 5; ++c) eJe[r][c] = g(rng);
  task.set_eJe(eJe);
  task.setLambda(0.5);
  task.computeControlLaw();
  Eigen::MatrixXd J;
  Eigen::VectorXd e;
  vp::visp2eigen(task.getTaskJacobian(), J);
  vp::visp2eigen(task.getError(), e);
  // Joint 0 in its activation zone near its upper limit, moving towards it at 1 rad/s.
  const Eigen::VectorXd qmin = Eigen::VectorXd::Constant(5, -1.0), qmax = Eigen::VectorXd::Constant(5, 1.0);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(5), dq = Eigen::VectorXd::Constant(5, 0.05);
  q[0] = 0.85;  // zone from 0.8, critical bound 0.86
  dq[0] = 1.0;
  vpColVector vq, vdq, vmin, vmax;
  vp::eigen2visp(q, vq);
  vp::eigen2visp(dq, vdq);
  vp::eigen2visp(qmin, vmin);
  vp::eigen2visp(qmax, vmax);
  const vpColVector visp_q2 = task.secondaryTaskJointLimitAvoidance(vq, vdq, vmin, vmax);
  Eigen::MatrixXd P;
  vp::visp2eigen(task.getLargeP(), P);  // the operator it used
  ASSERT_EQ(P.rows(), 5);
  ASSERT_GT(std::abs(P(0, 0)), 0.05) << "the joint must be correctable";
  ASSERT_GE(std::abs(dq[0]), std::abs(P(0, 0))) << "the test's joint must be the fast case";
  EXPECT_LT(visp_q2.frobeniusNorm(), 1e-12) << "ViSP now corrects the joint";
  // The same joint moving slowly (|qdot_0| < |P_00|) is corrected: only the fast case is skipped.
  vpColVector slow = vdq;
  slow[0] = 0.5 * std::abs(P(0, 0));
  EXPECT_GT(task.secondaryTaskJointLimitAvoidance(vq, slow, vmin, vmax).frobeniusNorm(), 1e-3);
  // Ours cancels most of the joint's motion towards the limit, deep in the zone.
  const JointLimitAvoidanceResult ours = joint_limit_avoidance(J, e, q, dq, qmin, qmax);
  ASSERT_EQ(ours.active.size(), 1u);
  EXPECT_EQ(ours.active[0], 0);
  EXPECT_LT(dq[0] + ours.q2[0], 0.25 * dq[0]);
}

TEST(ServoUsesViSP, EigenConversionsAreExact) {
  const vpHomogeneousMatrix M(0.1, -0.2, 0.3, 0.4, -0.5, 0.6);
  const Eigen::Isometry3d T = to_eigen(M);
  const vpHomogeneousMatrix back = to_vp(T);
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) {
      EXPECT_EQ(back[r][c], M[r][c]);
      EXPECT_EQ(T.matrix()(r, c), M[r][c]);
    }
}
