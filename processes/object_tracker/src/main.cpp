// vsgrasp-object-tracker: OBJECT_POSE (cMo) of the box with ViSP's model-based
// tracker (edges + KLT). Online: CAMERA_BOTTOM + CAMERA_BOTTOM_INFO in, the
// newest image processed. Offline: --images or --video with --model,
// --config, --camera (or the <camera> of a ViSP config) and --init-pose,
// writing a CSV of per-frame pose and status.
#include <fstream>
#include <iomanip>
#include <opencv2/imgproc.hpp>

#include "vsgrasp/camera/frame_source.hpp"
#include "vsgrasp/common/calibration_file.hpp"
#include "vsgrasp/common/camera_model.hpp"
#include "vsgrasp/common/cli.hpp"
#include "vsgrasp/common/config.hpp"
#include "vsgrasp/common/image_convert.hpp"
#include "vsgrasp/common/lcm_node.hpp"
#include "vsgrasp/common/log.hpp"
#include "vsgrasp/common/pose_convert.hpp"
#include "vsgrasp/common/shutdown.hpp"
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"
#include "vsgrasp/object_tracker/object_tracker.hpp"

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

void csv_row(std::ostream& os, long frame, const std::string& source, const tracked_pose_t& m) {
  std::string reason = m.reason;
  for (char& c : reason)
    if (c == ',' || c == '"') c = ';';
  const char* st = m.status == tracked_pose_t::STATUS_TRACKING ? "TRACKING" : m.status == tracked_pose_t::STATUS_LOST ? "LOST" : "INITIALISING";
  os << frame << "," << source << "," << st << "," << reason << "," << std::setprecision(6) << m.reprojection_error << ","
     << m.nfeatures_edge << "," << m.nfeatures_klt;
  const vpHomogeneousMatrix M = to_vp(m.pose);
  const vpTranslationVector t = M.getTranslationVector();
  const vpThetaUVector tu(M.getRotationMatrix());
  for (int i = 0; i < 3; ++i) os << "," << std::setprecision(9) << t[static_cast<unsigned>(i)];
  for (int i = 0; i < 3; ++i) os << "," << std::setprecision(9) << tu[static_cast<unsigned>(i)];
  os << "," << m.processing_us << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-object-tracker: the box pose with ViSP's model-based tracker (edges + KLT)");
  CommonOptions common;
  add_common_options(app, common);
  ObjectTrackerParams params;
  params.model = std::string(VSGRASP_MODELS_DIR) + "/box.cao";
  params.config = std::string(VSGRASP_MODELS_DIR) + "/box.xml";
  std::string images, video, calib, init_pose, csv, image_channel = "CAMERA_BOTTOM", out_channel = "OBJECT_POSE";
  app.add_option("--model", params.model, "CAD model (.cao)")->capture_default_str();
  app.add_option("--config", params.config, "ViSP tracker configuration (.xml)")->capture_default_str();
  app.add_option("--features", params.features, "edge, klt or edge+klt")->check(CLI::IsMember({"edge", "klt", "edge+klt"}))->capture_default_str();
  app.add_option("--max-projection-error", params.max_projection_error_deg, "LOST above this projection error (deg)")->capture_default_str();
  app.add_option("--min-features", params.min_features, "LOST below this many features")->capture_default_str();
  app.add_option("--init-pose", init_pose, "initial pose, ViSP .pos (tx ty tz thetaux thetauy thetauz)");
  std::string keypoints = std::string(VSGRASP_MODELS_DIR) + "/box_keypoints.bin";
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
    camera::SourceSpec spec;
    spec.kind = images.empty() ? camera::SourceSpec::Kind::Video : camera::SourceSpec::Kind::Images;
    spec.location = images.empty() ? video : images;
    camera::FrameSource src(spec);
    std::string why;
    if (!src.open(&why)) {
      log_error(why);
      return 2;
    }
    if (!initial && !auto_init) {
      log_error("offline mode needs --init-pose FILE or --auto-init");
      return 2;
    }
    std::ofstream file;
    if (!csv.empty()) {
      file.open(csv);
      if (!file) {
        log_error(csv, ": cannot write");
        return 2;
      }
    }
    std::ostream& os = csv.empty() ? std::cout : file;
    os << "frame,source,status,reason,projection_error_deg,edge_features,klt_features,tx,ty,tz,tux,tuy,tuz,processing_us\n";
    cv::Mat frame, gray;
    long n = 0, tracked = 0;
    while (!shutdown_requested()) {
      const auto r = src.read(frame, &why);
      if (r == camera::FrameSource::Read::End) break;
      if (r == camera::FrameSource::Read::Error) {
        log_warn(why);
        ++n;
        continue;
      }
      if (frame.channels() == 3) cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
      else gray = frame;
      if (!tracker->has_camera()) {
        try {
          auto c = camera_from_tracker_config(params.config, gray.cols, gray.rows);
          if (!c) {
            log_error("no --camera and no <camera> in ", params.config);
            return 2;
          }
          tracker->set_camera(*c);
        } catch (const std::exception& e) {
          log_error(e.what());
          return 2;
        }
      }
      if (n == 0 && initial) tracker->init_from_pose(gray, *initial);
      const tracked_pose_t m = tracker->process(gray, n * 33333);
      if (m.status == tracked_pose_t::STATUS_TRACKING) ++tracked;
      const std::string name = spec.kind == camera::SourceSpec::Kind::Images ? src.files()[static_cast<std::size_t>(n)] : std::to_string(n);
      csv_row(os, n, name, m);
      ++n;
    }
    log_info(n, " frames, ", tracked, " tracked (", tracker->features_name(), ")");
    return 0;
  }

  std::unique_ptr<LcmNode> node;
  try {
    node = std::make_unique<LcmNode>(common.lcm_url);
  } catch (const LcmError& e) {
    log_error(e.what());
    return 2;
  }
  Clock clock = make_clock(common);
  image_t latest;
  bool have_image = false, need_init = initial.has_value();
  int64_t latest_recv = 0;
  uint64_t skipped = 0, processed = 0, tracked = 0;
  node->subscribe<camera_info_t>(image_channel + "_INFO", [&](const camera_info_t& info, const MessageInfo&) {
    clock.observe(info.utime);
    const camera_info_t& cur = tracker->camera();
    if (tracker->has_camera() && cur.width == info.width && cur.height == info.height &&
        std::equal(std::begin(cur.K), std::end(cur.K), std::begin(info.K)) && cur.distortion == info.distortion)
      return;
    try {
      tracker->set_camera(info);
      log_info("camera ", info.width, "x", info.height, " fx ", info.K[0], " (", info.distortion_model, ")");
    } catch (const std::exception& e) {
      log_warn("ignoring CAMERA_BOTTOM_INFO: ", e.what());
    }
  });
  node->subscribe<image_t>(image_channel, [&](const image_t& img, const MessageInfo& info) {
    clock.observe(img.utime);
    if (have_image) ++skipped;
    latest = img;
    latest_recv = info.recv_utime;
    have_image = true;
  });
  log_info("features ", tracker->features_name(), ", LCM ", node->url());
  while (!shutdown_requested()) {
    if (node->handle(0.1) < 0) continue;
    while (node->handle(0) > 0) {
    }
    if (!have_image) continue;
    have_image = false;
    if (need_init && tracker->has_camera()) {
      try {
        tracker->init_from_pose(to_gray_mat(latest), *initial);
        need_init = false;
      } catch (const std::exception& e) {
        log_warn("initial pose: ", e.what());
      }
    }
    tracked_pose_t m = tracker->process(latest);
    m.utime = clock.is_sim() ? std::max(clock.now(), latest.utime) : wall_utime();
    m.processing_us = wall_utime() - latest_recv;
    node->publish(out_channel, m);
    ++processed;
    if (m.status == tracked_pose_t::STATUS_TRACKING) ++tracked;
  }
  log_info(processed, " frames, ", tracked, " tracked, ", skipped, " skipped as stale");
  return 0;
}
