#include <cstdlib>
// vsgrasp-object-tracker: OBJECT_POSE (cMo) of the box with ViSP's model-based
// tracker (edges + KLT). Online: CAMERA_BOTTOM + CAMERA_BOTTOM_INFO in, the
// newest image processed; HAND_POSE and ROBOT_STATE in for the hand mask
// (--hand-mask on: the hand's silhouette of each image, from the pose of that
// image, is kept out of the tracker's features), and ROBOT_STATE for the head
// motion prediction (--head-prediction on: each image tracked from the last
// pose carried through the head's and the base's motion since). Offline: --images or --video with --model,
// --config, --camera (or the <camera> of a ViSP config) and --init-pose,
// writing a CSV of per-frame pose and status.
#include <opencv2/imgproc.hpp>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/camera/offline_frames.hpp"
#include "vsgrasp/camera/tracked_pose_csv.hpp"
#include "vsgrasp/files/config.hpp"
#include "vsgrasp/image_loop/newest_image_loop.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/object_tracker/far_fix.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/object_tracker/hand_pose_match.hpp"
#include "vsgrasp/object_tracker/hand_silhouette.hpp"
#include "vsgrasp/object_tracker/head_motion_prediction.hpp"
#include "vsgrasp/object_tracker/keypoint_file.hpp"
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"
#include "vsgrasp/object_tracker/object_tracker.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/vision/calibration_file.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::object;

