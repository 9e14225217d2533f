#include "vsgrasp/hand_tracker/plate_pose.hpp"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <visp3/core/vpPoint.h>
#include <visp3/vision/vpPose.h>

#include "vsgrasp/common/camera_model.hpp"

namespace vsgrasp::hand {

void PlatePoseEstimator::set_camera(const camera_info_t& info) { to_cv(info, K_, D_); }

std::vector<cv::Point2d> PlatePoseEstimator::project(const std::vector<Eigen::Vector3d>& object,
                                                     const vpHomogeneousMatrix& M) const {
  std::vector<cv::Point3d> obj;
  for (const auto& p : object) obj.emplace_back(p.x(), p.y(), p.z());
  cv::Matx33d R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = M[static_cast<unsigned>(i)][static_cast<unsigned>(j)];
  cv::Vec3d rvec, tvec(M[0][3], M[1][3], M[2][3]);
  cv::Rodrigues(R, rvec);
  std::vector<cv::Point2d> img;
  cv::projectPoints(obj, rvec, tvec, K_, D_, img);
  return img;
}

PoseResult PlatePoseEstimator::estimate(const std::vector<Eigen::Vector3d>& object, const std::vector<cv::Point2d>& image,
                                        const vpHomogeneousMatrix* init) const {
  PoseResult r;
  if (K_.empty() || object.size() != image.size() || object.size() < 4) return r;
  std::vector<cv::Point2d> normalised;
  cv::undistortPoints(image, normalised, K_, D_);
  vpPose pose;
  for (std::size_t i = 0; i < object.size(); ++i) {
    vpPoint P(object[i].x(), object[i].y(), object[i].z());
    P.set_x(normalised[i].x);
    P.set_y(normalised[i].y);
    pose.addPoint(P);
  }
  vpHomogeneousMatrix cMm;
  if (init) {
    try {
      cMm = *init;
      pose.computePose(vpPose::VIRTUAL_VS, cMm);
    } catch (const vpException&) {
      return r;
    }
  } else {
    // ViSP 3.5 has no combined method: Lagrange and Dementhon, each refined
    // by VVS, and the one with the smaller residual.
    double best = std::numeric_limits<double>::infinity();
    for (auto method : {vpPose::LAGRANGE_VIRTUAL_VS, vpPose::DEMENTHON_VIRTUAL_VS}) {
      try {
        vpHomogeneousMatrix M;
        pose.computePose(method, M);
        const double res = pose.computeResidual(M);
        if (std::isfinite(res) && res < best && M[2][3] > 0) {
          best = res;
          cMm = M;
        }
      } catch (const vpException&) {
      }
    }
    if (!std::isfinite(best)) return r;
  }
  // Behind the camera, not a number, or the plate seen from its back (its
  // markers are printed on the front): no pose.
  if (!(cMm[2][3] > 0) || !std::isfinite(cMm[0][3]) || !std::isfinite(cMm[1][3])) return r;
  if (cMm[2][2] > 0) return r;
  const auto proj = project(object, cMm);
  double sum = 0;
  for (std::size_t i = 0; i < proj.size(); ++i) {
    const double e = cv::norm(proj[i] - image[i]);
    sum += e * e;
    r.max_px = std::max(r.max_px, e);
  }
  r.rms_px = std::sqrt(sum / proj.size());
  r.cMm = cMm;
  r.ok = true;
  return r;
}

}  // namespace vsgrasp::hand
