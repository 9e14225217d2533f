// Outside vsgrasp, through its installed package only: the servo's stage-2 law (ArmPbvs)
// on the installed nominal model, found at run time (vsgrasp::models_dir(), here through
// $VSGRASP_MODELS), one control step of the arm, and the hand error carried by an LCM
// message. Exit 0 only if the arm has Pepper's 5 joints, the step takes lambda dt of the
// hand's position error off (within a tenth of that) and the message decodes to the pose sent.
#include <cmath>
#include <cstdio>
#include <vector>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/servo/arm_pbvs.hpp"
#include "vsgrasp/servo/nominal_kinematics.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

int main() {
  using namespace vsgrasp;
  const std::string urdf = models_dir() + "/pepper.urdf";
  std::printf("model: %s\n", urdf.c_str());
  servo::NominalKinematics kinematics(RobotModel::load(urdf));
  const KinematicChain& arm = kinematics.arm();
  std::printf("arm joints: %zu (%s .. %s)\n", arm.dof(), arm.joint_names().front().c_str(),
              arm.joint_names().back().c_str());
  if (arm.dof() != 5) return 1;

  // The hand 2 cm in front of, 1 cm beside and 1.5 cm above its desired pose, the arm
  // mid-range; one step of qdot over 50 ms moves it through the nominal model.
  const Eigen::VectorXd q = (arm.lower() + arm.upper()) / 2;
  const vpHomogeneousMatrix hsMh(0.02, -0.01, 0.015, 0, 0, 0);
  servo::ArmPbvs pbvs(arm, kinematics.eMh());
  const servo::ArmPbvsOutput out = pbvs.compute(hsMh, q);
  const double dt = 0.05;
  const Eigen::VectorXd q1 = q + out.qdot * dt;
  const vpHomogeneousMatrix hsMh1 = hsMh * kinematics.tMh(q).inverse() * kinematics.tMh(q1);
  const double before = hsMh.getTranslationVector().frobeniusNorm();
  const double after = hsMh1.getTranslationVector().frobeniusNorm();
  // The law makes the error decay as exp(-lambda t): one step takes lambda dt of it off.
  const double expected = before * (1 - out.gain * dt);
  std::printf("hand error: %.5f m -> %.5f m after one step (gain %.3f; %.5f m expected)\n", before, after, out.gain,
              expected);
  if (!(after < before) || std::abs(after - expected) > 0.1 * (before - expected)) return 1;

  // h*Mh through a tracked_pose_t, as the hand tracker would publish a pose.
  tracked_pose_t m;
  m.utime = 1;
  m.source_utime = 1;
  m.status = tracked_pose_t::STATUS_TRACKING;
  m.parent_frame = "h*";
  m.child_frame = "h";
  m.pose = to_pose(hsMh1);
  m.reprojection_error = 0;
  m.nfeatures = m.nfeatures_edge = m.nfeatures_klt = 0;
  m.processing_us = 0;
  m.nmarkers = 0;
  std::vector<unsigned char> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  tracked_pose_t back;
  if (back.decode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size())) return 1;
  const double sent_vs_received = translation_distance(to_vp(back.pose), hsMh1);
  std::printf("tracked_pose_t: %zu bytes, decoded pose within %.1e m\n", buf.size(), sent_vs_received);
  return sent_vs_received < 1e-9 ? 0 : 1;
}
