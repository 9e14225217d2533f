// Every message type of the contract: encode / decode round trip with
// non-trivial content, and type safety through the fingerprints.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "vsgrasp/base_command_t.hpp"
#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/contact_t.hpp"
#include "vsgrasp/hand_command_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/joint_command_t.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/sim_truth_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/trial_result_t.hpp"
#include "lcmtypes_fill.hpp"

using namespace vsgrasp;

namespace {

template <class T>
std::vector<uint8_t> encode(const T& m) {
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

// Encodes, decodes into a fresh object, and checks the re-encoding is
// byte-identical (every field survived). Returns the decoded copy.
template <class T>
T round_trip(const T& m) {
  const auto bytes = encode(m);
  T out;
  EXPECT_EQ(out.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  EXPECT_EQ(encode(out), bytes);
  return out;
}

}  // namespace

TEST(LcmTypes, ImageRoundTrip) {
  const image_t m = fill::image();
  const image_t d = round_trip(m);
  EXPECT_EQ(d.width, 5);
  EXPECT_EQ(d.height, 3);
  EXPECT_EQ(d.pixelformat, image_t::PIXEL_FORMAT_RGB);
  ASSERT_EQ(d.data.size(), 45u);
  EXPECT_EQ(d.data[44], m.data[44]);
  ASSERT_EQ(d.nmetadata, 2);
  EXPECT_EQ(d.metadata[1].key, "exposure_us");
  EXPECT_EQ(d.metadata[1].value, m.metadata[1].value);
}

TEST(LcmTypes, ImageConstantsMatchBotCore) {
  // bot_core.image_t FourCC values, so libbot2 tools read our images.
  EXPECT_EQ(image_t::PIXEL_FORMAT_GRAY, 1497715271);
  EXPECT_EQ(image_t::PIXEL_FORMAT_RGB, 859981650);
  EXPECT_EQ(image_t::PIXEL_FORMAT_BGR, 861030210);
  EXPECT_EQ(image_t::PIXEL_FORMAT_MJPEG, 1196444237);
}

TEST(LcmTypes, CameraInfoRoundTrip) {
  const camera_info_t d = round_trip(fill::camera_info());
  EXPECT_DOUBLE_EQ(d.K[0], 617.42);
  EXPECT_DOUBLE_EQ(d.K[5], 248.27);
  EXPECT_EQ(d.distortion_model, "plumb_bob");
  ASSERT_EQ(d.ndistortion, 5);
  EXPECT_DOUBLE_EQ(d.distortion[1], -0.274);
}

TEST(LcmTypes, TrackedPoseRoundTrip) {
  const tracked_pose_t d = round_trip(fill::tracked_pose());
  EXPECT_EQ(d.status, tracked_pose_t::STATUS_TRACKING);
  EXPECT_EQ(d.source_utime, 1234567);
  EXPECT_DOUBLE_EQ(d.pose.translation[2], 0.41);
  ASSERT_EQ(d.nmarkers, 4);
  EXPECT_DOUBLE_EQ(d.markers[3].u, 330.25);
  EXPECT_EQ(d.markers[3].id, 3);
}

TEST(LcmTypes, JointStateRoundTrip) {
  const joint_state_t d = round_trip(fill::joint_state());
  ASSERT_EQ(d.num_joints, 6);
  EXPECT_EQ(d.name[4], "RWristYaw");
  EXPECT_DOUBLE_EQ(d.position[2], 0.3);
  EXPECT_DOUBLE_EQ(d.base_velocity[2], -0.2);
}

TEST(LcmTypes, CommandsRoundTrip) {
  const joint_command_t j = round_trip(fill::joint_command());
  ASSERT_EQ(j.num_joints, 5);
  EXPECT_DOUBLE_EQ(j.velocity[4], -0.5);
  EXPECT_EQ(j.source_utime, 99);
  const base_command_t b = round_trip(fill::base_command());
  EXPECT_DOUBLE_EQ(b.vx, 0.12);
  EXPECT_DOUBLE_EQ(b.wz, -0.3);
  const hand_command_t h = round_trip(fill::hand_command());
  EXPECT_EQ(h.mode, hand_command_t::MODE_CLOSE);
  EXPECT_DOUBLE_EQ(h.max_effort, 0.6);
}

TEST(LcmTypes, ServoMessagesRoundTrip) {
  const servo_status_t s = round_trip(fill::servo_status());
  EXPECT_EQ(s.state, servo_status_t::STATE_ARM_SERVO);
  EXPECT_EQ(s.state_name, "ARM_SERVO");
  EXPECT_EQ(s.boot_utime, 1700000000000000);
  EXPECT_DOUBLE_EQ(s.error[5], 0.06);
  ASSERT_EQ(s.ncommand, 5);
  EXPECT_EQ(s.command_name[0], "RShoulderPitch");
  const servo_control_t c = round_trip(fill::servo_control());
  EXPECT_EQ(c.command, servo_control_t::COMMAND_SET_GAIN);
  EXPECT_TRUE(c.override_gain);
  EXPECT_DOUBLE_EQ(c.arm_gain[1], 0.08);
}

TEST(LcmTypes, SimMessagesRoundTrip) {
  const sim_control_t c = round_trip(fill::sim_control());
  EXPECT_EQ(c.seed, 42);
  EXPECT_TRUE(c.scenario.randomise);
  ASSERT_EQ(c.scenario.num_start_joints, 2);
  EXPECT_EQ(c.scenario.start_joint_name[1], "RElbowRoll");
  EXPECT_EQ(c.scenario.hand_plate, "qr");
  EXPECT_TRUE(std::isnan(c.scenario.box_xy_yaw[2]));  // NaN = draw it

  const sim_truth_t t = round_trip(fill::sim_truth());
  ASSERT_EQ(t.ncontacts, 2);
  EXPECT_EQ(t.contacts[1].body_b, "box");
  EXPECT_DOUBLE_EQ(t.wMo.translation[0], 0.7);
  EXPECT_DOUBLE_EQ(t.calibration_offset[1], -0.02);

  const sim_status_t s = round_trip(fill::sim_status());
  EXPECT_EQ(s.grasp_outcome, sim_status_t::OUTCOME_SUCCESS);
  EXPECT_EQ(s.watchdog_stops, 3);

  const trial_result_t r = round_trip(fill::trial_result());
  EXPECT_TRUE(r.success);
  ASSERT_EQ(r.nstages, 3);
  EXPECT_EQ(r.stage_name[2], "ARM_SERVO");
  EXPECT_DOUBLE_EQ(r.stage_time[2], 12.5);
}

TEST(LcmTypes, FingerprintsAreDistinct) {
  const std::vector<int64_t> fps = {
      image_t::getHash(),        camera_info_t::getHash(),   tracked_pose_t::getHash(),
      joint_state_t::getHash(),  joint_command_t::getHash(), base_command_t::getHash(),
      hand_command_t::getHash(), servo_status_t::getHash(),  servo_control_t::getHash(),
      sim_control_t::getHash(),  sim_truth_t::getHash(),     sim_status_t::getHash(),
      trial_result_t::getHash()};
  EXPECT_EQ(std::set<int64_t>(fps.begin(), fps.end()).size(), fps.size());
}

TEST(LcmTypes, DecodeRejectsOtherTypeAndTruncation) {
  const auto pose_bytes = encode(fill::tracked_pose());
  image_t img;
  EXPECT_LT(img.decode(pose_bytes.data(), 0, static_cast<int>(pose_bytes.size())), 0);
  tracked_pose_t p;
  EXPECT_LT(p.decode(pose_bytes.data(), 0, static_cast<int>(pose_bytes.size()) - 9), 0);
}
