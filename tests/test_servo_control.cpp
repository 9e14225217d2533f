// Stage 2's control law on a kinematics-only loop: the nominal model drives,
// the "true" arm carries calibration offsets, the camera measures the true
// hand and object. And the joint-limit avoidance of the large projection operator.
#include <gtest/gtest.h>

#include <deque>
#include <random>

#include "servo_world.hpp"
#include "vsgrasp/robot_model/inverse_kinematics.hpp"
#include "vsgrasp/servo/arm_pbvs.hpp"
#include "vsgrasp/servo/hand_prediction.hpp"
#include "vsgrasp/servo/joint_history.hpp"
#include "vsgrasp/servo/joint_limit_avoidance.hpp"
#include "vsgrasp/servo/velocity_saturation.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;

namespace {

struct LoopResult {
  double final_t = 0, final_r = 0;  // m, rad (selected rotation components)
  double final_miss = 0;            // m, true hand vs true target
  int iterations = 0;
  bool limit_crossed = false;
  std::vector<double> norms;        // ||task error|| per cycle
  std::vector<double> gains;
  std::vector<bool> saturated;
};

// Runs ArmPbvs from the world's current arm towards cMh* = cMo oMh*.
LoopResult run_arm_loop(test::ServoWorld& w, const vpHomogeneousMatrix& oMh_star, int max_iter, double max_speed = 0.4) {
  ArmPbvs pbvs(w.kin.arm(), w.kin.eMh());
  LoopResult r;
  const Eigen::VectorXd lo = w.kin.arm().lower(), hi = w.kin.arm().upper();
  for (int k = 0; k < max_iter; ++k) {
    const Eigen::VectorXd q_reported = w.arm - w.arm_offset;
    const vpHomogeneousMatrix hsMh = ArmPbvs::hand_error(w.cMo(), oMh_star, w.cMh());
    const ArmPbvsOutput out = pbvs.compute(hsMh, q_reported);
    double scale = 1;
    const Eigen::VectorXd qdot = saturate_keep_direction(out.qdot, Eigen::VectorXd::Constant(5, max_speed), &scale);
    r.norms.push_back(out.task_error.norm());
    r.gains.push_back(out.gain);
    r.saturated.push_back(scale < 1);
    r.final_t = out.error.head<3>().norm();
    r.final_r = out.error.segment<2>(3).norm();
    r.iterations = k + 1;
    if (r.final_t < 0.001 && r.final_r < 0.0175) break;
    for (Eigen::Index i = 0; i < 5; ++i) {
      w.arm[i] += qdot[i] * w.dt;
      if (w.arm[i] < lo[i] || w.arm[i] > hi[i]) r.limit_crossed = true;
    }
  }
  const vpHomogeneousMatrix target = w.wMo * oMh_star;
  r.final_miss = translation_distance(target, w.wMh());
  return r;
}

}  // namespace

TEST(ArmPbvs, ConvergesFrom20RandomStartsWithCalibrationOffsets) {
  std::mt19937 rng(7);
  std::normal_distribution<double> offset(0.0, 0.0349);  // 2 deg
  std::uniform_real_distribution<double> perturb(-0.25, 0.25);
  test::ServoWorld base_world;
  const servo::GraspOffset taught = test::taught_offset_in(base_world);
  const Eigen::VectorXd q_grasp = base_world.arm;
  int converged = 0;
  for (int trial = 0; trial < 20; ++trial) {
    test::ServoWorld w = base_world;
    for (Eigen::Index i = 0; i < 5; ++i) w.arm_offset[i] = offset(rng);
    // The true hand starts above the grasp, anywhere within +-0.25 rad per joint.
    Eigen::VectorXd start = q_grasp;
    for (Eigen::Index i = 0; i < 5; ++i) start[i] += perturb(rng);
    const Eigen::VectorXd lo = w.kin.arm().lower(), hi = w.kin.arm().upper();
    start = start.cwiseMax(lo + Eigen::VectorXd::Constant(5, 0.15)).cwiseMin(hi - Eigen::VectorXd::Constant(5, 0.15));
    w.arm = start;
    const LoopResult r = run_arm_loop(w, taught.oMh_star, 600);
    EXPECT_LT(r.final_t, 0.001) << "trial " << trial;
    EXPECT_LT(r.final_r, 0.0175) << "trial " << trial;
    EXPECT_FALSE(r.limit_crossed) << "trial " << trial;
    EXPECT_LT(r.final_miss, 0.0015) << "trial " << trial;
    // Close to exponential: on unsaturated cycles, each step shrinks the error
    // by about exp(-lambda dt) (between exp(-2 lambda dt) and exp(-0.5 lambda dt)).
    int checked = 0, within = 0, increases = 0;
    for (std::size_t k = 0; k + 1 < r.norms.size(); ++k) {
      if (r.norms[k + 1] > r.norms[k] * 1.001) ++increases;
      if (r.saturated[k] || r.norms[k] < 2e-4) continue;
      const double ratio = r.norms[k + 1] / r.norms[k];
      const double ld = r.gains[k] * w.dt;
      ++checked;
      if (ratio < std::exp(-0.5 * ld) && ratio > std::exp(-2.0 * ld)) ++within;
    }
    EXPECT_LE(increases, static_cast<int>(r.norms.size() / 20)) << "trial " << trial;
    if (checked > 0) {
      EXPECT_GE(within, checked * 8 / 10) << "trial " << trial << ": " << within << "/" << checked;
    }
    if (r.final_t < 0.001 && r.final_r < 0.0175) ++converged;
  }
  EXPECT_EQ(converged, 20);
}

