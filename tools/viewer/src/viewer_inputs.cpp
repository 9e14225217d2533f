#include "vsgrasp/viewer/viewer_inputs.hpp"

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

namespace vsgrasp::viewer {

namespace {
// Logs the first few rejections of a kind, then every 100th.
void warn_bad(uint64_t n, const std::string& channel, const std::string& why) {
  if (n <= 3 || n % 100 == 0) log_warn(channel, ": ignored (", n, " so far): ", why);
}
}  // namespace

void subscribe_viewer_inputs(LcmNode& node, FramePairing& pairing, const ViewerChannels& ch, IntakeStats& stats) {
  const std::string info_channel = ch.camera_info.empty() ? ch.image + "_INFO" : ch.camera_info;
  node.subscribe<image_t>(ch.image, [&pairing, &stats, ch](const image_t& img, const MessageInfo&) {
    ++stats.images;
    try {
      pairing.add_image(img.utime, to_mat(img), wall_utime());
    } catch (const std::exception& e) {
      warn_bad(++stats.bad_images, ch.image, e.what());
    }
  });
  node.subscribe<camera_info_t>(info_channel, [&pairing, &stats, info_channel](const camera_info_t& info, const MessageInfo&) {
    ++stats.infos;
    try {
      validate_camera_info(info);
      pairing.add_camera_info(info, wall_utime());
    } catch (const std::exception& e) {
      warn_bad(++stats.bad_infos, info_channel, e.what());
    }
  });
  auto pose_handler = [&pairing, &stats](Source s, const std::string& channel) {
    return [&pairing, &stats, s, channel](const tracked_pose_t& p, const MessageInfo&) {
      ++(s == Source::Object ? stats.objects : stats.hands);
      if (p.status != tracked_pose_t::STATUS_LOST && !is_valid_pose(p.pose)) {
        warn_bad(++stats.bad_poses, channel, "pose with a non-finite value or a non-unit quaternion");
        return;
      }
      if (p.status != tracked_pose_t::STATUS_LOST && p.status != tracked_pose_t::STATUS_TRACKING &&
          p.status != tracked_pose_t::STATUS_INITIALISING) {
        warn_bad(++stats.bad_poses, channel, "unknown status " + std::to_string(p.status));
        return;
      }
      pairing.add_pose(s, p, wall_utime());
    };
  };
  node.subscribe<tracked_pose_t>(ch.object, pose_handler(Source::Object, ch.object));
  node.subscribe<tracked_pose_t>(ch.hand, pose_handler(Source::Hand, ch.hand));
  node.subscribe<servo_status_t>(ch.servo, [&pairing, &stats](const servo_status_t& s, const MessageInfo&) {
    ++stats.servos;
    pairing.add_servo_status(s, wall_utime());
  });
}

}  // namespace vsgrasp::viewer
