// Pose and camera-model conversions.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <visp3/core/vpMeterPixelConversion.h>

#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;

TEST(PoseConvert, VispRoundTrip) {
  const vpHomogeneousMatrix M(0.1, -0.2, 0.45, 0.3, -1.2, 2.5);
  const pose_t p = to_pose(M);
  EXPECT_GE(p.quaternion[0], 0.0);
  const vpHomogeneousMatrix back = to_vp(p);
  EXPECT_LT(translation_distance(M, back), 1e-12);
  EXPECT_LT(rotation_distance(M, back), 1e-9);
  const Eigen::Isometry3d T = to_eigen(p);
  EXPECT_NEAR(T.translation().z(), 0.45, 1e-12);
  EXPECT_LT(rotation_distance(M, to_vp(to_pose(T))), 1e-9);
}

TEST(PoseConvert, RejectsInvalidPoses) {
  pose_t p = identity_pose();
  EXPECT_TRUE(is_valid_pose(p));
  p.translation[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(to_vp(p), PoseError);
  p = identity_pose();
  p.quaternion[0] = 2.0;  // not a rotation
  EXPECT_THROW(to_vp(p), PoseError);
  p = identity_pose();
  p.quaternion[3] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(is_valid_pose(p));
}

TEST(PoseConvert, Distances) {
  const vpHomogeneousMatrix a(0, 0, 0, 0, 0, 0), b(0.003, 0.004, 0, 0, 0, 0.1);
  EXPECT_NEAR(translation_distance(a, b), 0.005, 1e-12);
  EXPECT_NEAR(rotation_distance(a, b), 0.1, 1e-9);
}

TEST(CameraModel, PepperCalibrationToVispAndOpenCv) {
  const camera_info_t info =
      make_camera_info(640, 480, 617.42, 615.75, 323.59, 248.27, {0.102, -0.274, -0.0007, 0.0012, 0});
  const vpCameraParameters cam = to_vp_camera(info);
  EXPECT_DOUBLE_EQ(cam.get_px(), 617.42);
  EXPECT_DOUBLE_EQ(cam.get_v0(), 248.27);
  double u, v;
  vpMeterPixelConversion::convertPoint(cam, 0.1, -0.05, u, v);
  EXPECT_NEAR(u, 323.59 + 61.742, 1e-9);
  EXPECT_NEAR(v, 248.27 - 30.7875, 1e-9);

  cv::Mat K, D;
  to_cv(info, K, D);
  EXPECT_DOUBLE_EQ(K.at<double>(1, 1), 615.75);
  ASSERT_EQ(D.cols, 5);
  EXPECT_DOUBLE_EQ(D.at<double>(0, 1), -0.274);
  const camera_info_t again = camera_info_from_cv(K, D, 640, 480);
  EXPECT_EQ(again.distortion_model, "plumb_bob");
  EXPECT_DOUBLE_EQ(again.K[2], 323.59);
  const camera_info_t from_vp = camera_info_from_vp(cam, 640, 480);
  EXPECT_EQ(from_vp.distortion_model, "none");
  EXPECT_DOUBLE_EQ(from_vp.K[4], 615.75);
}

TEST(CameraModel, RejectsBrokenCalibrations) {
  camera_info_t info = make_camera_info(640, 480, 600, 600, 320, 240);
  camera_info_t bad = info;
  bad.K[0] = -1;
  EXPECT_THROW(to_vp_camera(bad), CameraModelError);
  bad = info;
  bad.K[8] = 0;
  EXPECT_THROW(validate_camera_info(bad), CameraModelError);
  bad = info;
  bad.K[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate_camera_info(bad), CameraModelError);
  bad = info;
  bad.distortion_model = "fisheye";
  EXPECT_THROW(validate_camera_info(bad), CameraModelError);
  bad = info;
  bad.distortion_model = "plumb_bob";
  bad.distortion = {0.1, 0.2};
  bad.ndistortion = 2;
  EXPECT_THROW(validate_camera_info(bad), CameraModelError);
  bad = info;
  bad.width = 0;
  EXPECT_THROW(validate_camera_info(bad), CameraModelError);
}