TEST(ArmPbvs, OpenLoopMissesWithTwoDegreeOffsetsWherePbvsDoesNot) {
  test::ServoWorld base_world;
  const servo::GraspOffset taught = test::taught_offset_in(base_world);
  const Eigen::VectorXd q_grasp = base_world.arm;
  const double grasp_tolerance = 0.01;  // m: beyond this the fingers land on the box's edge
  double open_sum = 0, pbvs_max = 0;
  const int n = 16;
  for (int trial = 0; trial < n; ++trial) {
    test::ServoWorld w = base_world;
    // 2 deg on every arm and head joint, the signs taken from the trial's bits.
    for (int i = 0; i < 5; ++i) w.arm_offset[i] = ((trial >> (i % 4)) & 1 ? 1 : -1) * 0.0349;
    for (int i = 0; i < 2; ++i) w.head_offset[i] = ((trial >> ((i + 2) % 4)) & 1 ? -1 : 1) * 0.0349;
    Eigen::VectorXd start = q_grasp;
    start[0] -= 0.2;  // hand raised
    w.arm = start;
    // Open loop: the object seen once, the grasp pose through the nominal model, IK, go.
    const Eigen::Vector2d head_reported = w.head - w.head_offset;
    const vpHomogeneousMatrix tMh_target = w.kin.tMc(head_reported) * w.cMo() * taught.oMh_star;
    IkOptions o;
    o.weights << 1, 1, 1, 0.5, 0.5, 0.02;
    const IkResult ik = solve_ik(w.kin.gripper(), to_eigen(tMh_target), start - w.arm_offset, o);
    test::ServoWorld open = w;
    open.arm = ik.q + open.arm_offset;  // the commanded joints, as the true arm realises them
    const double open_miss = translation_distance(open.wMo * taught.oMh_star, open.wMh());
    open_sum += open_miss;
    const LoopResult r = run_arm_loop(w, taught.oMh_star, 600);
    pbvs_max = std::max(pbvs_max, r.final_miss);
  }
  const double open_mean = open_sum / n;
  EXPECT_GT(open_mean, grasp_tolerance) << "open-loop mean miss " << open_mean * 1e3 << " mm";
  EXPECT_LT(pbvs_max, 0.002) << "PBVS worst miss " << pbvs_max * 1e3 << " mm";
  std::printf("open loop mean miss %.1f mm, PBVS worst %.2f mm (2 deg offsets)\n", open_mean * 1e3, pbvs_max * 1e3);
}

