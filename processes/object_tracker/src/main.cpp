#include <cstdlib>
// vsgrasp-object-tracker: OBJECT_POSE (cMo) of the box with ViSP's model-based
// tracker (edges + KLT). Online: CAMERA_BOTTOM + CAMERA_BOTTOM_INFO in, the
// newest image processed. Offline: --images or --video with --model,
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
#include "vsgrasp/object_tracker/keypoint_file.hpp"
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"
#include "vsgrasp/object_tracker/object_tracker.hpp"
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
  if (const int rc = parse_command_line(app, argc, argv, common, "vsgrasp-object-tracker"); rc >= 0) return rc;

  std::unique_ptr<ObjectTracker> tracker;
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
      auto kp = std::make_shared<KeypointInitialiser>();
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
        tracked_pose_t m = tracker->process(img);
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
  return 0;
}
