// vsgrasp-viewer: the camera image with the tracked box model, the hand
// frame and its markers, the desired hand frame and the servo's state, each
// overlay drawn only on the image it was computed from. A window where a
// display exists; --headless with --out DIR (PNGs) and/or --video FILE.
#include <filesystem>
#include <memory>
#include <vector>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/files/config.hpp"
#include "vsgrasp/grasp_offset/grasp_offset.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/viewer/cao_model.hpp"
#include "vsgrasp/viewer/frame_pairing.hpp"
#include "vsgrasp/viewer/frame_sinks.hpp"
#include "vsgrasp/viewer/overlay.hpp"
#include "vsgrasp/viewer/viewer_inputs.hpp"

using namespace vsgrasp;
using namespace vsgrasp::viewer;

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-viewer: the camera image with the trackers' poses, the desired hand frame and the servo state");
  CommonOptions common;
  add_common_options(app, common);
  bool headless = false;
  std::string out_dir, video;
  int every = 1;
  double fps = 15, duration = 0;
  long max_frames = 0;
  std::string model = models_dir() + "/box.cao";
  std::string grasp_offset = models_dir() + "/grasp_offset.yaml";
  PairingOptions pairing_options;
  ViewerChannels channels;
  OverlayOptions overlay;
  app.add_flag("--headless", headless, "no window, even if a display exists");
  app.add_option("--out", out_dir, "write annotated frames as DIR/frame_<source_utime>.png");
  app.add_option("--every", every, "write only every Nth frame (--out, --video)")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--video", video, "write annotated frames to an MJPG .avi");
  app.add_option("--fps", fps, "frame rate written in the video")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--max-frames", max_frames, "stop after this many annotated frames (0: no limit)")->check(CLI::NonNegativeNumber);
  app.add_option("--duration", duration, "stop after this many wall seconds (0: until stopped)")->check(CLI::NonNegativeNumber);
  app.add_option("--model", model, "object CAD model (.cao)")->capture_default_str();
  app.add_option("--grasp-offset", grasp_offset, "oMh* for the desired hand frame (used if the file exists)")->capture_default_str();
  app.add_option("--wait", pairing_options.wait_s, "seconds an image waits for its poses")->capture_default_str();
  app.add_option("--startup-wait", pairing_options.startup_s, "seconds after the first message during which sources not seen yet are waited for")
      ->capture_default_str();
  app.add_option("--history", pairing_options.history, "images kept for pairing")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--axis-length", overlay.axis_length, "length of the drawn frame axes (m)")->capture_default_str();
  app.add_option("--image-channel", channels.image)->capture_default_str();
  app.add_option("--object-channel", channels.object)->capture_default_str();
  app.add_option("--hand-channel", channels.hand)->capture_default_str();
  app.add_option("--servo-channel", channels.servo)->capture_default_str();
  if (const int rc = parse_command_line(app, argc, argv, common, "vsgrasp-viewer"); rc >= 0) return rc;

  CaoModel cao;
  try {
    cao = load_cao(model);
    overlay.model = &cao;
  } catch (const CaoError& e) {
    log_error(e.what());
    return 2;
  }
  try {
    std::error_code ec;
    if (!grasp_offset.empty() && std::filesystem::exists(grasp_offset, ec)) {
      overlay.oMh_star = servo::load_grasp_offset(grasp_offset).oMh_star;
      log_info("desired hand frame from ", grasp_offset);
    } else {
      log_info("no ", grasp_offset, ": no desired hand frame drawn");
    }
  } catch (const ConfigError& e) {
    log_warn("grasp offset not used: ", e.what());
  }

  // Sinks; the window's display probe forks, so it comes before LCM's threads.
  std::vector<std::unique_ptr<FrameSink>> sinks;
  WindowSink* window = nullptr;
  try {
    if (!headless) {
      std::string why;
      if (display_available(&why)) {
        auto w = std::make_unique<WindowSink>("vsgrasp-viewer");
        window = w.get();
        sinks.push_back(std::move(w));
      } else {
        log_warn(why, ": running headless");
      }
    }
    if (!out_dir.empty()) sinks.push_back(std::make_unique<PngFolderSink>(out_dir, every));
    if (!video.empty()) sinks.push_back(std::make_unique<VideoSink>(video, fps, every));
  } catch (const std::exception& e) {
    log_error(e.what());
    return 2;
  }
  if (sinks.empty()) log_warn("headless without --out or --video: frames are counted, not written");
  for (const auto& s : sinks) log_info("frames to ", s->describe());

  const std::unique_ptr<LcmNode> node = open_lcm_node(common.lcm_url);
  if (!node) return 2;
  FramePairing pairing(pairing_options);
  IntakeStats intake;
  subscribe_viewer_inputs(*node, pairing, channels, intake);
  log_info("LCM ", node->url(), ", image ", channels.image);

  const int64_t start = wall_utime();
  long drawn = 0, written = 0;
  int rc = 0;
  bool warned_empty = false;
  while (!shutdown_requested()) {
    if (duration > 0 && static_cast<double>(wall_utime() - start) * 1e-6 >= duration) break;
    if (max_frames > 0 && written >= max_frames) break;
    if (window && window->quit_requested()) break;
    node->handle(window ? 0.005 : 0.02);
    while (node->handle(0) > 0) {
    }
    auto frame = pairing.next(wall_utime());
    if (!frame) {
      if (window) window->poll(1);
      continue;
    }
    OverlayReport report;
    const cv::Mat annotated = draw_overlay(*frame, overlay, &report);
    ++drawn;
    if (!report.note.empty() && !warned_empty) {
      log_warn("frame ", frame->utime, ": ", report.note);
      warned_empty = true;
    }
    bool any = false;
    try {
      for (auto& s : sinks) any = s->write(annotated, frame->utime) || any;
    } catch (const SinkError& e) {
      log_error(e.what());
      rc = 1;
      break;
    }
    if (any || sinks.empty()) ++written;
  }
  for (auto& s : sinks) s->close();
  const PairingStats& ps = pairing.stats();
  log_info(intake.images, " images, ", drawn, " frames drawn (", ps.complete_frames, " with all their poses), ", written,
           " written; ", ps.superseded + ps.evicted, " images skipped; poses: ", ps.paired, " paired, ", ps.dropped_old,
           " older than every image, ", ps.dropped_late, " late, ", ps.dropped_no_image, " without their image; ",
           node->total_rejected() + intake.bad(), " bad messages ignored");
  return rc;
}
