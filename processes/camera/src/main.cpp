// vsgrasp-camera: the real-hardware image source. Publishes CAMERA_BOTTOM
// (image_t, stamped at capture) and CAMERA_BOTTOM_INFO (from a calibration
// file) from a V4L2 device, a video file, an image folder or glob, a
// GStreamer pipeline or a network stream; CAMERA_BOTTOM_STATUS says how the
// source is doing. A device that goes away is retried, never a crash loop.
#include <chrono>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/camera/frame_source.hpp"
#include "vsgrasp/camera_status_t.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/vision/calibration_file.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::camera;

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-camera: publish a camera, video, image sequence or stream on LCM");
  CommonOptions common;
  add_common_options(app, common);
  std::string source, device, video, images, pipeline, calib, format = "bgr", channel = "CAMERA_BOTTOM";
  double fps = 0, retry = 1.0;
  int width = 0, height = 0, quality = 90;
  long max_frames = 0;
  bool loop = false;
  auto* g = app.add_option_group("source", "exactly one of");
  g->add_option("--device", device, "V4L2 device, e.g. /dev/video0");
  g->add_option("--video", video, "video file");
  g->add_option("--images", images, "folder of images or a glob, e.g. 'seq/img*.png'");
  g->add_option("--pipeline", pipeline, "GStreamer pipeline ending in appsink");
  g->add_option("--source", source, "any of the above, or a stream URL (rtsp://, http://)");
  g->require_option(1);
  app.add_option("--camera", calib, "calibration: OpenCV YAML/XML or ViSP camera XML (publishes CAMERA_BOTTOM_INFO)");
  app.add_option("--fps", fps, "publication rate (files: pacing; devices: requested rate); 0: as fast as read");
  app.add_option("--width", width, "requested width (devices)");
  app.add_option("--height", height, "requested height (devices)");
  app.add_flag("--loop", loop, "start files and image sequences again at their end");
  app.add_option("--format", format, "gray, rgb, bgr or mjpeg")->capture_default_str();
  app.add_option("--jpeg-quality", quality, "MJPEG quality")->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--channel", channel, "image channel (INFO and STATUS get _INFO, _STATUS)")->capture_default_str();
  app.add_option("--retry", retry, "seconds between attempts to reopen a lost device")->capture_default_str();
  app.add_option("--max-frames", max_frames, "stop after this many frames (0: no limit)");
  if (const int rc = parse_command_line(app, argc, argv, common, "vsgrasp-camera"); rc >= 0) return rc;

  SourceSpec spec;
  spec.location = !device.empty() ? device : !video.empty() ? video : !images.empty() ? images : !pipeline.empty() ? pipeline : source;
  spec.kind = !device.empty() ? SourceSpec::Kind::Device
              : !video.empty() ? SourceSpec::Kind::Video
              : !images.empty() ? SourceSpec::Kind::Images
              : !pipeline.empty() ? SourceSpec::Kind::Pipeline
                                  : classify_source(source);
  spec.width = width;
  spec.height = height;
  spec.fps = fps;
  spec.loop = loop;

  int32_t pixelformat = 0;
  camera_info_t info;
  bool have_info = false;
  try {
    pixelformat = pixelformat_from_name(format);
    if (!calib.empty()) {
      info = load_calibration(calib);
      have_info = true;
    }
  } catch (const std::exception& e) {
    log_error(e.what());
    return 2;
  }
  if (!have_info) log_warn("no --camera calibration: CAMERA_BOTTOM_INFO is not published, trackers will not run");

  const std::unique_ptr<LcmNode> node = open_lcm_node(common.lcm_url);
  if (!node) return 2;

  camera_status_t status;
  status.source = std::string(kind_name(spec.kind)) + " " + spec.location;
  status.frames = status.decode_errors = status.reconnects = 0;
  status.fps = 0;
  auto publish_status = [&](int8_t state, const std::string& msg) {
    const bool changed = state != status.state || msg != status.message;
    status.state = state;
    status.message = msg;
    status.utime = wall_utime();
    node->publish(channel + "_STATUS", status);
    if (changed) (state == camera_status_t::STATE_STREAMING ? log_info(msg) : log_warn(msg));
  };
  status.state = -1;

  FrameSource src(spec);
  std::string why;
  publish_status(camera_status_t::STATE_STARTING, "opening " + status.source);
  while (!src.open(&why)) {
    if (spec.kind != SourceSpec::Kind::Device && spec.kind != SourceSpec::Kind::Stream) {
      publish_status(camera_status_t::STATE_ERROR, why);
      return 2;  // a file that cannot be opened will not get better
    }
    publish_status(camera_status_t::STATE_RECONNECTING, why + "; retrying in " + std::to_string(retry) + " s");
    for (int i = 0; i < static_cast<int>(retry * 20) && !shutdown_requested(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (shutdown_requested()) return 0;
  }
  publish_status(camera_status_t::STATE_STREAMING, "streaming " + status.source);

  using clk = std::chrono::steady_clock;
  const auto period = fps > 0 ? std::chrono::duration<double>(1.0 / fps) : std::chrono::duration<double>(0);
  auto next = clk::now();
  auto last_status = clk::now(), rate_t0 = clk::now();
  long rate_n = 0;
  bool size_warned = false;
  cv::Mat frame;
  while (!shutdown_requested()) {
    if (period.count() > 0 && !src.is_live()) {  // pace files; live sources pace themselves
      std::this_thread::sleep_until(next);
      next += std::chrono::duration_cast<clk::duration>(period);
    }
    const auto r = src.read(frame, &why);
    const int64_t stamp = wall_utime();  // at capture
    if (r == FrameSource::Read::End) {
      publish_status(camera_status_t::STATE_ENDED, "end of " + status.source + " after " + std::to_string(status.frames) + " frames");
      break;
    }
    if (r == FrameSource::Read::Error) {
      ++status.decode_errors;
      if (!src.is_open()) {  // the device is gone: reopen, with a pause between attempts
        ++status.reconnects;
        publish_status(camera_status_t::STATE_RECONNECTING, why + "; reopening");
        while (!shutdown_requested() && !src.open(&why)) {
          publish_status(camera_status_t::STATE_RECONNECTING, why + "; retrying in " + std::to_string(retry) + " s");
          for (int i = 0; i < static_cast<int>(retry * 20) && !shutdown_requested(); ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        if (src.is_open()) publish_status(camera_status_t::STATE_STREAMING, "streaming again " + status.source);
      } else {
        publish_status(camera_status_t::STATE_STREAMING, why + " (frame skipped)");
      }
      continue;
    }
    if (have_info && (frame.cols != info.width || frame.rows != info.height) && !size_warned) {
      log_warn("frames are ", frame.cols, "x", frame.rows, " but the calibration is for ", info.width, "x", info.height,
               ": trackers will refuse them");
      size_warned = true;
    }
    try {
      const image_t img = from_mat(frame, pixelformat, stamp, quality);
      node->publish(channel, img);
      if (have_info) {
        info.utime = stamp;
        node->publish(channel + "_INFO", info);
      }
    } catch (const ImageError& e) {
      ++status.decode_errors;
      publish_status(camera_status_t::STATE_STREAMING, std::string("conversion failed: ") + e.what());
      continue;
    }
    ++status.frames;
    ++rate_n;
    if (clk::now() - last_status > std::chrono::seconds(1)) {
      status.fps = rate_n / std::chrono::duration<double>(clk::now() - rate_t0).count();
      rate_t0 = clk::now();
      rate_n = 0;
      last_status = clk::now();
      publish_status(camera_status_t::STATE_STREAMING, status.message);
    }
    if (max_frames > 0 && status.frames >= max_frames) break;
  }
  log_info("published ", status.frames, " frames, ", status.decode_errors, " errors, ", status.reconnects, " reconnects");
  return 0;
}
