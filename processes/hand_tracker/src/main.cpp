// vsgrasp-hand-tracker: HAND_POSE (cMh) from the 4 roundels on the hand.
// Online: CAMERA_BOTTOM + CAMERA_BOTTOM_INFO in, HAND_POSE out, only the
// newest image processed when frames queue up. Offline: --images or --video
// with --camera writes a CSV of per-frame detections and poses.
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/camera/offline_frames.hpp"
#include "vsgrasp/camera/tracked_pose_csv.hpp"
#include "vsgrasp/files/config.hpp"
#include "vsgrasp/hand_tracker/hand_tracker.hpp"
#include "vsgrasp/image_loop/newest_image_loop.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/vision/calibration_file.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::hand;

namespace {

int run_offline(HandTracker& tracker, const std::string& images, const std::string& video, const std::string& csv) {
  std::string why;
  auto os = camera::open_csv(csv, &why);
  if (!os) {
    log_error(why);
    return 2;
  }
  camera::TrackedPoseCsv rows(*os, "reprojection_px", 4);
  long n = 0, tracked = 0;
  const bool ok = camera::for_each_offline_frame(images, video, [&](const camera::OfflineFrame& f) {
    tracked_pose_t m;
    if (f.gray.empty()) {
      m.status = tracked_pose_t::STATUS_LOST;
      m.reason = f.error;
      m.nmarkers = 0;
      m.reprojection_error = 0;
      m.pose = identity_pose();
      m.processing_us = 0;
    } else {
      m = tracker.process(f.gray, f.index);
    }
    if (m.status == tracked_pose_t::STATUS_TRACKING) ++tracked;
    rows.write(f.index, f.name, m);
    ++n;
  }, &why);
  if (!ok) {
    log_error(why);
    return 2;
  }
  log_info(n, " frames, ", tracked, " tracked (", tracker.detector_name(), ")");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-hand-tracker: the hand pose from the roundels on the hand");
  CommonOptions common;
  add_common_options(app, common);
  HandTrackerParams params;
  std::string plate = models_dir() + "/hand_plate.yaml", images, video, calib, csv;
  std::string image_channel = "CAMERA_BOTTOM", out_channel = "HAND_POSE";
  app.add_option("--detector", params.detector, "roundel, qr or dot2")->check(CLI::IsMember({"roundel", "qr", "dot2"}))->capture_default_str();
  app.add_option("--plate", plate, "marker plate layout (models/hand_plate.yaml)")->capture_default_str();
  app.add_option("--max-reprojection", params.max_reprojection_px, "RMS reprojection error above which the pose is LOST (px)")
      ->capture_default_str();
  app.add_option("--images", images, "offline: folder or glob of images");
  app.add_option("--video", video, "offline: video file");
  app.add_option("--camera", calib, "calibration file (offline mode; online it comes from CAMERA_BOTTOM_INFO)");
  app.add_option("--csv", csv, "offline: CSV output (default: standard output)");
  app.add_option("--image-channel", image_channel)->capture_default_str();
  app.add_option("--channel", out_channel, "output channel")->capture_default_str();
  if (const int rc = parse_command_line(app, argc, argv, common, "vsgrasp-hand-tracker"); rc >= 0) return rc;

  std::unique_ptr<HandTracker> tracker;
  try {
    tracker = std::make_unique<HandTracker>(load_hand_plate_layout(plate), params);
    if (!calib.empty()) tracker->set_camera(load_calibration(calib));
  } catch (const std::exception& e) {
    log_error(e.what());
    return 2;
  }
  if (!images.empty() || !video.empty()) {
    if (!images.empty() && !video.empty()) {
      log_error("--images and --video exclude each other");
      return 2;
    }
    if (!tracker->has_camera()) {
      log_error("offline mode needs --camera CALIB");
      return 2;
    }
    return run_offline(*tracker, images, video, csv);
  }

  const std::unique_ptr<LcmNode> node = open_lcm_node(common.lcm_url);
  if (!node) return 2;
  Clock clock = make_clock(common);
  uint64_t tracked = 0, processed = 0;
  log_info("detector ", tracker->detector_name(), ", LCM ", node->url());
  const NewestImageStats st = run_newest_image_loop(
      *node, image_channel, clock, [&](const camera_info_t& info) { tracker->set_camera(info); },
      [&](const image_t& img, int64_t recv_utime) {
        tracked_pose_t m = tracker->process(img);
        m.utime = clock.is_sim() ? std::max(clock.now(), img.utime) : wall_utime();
        m.processing_us = wall_utime() - recv_utime;  // receipt to publication
        node->publish(out_channel, m);
        ++processed;
        if (m.status == tracked_pose_t::STATUS_TRACKING) ++tracked;
        if (processed % 300 == 0)
          log_info(processed, " frames, ", tracked, " tracked, ", node->total_rejected(), " rejected messages");
      });
  const uint64_t skipped = st.skipped;
  log_info(processed, " frames, ", tracked, " tracked, ", skipped, " skipped as stale");
  return 0;
}