namespace {

struct DelayedLoopResult {
  std::vector<double> true_error;  // m, the true hand's distance to its target at each cycle
  double overshoot = 0;            // largest excursion past the target along the first error, / the first error
  int increases = 0;               // cycles where the true error grew
  int converged_at = -1;           // first cycle with the true error under 1 mm for good (-1: never)
};

// Stage 2's law on poses `delay` frames old: the image captured at cycle k
// is what the trackers deliver at cycle k + delay (the camera's latency and
// the trackers' processing), while the joints are read every cycle. With
// `predict`, the hand pose is carried to the cycle's time by the joint
// readings since the capture (predict_cMh). Constant gain `lambda`.
DelayedLoopResult run_delayed_arm_loop(test::ServoWorld& w, const vpHomogeneousMatrix& oMh_star, int delay, bool predict,
                                       double lambda, int cycles) {
  ArmPbvsOptions o;
  o.gain = AdaptiveGainParams{lambda, lambda, 1.0};
  ArmPbvs pbvs(w.kin.arm(), w.kin.eMh(), o);
  JointHistory history;
  struct Image {
    int64_t utime;
    vpHomogeneousMatrix cMh, cMo;
  };
  std::deque<Image> in_flight;
  DelayedLoopResult r;
  const vpHomogeneousMatrix target = w.wMo * oMh_star;
  vpTranslationVector e0;
  for (int k = 0; k < cycles; ++k) {
    const Eigen::VectorXd q = w.arm - w.arm_offset;  // the encoders, offsets and all
    const Eigen::Vector2d head = w.head - w.head_offset;
    history.add(JointSample{w.utime, q, head});
    in_flight.push_back({w.utime, w.cMh(), w.cMo()});
    // The true error now.
    const vpTranslationVector e = (target.inverse() * w.wMh()).getTranslationVector();
    if (k == 0) e0 = e;
    r.true_error.push_back(e.frobeniusNorm());
    const double along = (e[0] * e0[0] + e[1] * e0[1] + e[2] * e0[2]) / e0.frobeniusNorm();
    r.overshoot = std::max(r.overshoot, -along / e0.frobeniusNorm());
    if (k > 0 && r.true_error[k] > r.true_error[k - 1] * 1.001 + 1e-5) ++r.increases;
    if (r.true_error.back() < 0.001) {
      if (r.converged_at < 0) r.converged_at = k;
    } else {
      r.converged_at = -1;
    }
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(5);
    if (static_cast<int>(in_flight.size()) > delay) {
      const Image img = in_flight.front();
      in_flight.pop_front();
      vpHomogeneousMatrix cMh = img.cMh;
      if (predict) cMh = predict_cMh(w.kin, img.cMh, *history.at(img.utime), JointSample{w.utime, q, head});
      qdot = saturate_keep_direction(pbvs.compute(ArmPbvs::hand_error(img.cMo, oMh_star, cMh), q).qdot,
                                     Eigen::VectorXd::Constant(5, 0.4));
    }
    for (Eigen::Index i = 0; i < 5; ++i) w.arm[i] += qdot[i] * w.dt;
    w.utime += static_cast<int64_t>(std::llround(w.dt * 1e6));
  }
  return r;
}

}  // namespace

TEST(ArmPbvs, ARisingScheduleStaysBetweenItsEndsAsThePapersSweepNeeds) {
  // The paper's Fig. 5: l0 = 0.06, l0' = 3, linf = 0.1. ViSP's formula taken
  // as it is would be 0.1 - 0.04 exp(75 |e|): negative past 12 mm.
  test::ServoWorld w;
  const servo::GraspOffset taught = test::taught_offset_in(w);
  ArmPbvsOptions o;
  o.gain = AdaptiveGainParams{0.06, 0.1, 3.0};
  ArmPbvs pbvs(w.kin.arm(), w.kin.eMh(), o);
  double last = 0;
  for (double d : {0.0, 0.005, 0.012, 0.03, 0.07, 0.2}) {
    const double g = pbvs.compute(vpHomogeneousMatrix(d, 0, 0, 0, 0, 0), w.arm).gain;
    EXPECT_GE(g, 0.06 - 1e-12) << d;
    EXPECT_LE(g, 0.1 + 1e-12) << d;
    EXPECT_GE(g, last) << d;  // rising with the error
    last = g;
  }
  EXPECT_NEAR(pbvs.compute(vpHomogeneousMatrix(), w.arm).gain, 0.06, 1e-9);
  // Slope 3 at zero: 0.06 + 3 x 1 mm, to first order.
  EXPECT_NEAR(pbvs.compute(vpHomogeneousMatrix(0.001, 0, 0, 0, 0, 0), w.arm).gain, 0.06 + 0.003, 2e-4);
  (void)taught;
}

