#pragma once
// The taught grasp: oMh*, the desired hand pose in the object frame (stage 2),
// and cMdBox, the desired object pose in the camera with the head angles it
// was seen at (stage 1). Teach mode records both from the trackers with the
// hand placed at the grasp pose and writes them to models/grasp_offset.yaml:
//
//   oMh:   {t: [x, y, z], thetau: [ux, uy, uz]}   # m, rad (ViSP's theta-u)
//   cMdBox: {t: [...], thetau: [...]}
//   head:  {HeadYaw: a, HeadPitch: b}
//   arm:   [q1, q2, q3, q4, q5]   # optional: the arm joints at the teach (RShoulderPitch .. RWristYaw),
//                                 # the seed of the pre-grasp IK so that it stays on the taught branch
//   symmetry_order: 0     # rotations of the object about its z axis that grasp alike:
//                         # n = every 2 pi / n, 0 = any (the 43 mm box: the hand lifts it at any yaw)
//   taught: "free text: when and how"
#include <string>
#include <vector>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace vsgrasp::servo {

struct GraspOffset {
  vpHomogeneousMatrix oMh_star;
  vpHomogeneousMatrix cMdBox;
  double head_yaw = 0, head_pitch = 0;
  int symmetry_order = 1;  // 1: no symmetry, 0: any rotation about z
  std::vector<double> arm_taught;  // empty, or the 5 arm joints at the teach
  std::string taught;
};

// Throws vsgrasp::ConfigError naming the file, line and key.
GraspOffset load_grasp_offset(const std::string& path);
// Writes atomically (temporary file + rename); throws std::runtime_error.
void save_grasp_offset(const GraspOffset& g, const std::string& path);

// A teach order names its file over the network, so the name is confined:
// "" if `name` is a bare file name (letters, digits, '_', '-', '.'; no '/',
// not starting with '.', at most 64 characters) ending in ".yaml", else why not.
std::string teach_file_problem(const std::string& name);
// Where a teach with that (checked) name writes: beside `configured_file`.
std::string teach_path(const std::string& configured_file, const std::string& name);

// The pose's (t, theta u) as written in the file, and back.
vpHomogeneousMatrix pose_from_t_thetau(const double t[3], const double tu[3]);

// Of the symmetric versions Rz_o(a) oMh* (rotations of the object about its z
// axis: a = k 2pi/n, k = 0..n-1, or any a for n = 0), the one whose cMh* is
// closest in rotation to cMh_reference (e.g. the taught hand orientation).
vpHomogeneousMatrix closest_symmetric_offset(const vpHomogeneousMatrix& oMh_star, int symmetry_order,
                                            const vpHomogeneousMatrix& cMo, const vpHomogeneousMatrix& cMh_reference);
// Of the symmetric versions of the object frame, the desired pose cMdBox Rz(a)
// closest to cMo's rotation (n = 0: the one with the measured yaw about z).
vpHomogeneousMatrix closest_symmetric_object_pose(const vpHomogeneousMatrix& desired, int symmetry_order,
                                                 const vpHomogeneousMatrix& measured);

}  // namespace vsgrasp::servo
