#pragma once
// Stage 1 of the paper: PBVS on the base until the object is at its stored
// desired pose. The paper writes it eye-in-hand with the desired object pose
// in the camera, cMdBox. Here the head is free to keep the object in view
// while the base moves, so the desired pose is carried into the base frame
// with the head angles it was taught at: bMo* = bMc(head taught) cMdBox, and
// the measurement likewise: bMo = bMc(head now) cMo (nominal model). The
// controlled frame is the base b; its error is b*Mb = bMo* (bMo)^-1, with
// features t and theta u (vpFeatureTranslation cdMc, vpFeatureThetaU cdRc)
// and the base twist (vx, vy, wz) in b: J = L bJb, bJb selecting the three
// planar DOF. vpServo (EYEINHAND_L_cVe_eJe with c = b, cVe = I) gives
// v = -lambda J^+ e on the selected features t_x, t_y, theta u_z, or on t_x
// alone with v = (vx) in the paper's single-DOF mode.
#include <Eigen/Core>
#include <memory>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/servo/adaptive_gain.hpp"

class vpServo;
class vpFeatureTranslation;
class vpFeatureThetaU;
class vpAdaptiveGain;

namespace vsgrasp::servo {

struct BasePbvsOptions {
  AdaptiveGainParams gain{0.6, 0.07, 3.0};  // reference code's base task
  bool single_dof = false;                   // vx only
};

struct BasePbvsOutput {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // vx, vy (m/s), wz (rad/s), before saturation
  Eigen::Matrix<double, 6, 1> error;                  // (b*t_b, theta u)
  double gain = 0;
};

class BasePbvs {
 public:
  explicit BasePbvs(BasePbvsOptions options = {});
  ~BasePbvs();
  BasePbvs(const BasePbvs&) = delete;
  BasePbvs& operator=(const BasePbvs&) = delete;
  void set_gain(const AdaptiveGainParams& g);
  void set_single_dof(bool single);

  static vpHomogeneousMatrix base_error(const vpHomogeneousMatrix& bMo_desired, const vpHomogeneousMatrix& bMo);
  BasePbvsOutput compute(const vpHomogeneousMatrix& bsMb);

 private:
  void build_task();
  BasePbvsOptions options_;
  std::unique_ptr<vpServo> task_;
  std::unique_ptr<vpFeatureTranslation> t_, td_;
  std::unique_ptr<vpFeatureThetaU> tu_, tud_;
  std::unique_ptr<vpAdaptiveGain> lambda_;
};

}  // namespace vsgrasp::servo
