#pragma once
// The viewer's subscriptions: the camera, its calibration, both poses and the
// servo status, fed into a FramePairing. Messages that decode but make no
// sense (an image that is not self-consistent, a non-unit quaternion in a
// pose that is not LOST, a bad calibration) are counted and ignored, as
// LcmNode counts those that do not decode.
#include <cstdint>
#include <string>

#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/viewer/frame_pairing.hpp"

namespace vsgrasp::viewer {

struct ViewerChannels {
  std::string image = "CAMERA_BOTTOM";
  std::string camera_info;  // empty: image + "_INFO"
  std::string object = "OBJECT_POSE";
  std::string hand = "HAND_POSE";
  std::string servo = "SERVO_STATUS";
};

struct IntakeStats {
  uint64_t images = 0, infos = 0, objects = 0, hands = 0, servos = 0;
  uint64_t bad_images = 0, bad_infos = 0, bad_poses = 0;
  uint64_t bad() const { return bad_images + bad_infos + bad_poses; }
};

// Subscribes on `node`; the pairing and the stats must outlive the node's use.
void subscribe_viewer_inputs(LcmNode& node, FramePairing& pairing, const ViewerChannels& channels, IntakeStats& stats);

}  // namespace vsgrasp::viewer
