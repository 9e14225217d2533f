#pragma once
// Stage 2 of the paper: eye-to-hand PBVS of the hand on the 5 arm joints.
//
// Both poses come from the same image: cMo (object tracker) and cMh (hand
// tracker). With the taught grasp offset oMh*, the desired hand pose is
// cMh* = cMo oMh*, and the error is the pose of the hand in the desired hand
// frame, h*Mh = (cMo oMh*)^-1 cMh. Features (ViSP): s = (h*t_h, theta u of
// h*R_h), s* = 0; with the hand's twist v_h expressed in h,
//   de/dt = L v_h,  L = [h*R_h 0; 0 L_thetau]   (vpFeatureTranslation cdMc, vpFeatureThetaU cdRc)
// and v_h = hVe eJe qdot, where eJe is the wrist (r_wrist) Jacobian of the
// nominal model and hVe the twist transform of the nominal wrist -> hand
// offset. vpServo (EYEINHAND_L_cVe_eJe with c = h) gives
//   qdot = -lambda (L hVe eJe)^+ e,
// lambda from vpAdaptiveGain. The camera's pose does not enter: the head may
// move. A 5-DOF arm cannot correct all six components: by default the
// rotation about the hand's z axis (vertical in the top grasp, the box's axis
// of symmetry) is left out of the task, which makes the task square.
#include <Eigen/Core>
#include <memory>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/servo/adaptive_gain.hpp"
#include "vsgrasp/servo/joint_limit_avoidance.hpp"

class vpServo;
class vpFeatureTranslation;
class vpFeatureThetaU;
class vpAdaptiveGain;

namespace vsgrasp::servo {

struct ArmPbvsOptions {
  AdaptiveGainParams gain{0.6, 0.1, 3.0};  // reference code's arm task
  bool control_rotation_z = false;          // include theta-u z (6 features)
  bool joint_limit_avoidance = true;
  JointLimitAvoidanceOptions avoidance;
};

struct ArmPbvsOutput {
  Eigen::VectorXd qdot;           // rad/s, before saturation
  Eigen::Matrix<double, 6, 1> error;  // (h*t_h, theta u), m and rad
  Eigen::VectorXd task_error;     // the selected components
  double gain = 0;
};

class ArmPbvs {
 public:
  // `arm` is the nominal chain torso -> r_wrist (5 joints); eMh the nominal
  // wrist -> hand (grasp frame) offset.
  ArmPbvs(KinematicChain arm, const vpHomogeneousMatrix& eMh, ArmPbvsOptions options = {});
  ~ArmPbvs();
  ArmPbvs(const ArmPbvs&) = delete;
  ArmPbvs& operator=(const ArmPbvs&) = delete;

  void set_gain(const AdaptiveGainParams& g);

  // The error of the header comment.
  static vpHomogeneousMatrix hand_error(const vpHomogeneousMatrix& cMo, const vpHomogeneousMatrix& oMh_star,
                                        const vpHomogeneousMatrix& cMh);
  // One control step from h*Mh and the measured arm joints q (5).
  ArmPbvsOutput compute(const vpHomogeneousMatrix& hsMh, const Eigen::VectorXd& q);

 private:
  KinematicChain arm_;
  vpHomogeneousMatrix eMh_;
  ArmPbvsOptions options_;
  std::unique_ptr<vpServo> task_;
  std::unique_ptr<vpFeatureTranslation> t_, td_;
  std::unique_ptr<vpFeatureThetaU> tu_, tud_;
  std::unique_ptr<vpAdaptiveGain> lambda_;
};

}  // namespace vsgrasp::servo