TEST(HandPrediction, PredictedPoseIsTheHandAtTheCommandsTimeDespiteOffsets) {
  test::ServoWorld w;
  test::taught_offset_in(w);
  w.arm_offset << 0.035, -0.035, 0.035, -0.035, 0.035;  // 2 deg encoder offsets
  w.head_offset << 0.035, -0.035;
  const vpHomogeneousMatrix cMh_then = w.cMh();
  const JointSample then{w.utime, w.arm - w.arm_offset, w.head - w.head_offset};
  // The arm and the head move for 0.2 s (3 frames) after the capture.
  Eigen::VectorXd qdot(5);
  qdot << 0.3, -0.2, 0.25, 0.3, -0.3;
  w.arm += qdot * 0.2;
  w.head += Eigen::Vector2d(0.15, -0.1) * 0.2;
  const JointSample now{w.utime + 200000, w.arm - w.arm_offset, w.head - w.head_offset};
  const vpHomogeneousMatrix predicted = predict_cMh(w.kin, cMh_then, then, now);
  const vpHomogeneousMatrix truth = w.cMh();
  const double moved = translation_distance(cMh_then, truth);
  EXPECT_GT(moved, 0.02) << "the hand must have moved in the camera";
  EXPECT_LT(translation_distance(predicted, truth), 0.1 * moved);
  EXPECT_LT(vpThetaUVector((predicted.inverse() * truth).getRotationMatrix()).getTheta(), 0.01);
  // The history gives the joints at a capture time between two readings.
  JointHistory h;
  h.add(then);
  h.add(now);
  const auto mid = h.at(then.utime + 100000);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->arm[0], 0.5 * (then.arm[0] + now.arm[0]), 1e-12);
  EXPECT_FALSE(h.at(then.utime - 1).has_value());
  EXPECT_EQ(h.at(now.utime + 5).value().utime, now.utime);
}

TEST(HandPrediction, WithLatencyThePredictedLoopConvergesWithoutTheOvershootOfTheUnpredicted) {
  // 3 frames of latency at 15 fps (0.2 s: the paper's robot over Wi-Fi) and
  // lambda = 5: lambda T (d + 1) = 1.3, an oscillating loop without
  // prediction (e(k+1) = e(k) - lambda T e(k-3) overshoots for lambda T above
  // 3^3 / 4^4 = 0.105), a first-order one with it.
  test::ServoWorld base_world;
  const servo::GraspOffset taught = test::taught_offset_in(base_world);
  Eigen::VectorXd start = base_world.arm;
  start[0] -= 0.15;  // hand raised and off
  start[1] += 0.1;
  base_world.arm = start;
  base_world.arm_offset << 0.035, -0.035, 0.035, -0.035, 0.035;
  test::ServoWorld w1 = base_world, w2 = base_world;
  const DelayedLoopResult plain = run_delayed_arm_loop(w1, taught.oMh_star, 3, false, 5.0, 150);
  const DelayedLoopResult predicted = run_delayed_arm_loop(w2, taught.oMh_star, 3, true, 5.0, 150);
  ASSERT_GT(plain.true_error.front(), 0.03);
  std::printf("0.2 s latency, lambda 5: overshoot %.0f%% / %.0f%%, error increases %d / %d, converged at cycle %d / %d "
              "(unpredicted / predicted)\n",
              100 * plain.overshoot, 100 * predicted.overshoot, plain.increases, predicted.increases, plain.converged_at,
              predicted.converged_at);
  EXPECT_GT(plain.overshoot, 0.2) << "without prediction the hand overshoots its target";
  EXPECT_GE(plain.increases, 5) << "and the error goes back up, cycle after cycle";
  EXPECT_LT(predicted.overshoot, 0.02);
  EXPECT_LE(predicted.increases, 4);  // the first cycles wait for the first image
  ASSERT_GE(predicted.converged_at, 0) << "the predicted loop converges to 1 mm";
  EXPECT_LT(predicted.converged_at, 45);  // 3 s
  EXPECT_TRUE(plain.converged_at < 0 || plain.converged_at > predicted.converged_at);
}