namespace {

// The <camera> of a ViSP tracker config (px py u0 v0), for a given image size.
std::optional<camera_info_t> camera_from_tracker_config(const std::string& xml, int width, int height) {
  const auto root = load_config(xml);
  const ConfigNode& conf = root->child("conf");
  if (!conf.has("camera")) return std::nullopt;
  const ConfigNode& c = conf.child("camera");
  return make_camera_info(width, height, c.get_double("px"), c.get_double("py"), c.get_double("u0"), c.get_double("v0"));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-object-tracker: the box pose with ViSP's model-based tracker (edges + KLT)");
  CommonOptions common;
  add_common_options(app, common);
  ObjectTrackerParams params;
  params.model = models_dir() + "/box.cao";
  params.config = models_dir() + "/box.xml";
  std::string images, video, calib, init_pose, csv, image_channel = "CAMERA_BOTTOM", out_channel = "OBJECT_POSE";
  app.add_option("--model", params.model, "CAD model (.cao)")->capture_default_str();
  app.add_option("--config", params.config, "ViSP tracker configuration (.xml)")->capture_default_str();
  app.add_option("--features", params.features, "edge, klt or edge+klt")->check(CLI::IsMember({"edge", "klt", "edge+klt"}))->capture_default_str();
  app.add_option("--edge-factor", params.edge_factor, "edge+klt: weight of the moving edges against the KLT points")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--max-projection-error", params.max_projection_error_deg, "LOST above this projection error (deg)")->capture_default_str();
  app.add_option("--min-features", params.min_features, "LOST below this many features")->capture_default_str();
  app.add_option("--refresh-frames", params.refresh_frames,
                 "seed the features again from the tracked pose every N TRACKING frames (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--anchor-frames", params.anchor.every_frames,
                 "search the keypoints every N TRACKING frames and go on from their pose when it agrees (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--anchor-max-tilt", params.anchor.max_tilt_rad,
                 "rad: refuse a keypoint pose whose vertical turned this much from the tracked one (the box stands)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--anchor-early", params.anchor.early_m,
                 "m: search the keypoints early when the tracked pose leaves their last pose (carried by the camera's motion) by this much (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--anchor-early-frames", params.anchor.early_min_frames,
                 "the early keypoint searches at most once in this many TRACKING frames")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--init-pose", init_pose, "initial pose, ViSP .pos (tx ty tz thetaux thetauy thetauz)");
  std::string init_click;
  app.add_option("--init-click", init_click, "manual initialisation: click the points of this .init file (needs a display)");
  std::string keypoints = box_keypoints_path();
  bool auto_init = false, no_auto_init = false;
  app.add_option("--keypoints", keypoints, "keypoint learning data for automatic (re)initialisation (vsgrasp-learn-box)")
      ->capture_default_str();
  app.add_flag("--auto-init", auto_init, "offline: initialise from keypoints instead of --init-pose (online: the default)");
  app.add_flag("--no-auto-init", no_auto_init, "online: no keypoint (re)initialisation (needs --init-pose)");
  app.add_option("--images", images, "offline: folder or glob of images");
  app.add_option("--video", video, "offline: video file");
  app.add_option("--camera", calib, "calibration file (default offline: the config's <camera>; online: CAMERA_BOTTOM_INFO)");
  app.add_option("--csv", csv, "offline: CSV output (default: standard output)");
  app.add_option("--image-channel", image_channel)->capture_default_str();
  app.add_option("--channel", out_channel, "output channel")->capture_default_str();
  std::string hand_mask = "off", urdf = models_dir() + "/pepper.urdf", hand_channel = "HAND_POSE", state_channel = "ROBOT_STATE";
  HandPoseMatchParams match_params;
  double hand_wait = 0.05;
  int margin_px = 2;
  double mask_range = 0.3;
  app.add_option("--hand-mask", hand_mask,
                 "online: keep the hand's silhouette (from HAND_POSE, else ROBOT_STATE and the model) out of the features")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();  // off: on 4 lab trials it made the ARM_SERVO object error worse (processes/README.md)
  app.add_option("--urdf", urdf, "robot model for the hand's shapes and the joints' hand pose")->capture_default_str();
  app.add_option("--hand-margin", match_params.hand_margin_m, "m around the hand placed by HAND_POSE")->capture_default_str();
  app.add_option("--model-margin", match_params.model_margin_m, "m around the hand placed by ROBOT_STATE")->capture_default_str();
  app.add_option("--hand-wait", hand_wait, "s to wait for the HAND_POSE of an image before using ROBOT_STATE")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--min-visible", params.min_visible_fraction,
                 "LOST (occluded by the hand) below this fraction of the box outside the hand")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  bool occlusion_core = false;
  app.add_flag("--occlusion-core,!--no-occlusion-core", occlusion_core,
               "judge the box occluded (--min-visible) by the hand's shapes without the margin (the margin only keeps "
               "features out)");
  app.add_option("--mask-range", mask_range, "m: the hand mask only with the hand this near the tracked box")
      ->capture_default_str();
  std::string head_prediction = "on";
  HeadMotionParams head_params;
  double head_bound = head_params.state_bound_us * 1e-6;
  app.add_option("--head-prediction", head_prediction,
                 "online: start each image from the last pose carried through the camera's motion since (ROBOT_STATE, "
                 "the nominal head model)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--head-min-px", params.predicted_min_px,
                 "the head prediction moves the tracker only when the box moves this many pixels or more")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--head-edge-factor", params.predicted_edge_factor,
                 "edge+klt: weight of the moving edges on the frames the head prediction moved the tracker")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--head-state-bound", head_bound, "s: the head prediction only with ROBOT_STATE this near both images")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.add_option("--hand-channel", hand_channel)->capture_default_str();
  app.add_option("--state-channel", state_channel)->capture_default_str();
  if (const int rc = parse_command_line(app, argc, argv, common, "vsgrasp-object-tracker"); rc >= 0) return rc;

  std::unique_ptr<ObjectTracker> tracker;
  std::shared_ptr<KeypointInitialiser> kp;  // online: its far fix goes on INITIALISING messages (far_fix.hpp)
  std::optional<vpHomogeneousMatrix> initial;
  try {
    tracker = std::make_unique<ObjectTracker>(params);
    if (!calib.empty()) tracker->set_camera(load_calibration(calib));
    if (!init_pose.empty()) initial = load_pos(init_pose);
    if (!init_click.empty()) {
      check_init_file(init_click);
      if (!std::getenv("DISPLAY") || !*std::getenv("DISPLAY"))
        throw std::runtime_error("--init-click needs a display ($DISPLAY is not set): use --init-pose or --auto-init");
    }
    const bool offline = !images.empty() || !video.empty();
    if ((offline && auto_init) || (!offline && !no_auto_init)) {
      kp = std::make_shared<KeypointInitialiser>();
      kp->load(keypoints);
      log_info("automatic initialisation from ", kp->reference_size(), " keypoints (", keypoints, ")");
      tracker->set_initialiser([kp](const vpImage<unsigned char>& I, const vpCameraParameters& cam) { return kp->detect(I, cam); });
    }
  } catch (const std::exception& e) {
    log_error(e.what());
    return 2;
  }

  if (!images.empty() || !video.empty()) {
    if (!initial && !auto_init && init_click.empty()) {
      log_error("offline mode needs --init-pose FILE, --init-click FILE.init or --auto-init");
      return 2;
    }
    std::string why;
    auto os = camera::open_csv(csv, &why);
    if (!os) {
      log_error(why);
      return 2;
    }
    camera::TrackedPoseCsv rows(*os, "projection_error_deg");
    long n = 0, tracked = 0;
    std::string fatal;
    const bool ok = camera::for_each_offline_frame(images, video, [&](const camera::OfflineFrame& f) {
      ++n;
      if (!fatal.empty()) return;
      if (f.gray.empty()) {
        log_warn(f.error);
        return;
      }
      if (!tracker->has_camera()) {
        try {
          auto c = camera_from_tracker_config(params.config, f.gray.cols, f.gray.rows);
          if (!c) {
            fatal = "no --camera and no <camera> in " + params.config;
            return;
          }
          tracker->set_camera(*c);
        } catch (const std::exception& e) {
          fatal = e.what();
          return;
        }
      }
      if (f.index == 0 && initial) tracker->init_from_pose(f.gray, *initial);
      if (f.index == 0 && !initial && !init_click.empty()) {
        try {
          tracker->init_click(f.gray, init_click);
        } catch (const std::exception& e) {
          fatal = e.what();
          return;
        }
      }
      const tracked_pose_t m = tracker->process(f.gray, f.index * 33333);
      if (m.status == tracked_pose_t::STATUS_TRACKING) ++tracked;
      rows.write(f.index, f.name, m);
    }, &why);
    if (!ok || !fatal.empty()) {
      log_error(ok ? fatal : why);
      return 2;
    }
    log_info(n, " frames, ", tracked, " tracked (", tracker->features_name(), ")");
    return 0;
  }

  const std::unique_ptr<LcmNode> node = open_lcm_node(common.lcm_url);
  if (!node) return 2;
  std::unique_ptr<HandPoseMatch> hands;
  std::optional<HandSilhouette> silhouette;
  std::shared_ptr<HeadMotionPrediction> head;
  if (hand_mask == "on" || head_prediction == "on") {
    std::shared_ptr<const RobotModel> model;
    try {
      model = RobotModel::load(urdf);
      if (head_prediction == "on") {
        head_params.state_bound_us = static_cast<int64_t>(head_bound * 1e6);
        head = std::make_shared<HeadMotionPrediction>(model, head_params);
      }
    } catch (const std::exception& e) {
      log_error(urdf, ": ", e.what());
      return 2;
    }
    if (hand_mask == "on") {
      try {
        silhouette = HandSilhouette::from_model(*model);
        hands = std::make_unique<HandPoseMatch>(model, match_params);
      } catch (const std::exception& e) {
        log_error("--hand-mask on: ", e.what());
        return 2;
      }
      log_info("hand mask: ", silhouette->shapes().size(), " shapes of ", urdf, ", margin ", match_params.hand_margin_m * 1000,
               " mm (", hand_channel, "), ", match_params.model_margin_m * 1000, " mm (", state_channel, ")");
      node->subscribe<tracked_pose_t>(hand_channel, [&](const tracked_pose_t& m, const MessageInfo&) { hands->on_hand_pose(m); });
    }
    if (head) {
      tracker->set_camera_motion([head](int64_t from, int64_t to) { return head->cMc(from, to); });
      log_info("head motion prediction: ", state_channel, " within ", head_params.state_bound_us * 1e-3, " ms of each image");
    }
    node->subscribe<joint_state_t>(state_channel, [&](const joint_state_t& m, const MessageInfo&) {
      if (hands) hands->on_robot_state(m);
      if (head) head->on_robot_state(m);
    });
  }
  // A servo RESET begins a new grasp: the track of the last one is forgotten
  // and the box looked for again (a simulator's reset moves the world under a
  // running track, which then holds a stale pose; issue 13's paper profile).
  node->subscribe<servo_control_t>("SERVO_CONTROL", [&](const servo_control_t& m, const MessageInfo&) {
    if (m.command == servo_control_t::COMMAND_RESET && tracker->initialised()) {
      tracker->reset();
      log_info("SERVO_CONTROL reset: looking for the object again");
    }
  });
  Clock clock = make_clock(common);
  bool need_init = initial.has_value();
  bool need_click = !init_click.empty() && !initial;
  uint64_t processed = 0, tracked = 0;
  int last_status = -1;
  log_info("features ", tracker->features_name(), ", LCM ", node->url());
  const NewestImageStats st = run_newest_image_loop(
      *node, image_channel, clock, [&](const camera_info_t& info) { tracker->set_camera(info); },
      [&](const image_t& img, int64_t recv_utime) {
        if (need_init && tracker->has_camera()) {
          try {
            tracker->init_from_pose(to_gray_mat(img), *initial);
            need_init = false;
          } catch (const std::exception& e) {
            log_warn("initial pose: ", e.what());
          }
        }
        if (need_click && tracker->has_camera()) {
          try {
            tracker->init_click(to_gray_mat(img), init_click);
          } catch (const std::exception& e) {
            log_warn("manual initialisation: ", e.what());
          }
          need_click = false;
        }
        tracked_pose_t m;
        if (hands && tracker->has_camera()) {
          // The HAND_POSE of this very image (the hand tracker works on it at
          // the same time): wait for it a little, then take what there is.
          // Messages handled meanwhile may bring a newer image into the
          // loop's buffer, which img refers to: work on a copy.
          const image_t frame = img;
          const int64_t until = wall_utime() + static_cast<int64_t>(hand_wait * 1e6);
          while (!hands->has_hand_pose_for(frame.utime) && !shutdown_requested()) {
            const int64_t left = until - wall_utime();
            if (left <= 0 || node->handle(left * 1e-6) < 0) break;
          }
          // Only with the hand near the box (its grasp frame within
          // --mask-range of the tracked box): the features slide onto the
          // hand there; far from it (the arm at rest in stage 1, the hand
          // near the camera) a mask from the joints' pose hides the box for nothing.
          const auto h = hands->match(frame.utime);
          const bool near = h && tracker->initialised() &&
                            translation_distance(h->cMh, tracker->pose()) <= mask_range;
          if (h && near) {
            const camera_info_t& info = tracker->camera();
            cv::Mat around = silhouette->mask(h->cMh, tracker->pinhole(), info.width, info.height, h->margin_m, margin_px);
            if (occlusion_core)
              tracker->set_hand_mask(around, silhouette->mask(h->cMh, tracker->pinhole(), info.width, info.height, 0.0));
            else
              tracker->set_hand_mask(around);
          }
          m = tracker->process(frame);
        } else {
          m = tracker->process(img);
        }
        if (kp) attach_far_fix(m, kp->last_report());
        m.utime = clock.is_sim() ? std::max(clock.now(), img.utime) : wall_utime();
        m.processing_us = wall_utime() - recv_utime;
        node->publish(out_channel, m);
        if (m.status != last_status) {
          static const char* names[] = {"LOST", "TRACKING", "INITIALISING"};
          log_info("frame ", img.utime, ": ", names[m.status % 3], m.reason.empty() ? "" : " (" + m.reason + ")");
          last_status = m.status;
        }
        ++processed;
        if (m.status == tracked_pose_t::STATUS_TRACKING) ++tracked;
      });
  const uint64_t skipped = st.skipped;
  log_info(processed, " frames, ", tracked, " tracked, ", skipped, " skipped as stale");
  if (const AnchorCounts& a = tracker->anchor_counts(); a.searches > 0)
    log_info("keypoint anchor: ", a.searches, " searches, ", a.anchored, " anchored, ", a.moved, " moved, ", a.disagreed,
             " disagreed, ", a.not_found, " found nothing, ", a.tilted, " refused as tilted; ", a.early,
             " searched early (the pose left the keypoints' last one)");
  if (kp)
    log_info("far fixes: ", kp->far_counts().keypoints, " from keypoints, ", kp->far_counts().texture, " from the texture search; refused: ",
             kp->far_counts().refused_far, " beyond ", kp->params().far_max_distance, " m, ", kp->far_counts().refused_near, " within ",
             kp->params().far_min_distance, " m");
  if (hands) {
    const HandMatchCounts& c = hands->counts();
    log_info("hand mask: ", c.hand, " images from HAND_POSE, ", c.model, " from ROBOT_STATE, ", c.none,
             " without (", c.hand_lost, " with the hand LOST, ", c.mismatched, " with no HAND_POSE of the image); ",
             tracker->occluded_frames(), " frames occluded by the hand");
  }
  if (head) {
    const HeadMotionCounts& c = head->counts();
    log_info("head motion prediction: ", c.predicted, " poses predicted, ", tracker->predicted_frames(),
             " images tracked from the predicted pose (the box moved ", params.predicted_min_px, " px or more), ", c.no_state,
             " not predicted (no ", state_channel, " within ", head_params.state_bound_us * 1e-3, " ms of the image or of the last tracked one)");
  }
  return 0;
}
