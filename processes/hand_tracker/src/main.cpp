// vsgrasp-hand-tracker: HAND_POSE (cMh) from the 4 roundels on the hand, or
// (--detector mbt) from the hand's own edges with ViSP's model-based tracker
// started from the joints' prediction (ROBOT_STATE through the nominal model).
// Online: CAMERA_BOTTOM + CAMERA_BOTTOM_INFO (+ ROBOT_STATE for mbt) in,
// HAND_POSE out, only the newest image processed when frames queue up.
// --detector fused: the roundels when all four are seen, the model-based
// tracker otherwise, the two compared on the frames both give a pose.
// Offline: --images or --video with --camera writes a CSV of per-frame
// detections and poses (marker detectors only: mbt and fused need the joints).
#include <cstdio>
#include <functional>
#include <opencv2/imgproc.hpp>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/camera/offline_frames.hpp"
#include "vsgrasp/camera/tracked_pose_csv.hpp"
#include "vsgrasp/files/config.hpp"
#include "vsgrasp/hand_tracker/fused_hand_detector.hpp"
#include "vsgrasp/hand_tracker/hand_pose_prediction.hpp"
#include "vsgrasp/hand_tracker/hand_tracker.hpp"
#include "vsgrasp/hand_tracker/mbt_hand_detector.hpp"
#include "vsgrasp/image_loop/newest_image_loop.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/robot_model/robot_model.hpp"
#include "vsgrasp/vision/calibration_file.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::hand;