TEST(JointLimitAvoidance, LargeProjectionKeepsTheErrorDecreaseRate) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1);
  for (int t = 0; t < 20; ++t) {
    Eigen::MatrixXd J(6, 5);
    for (Eigen::Index i = 0; i < J.size(); ++i) J.data()[i] = g(rng);
    Eigen::VectorXd e(6), x(5);
    for (int i = 0; i < 6; ++i) e[i] = g(rng);
    for (int i = 0; i < 5; ++i) x[i] = g(rng);
    const Eigen::MatrixXd P = large_projection_operator(J, e);
    EXPECT_NEAR((e.transpose() * J * P * x).value(), 0.0, 1e-9);  // d||e||^2/dt unchanged
    EXPECT_LT((P * P - P).norm(), 1e-9);                            // a projector
  }
}

// A redundant linear task (2 features, 5 joints) whose minimum-norm path drives
// joint 0 far past its upper limit; other joints can do the work instead.
TEST(JointLimitAvoidance, JointStaysOutOfTheCriticalZoneWhileTheErrorConverges) {
  Eigen::MatrixXd J(2, 5);
  J << 1.0, 0.8, 0.3, 0.0, 0.2,
       0.5, -0.2, 0.9, 0.7, 0.1;
  const Eigen::VectorXd qmin = Eigen::VectorXd::Constant(5, -1.0), qmax = Eigen::VectorXd::Constant(5, 1.0);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(5);
  q0[0] = 0.6;
  // Reachable with joint 0 held below 0.8 (the other joints within +-0.8), but
  // the minimum-norm motion pushes joint 0 past 1.05.
  Eigen::Vector2d s_star(1.4, 0.6);
  JointLimitAvoidanceOptions o;
  Eigen::VectorXd crit_lo, crit_hi;
  critical_bounds(qmin, qmax, o, &crit_lo, &crit_hi);
  // 15 Hz and at most 0.4 rad/s per joint, as the servo runs: 0.027 rad per step.
  const double dt = 1.0 / 15.0, lambda = 0.8;
  auto run = [&](bool avoid, double* max_q0, double* final_e) {
    Eigen::VectorXd q = q0;
    *max_q0 = q[0];
    for (int k = 0; k < 1500; ++k) {
      const Eigen::VectorXd e = J * q - s_star;
      const Eigen::VectorXd q1 = -lambda * J.completeOrthogonalDecomposition().pseudoInverse() * e;
      Eigen::VectorXd qdot = q1;
      if (avoid) qdot += joint_limit_avoidance(J, e, q, q1, qmin, qmax, o).q2;
      qdot = saturate_keep_direction(qdot, Eigen::VectorXd::Constant(5, 0.4));
      q += qdot * dt;
      *max_q0 = std::max(*max_q0, q[0]);
      *final_e = (J * q - s_star).norm();
    }
  };
  double max_free = 0, e_free = 0, max_avoid = 0, e_avoid = 0;
  run(false, &max_free, &e_free);
  run(true, &max_avoid, &e_avoid);
  EXPECT_GT(max_free, qmax[0]) << "the test's primary task must push joint 0 past its limit";
  EXPECT_LT(max_avoid, crit_hi[0]) << "joint 0 entered its critical zone";
  EXPECT_LT(e_avoid, 1e-4) << "the primary task did not converge";
}

TEST(JointLimitAvoidance, NoCorrectionOutsideTheActivationZoneOrMovingAway) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(3, 5);
  const Eigen::VectorXd qmin = Eigen::VectorXd::Constant(5, -1.0), qmax = Eigen::VectorXd::Constant(5, 1.0);
  Eigen::VectorXd e(3);
  e << 0.1, 0.2, 0.3;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(5), q1 = Eigen::VectorXd::Constant(5, 0.1);
  EXPECT_TRUE(joint_limit_avoidance(J, e, q, q1, qmin, qmax).active.empty());
  q[3] = 0.95;   // in the zone, moving towards the limit: corrected
  EXPECT_EQ(joint_limit_avoidance(J, e, q, q1, qmin, qmax).active.size(), 1u);
  q1[3] = -0.1;  // moving away: left alone
  EXPECT_TRUE(joint_limit_avoidance(J, e, q, q1, qmin, qmax).active.empty());
}

