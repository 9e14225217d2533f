#include "vsgrasp/servo/arm_pbvs.hpp"

#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>

namespace vsgrasp::servo {

namespace {
vpMatrix to_vp(const Eigen::MatrixXd& m) {
  vpMatrix out(static_cast<unsigned>(m.rows()), static_cast<unsigned>(m.cols()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out[static_cast<unsigned>(r)][static_cast<unsigned>(c)] = m(r, c);
  return out;
}
Eigen::MatrixXd to_eigen(const vpMatrix& m) {
  Eigen::MatrixXd out(m.getRows(), m.getCols());
  for (unsigned r = 0; r < m.getRows(); ++r)
    for (unsigned c = 0; c < m.getCols(); ++c) out(r, c) = m[r][c];
  return out;
}
}  // namespace

ArmPbvs::ArmPbvs(KinematicChain arm, const vpHomogeneousMatrix& eMh, ArmPbvsOptions options)
    : arm_(std::move(arm)), eMh_(eMh), options_(options) {
  if (arm_.dof() != 5) throw std::invalid_argument("ArmPbvs: the arm chain must have 5 joints");
  options_.gain.validate("arm gain");
  t_ = std::make_unique<vpFeatureTranslation>(vpFeatureTranslation::cdMc);
  td_ = std::make_unique<vpFeatureTranslation>(vpFeatureTranslation::cdMc);
  tu_ = std::make_unique<vpFeatureThetaU>(vpFeatureThetaU::cdRc);
  tud_ = std::make_unique<vpFeatureThetaU>(vpFeatureThetaU::cdRc);
  lambda_ = std::make_unique<vpAdaptiveGain>(options_.gain.l0, options_.gain.linf, options_.gain.l0_slope);
  task_ = std::make_unique<vpServo>();
  task_->setServo(vpServo::EYEINHAND_L_cVe_eJe);
  task_->setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  // s* = 0: the desired features are built from the identity.
  td_->buildFrom(vpHomogeneousMatrix());
  tud_->buildFrom(vpHomogeneousMatrix());
  task_->addFeature(*t_, *td_);
  const unsigned rot = options_.control_rotation_z
                           ? vpFeatureThetaU::selectTUx() | vpFeatureThetaU::selectTUy() | vpFeatureThetaU::selectTUz()
                           : vpFeatureThetaU::selectTUx() | vpFeatureThetaU::selectTUy();
  task_->addFeature(*tu_, *tud_, rot);
  // hVe: twist of the wrist frame e expressed in the hand frame h.
  task_->set_cVe(vpVelocityTwistMatrix(eMh_.inverse()));
}

ArmPbvs::~ArmPbvs() = default;

void ArmPbvs::set_gain(const AdaptiveGainParams& g) {
  g.validate("arm gain");
  options_.gain = g;
  lambda_->initStandard(g.l0, g.linf, g.l0_slope);
}

vpHomogeneousMatrix ArmPbvs::hand_error(const vpHomogeneousMatrix& cMo, const vpHomogeneousMatrix& oMh_star,
                                        const vpHomogeneousMatrix& cMh) {
  return (cMo * oMh_star).inverse() * cMh;
}

ArmPbvsOutput ArmPbvs::compute(const vpHomogeneousMatrix& hsMh, const Eigen::VectorXd& q) {
  ArmPbvsOutput out;
  t_->buildFrom(hsMh);
  tu_->buildFrom(hsMh);
  const Eigen::MatrixXd eJe = arm_.jacobian_tip(q);
  task_->set_eJe(to_vp(eJe));
  // The gain from the current error (vpAdaptiveGain on the infinity norm).
  const vpColVector e_now = [&] {
    vpColVector e(6);
    for (unsigned i = 0; i < 3; ++i) e[i] = (*t_)[i];
    for (unsigned i = 0; i < 3; ++i) e[3 + i] = (*tu_)[i];
    return e;
  }();
  for (int i = 0; i < 6; ++i) out.error[i] = e_now[static_cast<unsigned>(i)];
  vpColVector e_sel(options_.control_rotation_z ? 6 : 5);
  for (unsigned i = 0; i < e_sel.size(); ++i) e_sel[i] = e_now[i];
  out.gain = lambda_->value(e_sel.getMaxValue() > -e_sel.getMinValue() ? e_sel.getMaxValue() : -e_sel.getMinValue());  // infinity norm, as vpServo does
  task_->setLambda(out.gain);
  const vpColVector qdot = task_->computeControlLaw();
  out.qdot = Eigen::VectorXd(qdot.size());
  for (unsigned i = 0; i < qdot.size(); ++i) out.qdot[i] = qdot[i];
  J_ = to_eigen(task_->getTaskJacobian());
  const vpColVector err = task_->getError();
  out.task_error = Eigen::VectorXd(err.size());
  for (unsigned i = 0; i < err.size(); ++i) out.task_error[i] = err[i];
  if (options_.joint_limit_avoidance) {
    const auto jla = joint_limit_avoidance(J_, out.task_error, q, out.qdot, arm_.lower(), arm_.upper(),
                                           options_.avoidance);
    out.qdot += jla.q2;
    out.joints_avoiding = static_cast<int>(jla.active.size());
    out.joints_not_correctable = static_cast<int>(jla.not_correctable.size());
  }
  return out;
}

}  // namespace vsgrasp::servo
