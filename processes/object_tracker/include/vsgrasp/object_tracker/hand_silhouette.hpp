#pragma once
// The hand's silhouette in the camera image, from the robot model: the
// collision shapes (boxes, cylinders, spheres) of the URDF's forearm, wrist,
// fingers and elbow, expressed in the hand frame h (r_gripper, the frame of
// HAND_POSE's cMh), each inflated by a margin for the error of the hand pose,
// projected with the pinhole camera of the undistorted image and filled as
// convex polygons. The object tracker keeps its moving-edge sites and KLT
// points out of it (ViSP's vpMbTracker::setMask) while the hand is over the box.
//
// The fingers move with RHand (their joints mimic it): each finger shape is
// taken at the hand closed, half open and open, so the mask covers them at
// any opening. RWristYaw turns the hand about the forearm's axis, and the
// forearm cylinder and the elbow sphere are symmetric about it, so their
// silhouette in h does not depend on it either: cMh alone places all shapes.
#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>

namespace vsgrasp {
class RobotModel;
}

namespace vsgrasp::object {

struct HandShape {
  enum class Kind { Box, Cylinder, Sphere };
  Kind kind = Kind::Box;
  std::string link;
  Eigen::Isometry3d hMs = Eigen::Isometry3d::Identity();  // shape frame in the hand frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full sizes; cylinder: radius, length (along z); sphere: radius
};

class HandSilhouette {
 public:
  // The shapes of the subtree of `forearm_link` (and of its parent link, the
  // elbow) in the frame of `hand_link`. Throws RobotModelError when a link is
  // missing or the hand is not below the forearm.
  static HandSilhouette from_model(const RobotModel& model, const std::string& hand_link = "r_gripper",
                                   const std::string& forearm_link = "RForeArm");
  explicit HandSilhouette(std::vector<HandShape> shapes) : shapes_(std::move(shapes)) {}

  const std::vector<HandShape>& shapes() const { return shapes_; }

  // A width x height 8-bit mask, 255 on the hand (the shapes grown by
  // margin_m in every direction, then the mask dilated by margin_px), 0
  // elsewhere. Shape points closer than 2 cm to the camera plane are left out.
  cv::Mat mask(const vpHomogeneousMatrix& cMh, const vpCameraParameters& cam, int width, int height, double margin_m,
               int margin_px = 0) const;

 private:
  std::vector<HandShape> shapes_;
};

// The pixels of the projected box (bbox of the model, in its frame o, seen
// from cMo) as a 255 mask, and the fraction of them that `hand` (255 = hand)
// leaves visible: 1 with an empty hand mask, 0 when the box is out of view.
double visible_fraction(const vpHomogeneousMatrix& cMo, const vpCameraParameters& cam, const Eigen::Vector3d& bbox_min,
                        const Eigen::Vector3d& bbox_max, const cv::Mat& hand);

}  // namespace vsgrasp::object