TEST(RatesOffLimits, AClampedJointsShareGoesToTheOthers) {
  // Two joints, one task row: joint 0 at its margin may not move up, so
  // joint 1 takes the whole task.
  Eigen::MatrixXd J(1, 2);
  J << 1.0, 1.0;
  const Eigen::VectorXd qmin = Eigen::VectorXd::Constant(2, -1.0), qmax = Eigen::VectorXd::Constant(2, 1.0);
  Eigen::VectorXd q(2), qdot(2), v(1);
  q << 0.9, 0.0;
  qdot << 0.5, 0.5;
  v << 1.0;
  const Eigen::VectorXd r = rates_off_limits(J, v, qdot, q, qmin, qmax, 0.1, 3.0);
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 1.0, 1e-12);
  // Away from the limit, or moving away from it, nothing changes.
  q[0] = 0.0;
  EXPECT_TRUE(rates_off_limits(J, v, qdot, q, qmin, qmax, 0.1, 3.0).isApprox(qdot));
  q[0] = 0.9;
  qdot << -0.5, 1.5;
  EXPECT_TRUE(rates_off_limits(J, v, qdot, q, qmin, qmax, 0.1, 3.0).isApprox(qdot));
  // Near the margin the joint closes at most gain x (distance - margin).
  q[0] = 0.8;
  qdot << 0.5, 0.5;
  EXPECT_NEAR(rates_off_limits(J, v, qdot, q, qmin, qmax, 0.1, 3.0)[0], 0.3, 1e-12);
}

TEST(RatesOffLimits, AResolvedRateMoveStaysOffTheLimitAndStillArrives) {
  // A 3-row task on 5 joints whose minimum-norm rates drive joint 0 through
  // its upper limit; bounded, the move keeps joint 0 margin off it and the
  // others still bring the task to its target.
  Eigen::MatrixXd J(3, 5);
  J << 1.0, 0.6, 0.2, 0.0, 0.1,
       0.3, -0.2, 0.9, 0.4, 0.0,
       0.1, 0.5, 0.0, 0.8, 0.6;
  const Eigen::VectorXd qmin = Eigen::VectorXd::Constant(5, -1.5), qmax = Eigen::VectorXd::Constant(5, 1.5);
  const Eigen::Vector3d s_star(1.9, 0.2, 0.4);
  const double dt = 1.0 / 15.0, gain = 3.0, margin = 0.06;
  auto run = [&](bool bounded, double* max_q0, double* final_e) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(5);
    q[0] = 1.0;
    *max_q0 = q[0];
    for (int k = 0; k < 600; ++k) {
      const Eigen::VectorXd v = gain * (s_star - J * q);
      Eigen::VectorXd qdot = J.completeOrthogonalDecomposition().solve(v);
      if (bounded) qdot = rates_off_limits(J, J * qdot, qdot, q, qmin, qmax, margin, 3.0);
      qdot = saturate_keep_direction(qdot, Eigen::VectorXd::Constant(5, 0.8));
      q += qdot * dt;
      *max_q0 = std::max(*max_q0, q[0]);
    }
    *final_e = (J * q - s_star).norm();
  };
  double max_free = 0, e_free = 0, max_bounded = 0, e_bounded = 0;
  run(false, &max_free, &e_free);
  run(true, &max_bounded, &e_bounded);
  EXPECT_GT(max_free, qmax[0]) << "the test's task must drive joint 0 past its limit";
  EXPECT_LE(max_bounded, qmax[0] - margin + 1e-9) << "joint 0 came within the margin of its limit";
  EXPECT_LT(e_bounded, 1e-4) << "the other joints did not take over the task";
}

TEST(VelocitySaturation, KeepsTheDirection) {
  Eigen::VectorXd v(3), m(3);
  v << 1.0, -4.0, 0.5;
  m << 1.0, 1.0, 1.0;
  double s = 0;
  const Eigen::VectorXd out = saturate_keep_direction(v, m, &s);
  EXPECT_DOUBLE_EQ(s, 0.25);
  EXPECT_NEAR(out[1], -1.0, 1e-12);
  EXPECT_NEAR(out.normalized().dot(v.normalized()), 1.0, 1e-12);
  v[0] = NAN;
  EXPECT_TRUE(saturate_keep_direction(v, m).isZero());
}
