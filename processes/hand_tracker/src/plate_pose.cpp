#include "vsgrasp/hand_tracker/plate_pose.hpp"

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <algorithm>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/vision/vpPose.h>

#include "vsgrasp/vision/camera_model.hpp"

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
  return finish(cMm, object, image);
}

PoseResult PlatePoseEstimator::finish(const vpHomogeneousMatrix& cMm, const std::vector<Eigen::Vector3d>& object,
                                      const std::vector<cv::Point2d>& image) const {
  PoseResult r;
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
  if (!std::isfinite(r.rms_px)) return r;
  r.cMm = cMm;
  r.ok = true;
  return r;
}

PlanarSolutions PlatePoseEstimator::estimate_both(const std::vector<Eigen::Vector3d>& object,
                                                  const std::vector<cv::Point2d>& image) const {
  PlanarSolutions out;
  if (K_.empty() || object.size() != image.size() || object.size() < 4) return out;
  std::vector<cv::Point2d> normalised;
  cv::undistortPoints(image, normalised, K_, D_);
  std::vector<cv::Point3d> obj;
  for (const auto& p : object) obj.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::solvePnPGeneric(obj, normalised, cv::Mat::eye(3, 3, CV_64F), cv::noArray(), rvecs, tvecs, false, cv::SOLVEPNP_IPPE);
  } catch (const cv::Exception&) {
    return out;
  }
  vpPose pose;
  for (std::size_t i = 0; i < object.size(); ++i) {
    vpPoint P(object[i].x(), object[i].y(), object[i].z());
    P.set_x(normalised[i].x);
    P.set_y(normalised[i].y);
    pose.addPoint(P);
  }
  std::vector<PoseResult> sols;
  for (std::size_t k = 0; k < rvecs.size(); ++k) {
    cv::Matx33d R;
    cv::Rodrigues(rvecs[k], R);
    vpHomogeneousMatrix M;
    for (unsigned i = 0; i < 3; ++i) {
      for (unsigned j = 0; j < 3; ++j) M[i][j] = R(static_cast<int>(i), static_cast<int>(j));
      M[i][3] = tvecs[k].at<double>(static_cast<int>(i));
    }
    try {
      pose.computePose(vpPose::VIRTUAL_VS, M);  // refines M in place
    } catch (const vpException&) {
      continue;
    }
    const PoseResult r = finish(M, object, image);
    if (r.ok) sols.push_back(r);
  }
  if (sols.empty()) return out;
  std::sort(sols.begin(), sols.end(), [](const PoseResult& a, const PoseResult& b) { return a.rms_px < b.rms_px; });
  out.best = sols[0];
  if (sols.size() > 1) {
    const vpRotationMatrix Ra = sols[0].cMm.getRotationMatrix(), Rb = sols[1].cMm.getRotationMatrix();
    out.separation_rad = vpThetaUVector(Ra.t() * Rb).getTheta();
    // Refined onto the same minimum: one solution.
    if (out.separation_rad > 1e-4 || (sols[0].cMm.getTranslationVector() - sols[1].cMm.getTranslationVector()).frobeniusNorm() > 1e-6)
      out.second = sols[1];
    else
      out.separation_rad = 0;
  }
  return out;
}

}  // namespace vsgrasp::hand
