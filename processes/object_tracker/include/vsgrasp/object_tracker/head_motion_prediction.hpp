#pragma once
// The camera's own motion between two images, from the robot's joints, so
// that the object tracker starts each image from where the box must be: the
// box is static in the world, the camera moves with the head (and the base),
// so c_k M o = c_k M c_j · c_j M o, with c_k M c_j = (wMc at t_k)^-1 (wMc at t_j).
// wMc is the nominal model of the URDF (odom -> CameraBottom_optical_frame:
// BaseX, BaseY, BaseYaw from the joint state's base odometry, HeadYaw and
// HeadPitch from its joints) at the joints read around each image's capture
// time. The encoders' calibration offsets cancel in the difference of two
// nearby readings; what a turn of the head moves the image by does not.
// Left out: the box's own motion (a push: the tracker's search takes the
// rest), the odometry's drift over one frame, and the time within a frame.
// No reading within state_bound of either image's capture time: no
// prediction (counted), never a stale one. Plain bookkeeping, no LCM.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <visp3/core/vpHomogeneousMatrix.h>

#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"

namespace vsgrasp::object {

struct HeadMotionParams {
  int64_t state_bound_us = 50000;  // a reading at most this far from an image's capture
  double keep_s = 3.0;             // readings kept (the image latency plus a few frames)
  std::size_t max_readings = 4096;  // and never more (ROBOT_STATE comes from the network: a flood is bounded)
};

struct HeadMotionCounts {
  uint64_t predicted = 0;  // camera motions given
  uint64_t no_state = 0;   // refused: no reading near one of the two capture times
};

class HeadMotionPrediction {
 public:
  // model: the URDF with the chain odom -> CameraBottom_optical_frame.
  explicit HeadMotionPrediction(std::shared_ptr<const RobotModel> model, HeadMotionParams params = {});

  // A reading (ROBOT_STATE). One older than the newest starts the history
  // again (a new episode, a clock set back); one without the chain's joints
  // is ignored.
  void on_robot_state(const joint_state_t& m);
  // The camera in the odometry frame at that capture time: linear between the
  // readings around it when both are within state_bound, else the nearest
  // within it, else nothing.
  std::optional<vpHomogeneousMatrix> wMc(int64_t utime) const;
  // c(to) M c(from), or nothing (counted) without readings near both times.
  std::optional<vpHomogeneousMatrix> cMc(int64_t from_utime, int64_t to_utime);

  const HeadMotionCounts& counts() const { return counts_; }
  const HeadMotionParams& params() const { return params_; }
  std::size_t size() const { return states_.size(); }

 private:
  struct Reading {
    int64_t utime;
    Eigen::VectorXd q;  // the chain's joints, in its order
  };
  vpHomogeneousMatrix fk(const Eigen::VectorXd& q) const;

  std::shared_ptr<const RobotModel> model_;  // the chain's joints live in it
  KinematicChain chain_;
  HeadMotionParams params_;
  std::deque<Reading> states_;
  HeadMotionCounts counts_;
};

}  // namespace vsgrasp::object