namespace {

// What both detectors' online loops do with a pose: stamp it on the clock
// (its processing time from receipt to publication), publish it, count it,
// and say every 300 frames how many tracked.
struct PosePublisher {
  LcmNode& node;
  const Clock& clock;
  const std::string& channel;
  uint64_t processed = 0, tracked = 0;
  void operator()(tracked_pose_t m, const image_t& img, int64_t recv_utime) {
    m.utime = clock.is_sim() ? std::max(clock.now(), img.utime) : wall_utime();
    m.processing_us = wall_utime() - recv_utime;  // receipt to publication
    node.publish(channel, m);
    ++processed;
    if (m.status == tracked_pose_t::STATUS_TRACKING) ++tracked;
    if (processed % 300 == 0) log_info(processed, " frames, ", tracked, " tracked, ", node.total_rejected(), " rejected messages");
  }
};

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

// --detector mbt or fused: the joints predict the hand, the hand's edges
// (and for fused the roundels) give its pose.
template <class Detector>
int run_predicted(const CommonOptions& common, const std::string& what, const std::function<std::unique_ptr<Detector>()>& make,
                  const std::string& urdf, const std::string& images, const std::string& video, const std::string& image_channel,
                  const std::string& out_channel, const std::string& robot_channel, int64_t max_gap_us,
                  const std::function<void(const Detector&)>& summary) {
  if (!images.empty() || !video.empty()) {
    log_error("--detector ", what, " needs the joint states (ROBOT_STATE) to predict the hand: online only");
    return 2;
  }
  std::unique_ptr<Detector> det;
  std::unique_ptr<HandPosePrediction> prediction;
  try {
    det = make();
    prediction = std::make_unique<HandPosePrediction>(RobotModel::load(urdf));
  } catch (const std::exception& e) {
    log_error(e.what());
    return 2;
  }
  const std::unique_ptr<LcmNode> node = open_lcm_node(common.lcm_url);
  if (!node) return 2;
  Clock clock = make_clock(common);
  uint64_t refused_joints = 0;
  PosePublisher publish{*node, clock, out_channel};
  node->subscribe<joint_state_t>(robot_channel, [&](const joint_state_t& js, const MessageInfo&) {
    std::string why;
    if (!prediction->add(js, &why) && ++refused_joints % 100 == 1) log_warn(robot_channel, " refused: ", why);
  });
  log_info("detector ", what, ", joints from ", robot_channel, ", LCM ", node->url());
  const NewestImageStats st = run_newest_image_loop(
      *node, image_channel, clock, [&](const camera_info_t& info) { det->set_camera(info); },
      [&](const image_t& img, int64_t recv_utime) {
        if (const auto p = prediction->at(img.utime, max_gap_us)) det->set_prediction(*p);
        else det->clear_prediction();
        publish(det->process(img), img, recv_utime);
        if (publish.processed % 300 == 0) summary(*det);
      });
  log_info(publish.processed, " frames, ", publish.tracked, " tracked, ", st.skipped, " skipped as stale");
  summary(*det);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-hand-tracker: the hand pose from the roundels on the hand");
  CommonOptions common;
  add_common_options(app, common);
  HandTrackerParams params;
  std::string plate = models_dir() + "/hand_plate.yaml", images, video, calib, csv;
  std::string image_channel = "CAMERA_BOTTOM", out_channel = "HAND_POSE", robot_channel = "ROBOT_STATE";
  std::string detector = "roundel", urdf = models_dir() + "/pepper.urdf";
  MbtHandParams mbt_params;
  mbt_params.model = models_dir() + "/hand.cao";
  mbt_params.config = models_dir() + "/hand.xml";
  double max_joint_gap_s = 0.1;
  FusedHandParams fused_params;
  bool no_coarse = false;
  app.add_option("--detector", detector,
                 "roundel, qr, dot2 (markers), mbt (the hand's edges, no markers) or fused (roundels when all four are seen, mbt otherwise)")
      ->check(CLI::IsMember({"roundel", "qr", "dot2", "mbt", "fused"}))
      ->capture_default_str();
  app.add_option("--hand-model", mbt_params.model, "mbt: the hand's .cao (models/hand.cao)")->capture_default_str();
  app.add_option("--hand-config", mbt_params.config, "mbt: tracker settings (models/hand.xml)")->capture_default_str();
  app.add_option("--mbt-features", mbt_params.features, "mbt: edge or edge+klt")
      ->check(CLI::IsMember({"edge", "edge+klt"}))
      ->capture_default_str();
  app.add_flag("--mbt-no-coarse", no_coarse, "mbt: start ViSP from the prediction alone (no edge-agreement search over its uncertainty)");
  app.add_option("--mbt-min-agreement", mbt_params.min_edge_agreement, "mbt: edge agreement (0..1) below which the pose is LOST")
      ->capture_default_str();
  app.add_option("--fused-agree-m", fused_params.agree_m, "fused: roundel and mbt poses farther apart disagree (m)")->capture_default_str();
  app.add_option("--fused-agree-deg", fused_params.agree_deg, "fused: ... or turned farther apart (deg)")->capture_default_str();
  app.add_option("--model", urdf, "mbt: the nominal robot model that predicts the hand from the joints")->capture_default_str();
  app.add_option("--robot-channel", robot_channel, "mbt: joint states")->capture_default_str();
  app.add_option("--max-joint-gap", max_joint_gap_s, "mbt: a joint reading farther than this from the image's time predicts nothing (s)")
      ->capture_default_str();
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
  mbt_params.coarse_search = !no_coarse;
  const auto max_gap_us = static_cast<int64_t>(max_joint_gap_s * 1e6);
  if (detector == "mbt")
    return run_predicted<MbtHandDetector>(
        common, "mbt (" + mbt_params.features + ", " + mbt_params.model + ")",
        [&] { return std::make_unique<MbtHandDetector>(mbt_params); }, urdf, images, video, image_channel, out_channel, robot_channel,
        max_gap_us, [](const MbtHandDetector&) {});
  params.detector = "roundel";
  if (detector == "fused")
    return run_predicted<FusedHandDetector>(
        common, "fused (roundels, else mbt " + mbt_params.features + ")",
        [&] { return std::make_unique<FusedHandDetector>(load_hand_plate_layout(plate), params, mbt_params, fused_params); }, urdf,
        images, video, image_channel, out_channel, robot_channel, max_gap_us, [](const FusedHandDetector& f) {
          const auto& c = f.counts();
          log_info("fused: ", c.by_roundel, " frames by the roundels, ", c.by_mbt, " by mbt, ", c.lost, " lost; ", c.compared,
                   " compared, ", c.disagreed, " disagreed (worst ", c.worst_m * 1000, " mm, ", c.worst_deg, " deg)");
        });
  params.detector = detector;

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
  PosePublisher publish{*node, clock, out_channel};
  log_info("detector ", tracker->detector_name(), ", LCM ", node->url());
  const NewestImageStats st = run_newest_image_loop(
      *node, image_channel, clock, [&](const camera_info_t& info) { tracker->set_camera(info); },
      [&](const image_t& img, int64_t recv_utime) {
        publish(tracker->process(img), img, recv_utime);
      });
  log_info(publish.processed, " frames, ", publish.tracked, " tracked, ", st.skipped, " skipped as stale");
  return 0;
}
