#pragma once
// Where frames come from: a V4L2 device, a video file, a folder or glob of
// images, a GStreamer pipeline or a network stream, all through OpenCV.
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

namespace vsgrasp::camera {

struct SourceSpec {
  enum class Kind { Device, Video, Images, Pipeline, Stream };
  Kind kind = Kind::Device;
  std::string location;  // /dev/video0, a file, a folder or glob, a pipeline, a URL
  int width = 0, height = 0;  // requested size (devices), 0: the device's
  double fps = 0;             // requested rate (devices)
  bool loop = false;          // files and images: start again at the end
};

// Classifies a source string: "/dev/videoN" or a number -> device; a string
// with " ! " -> GStreamer pipeline; "rtsp://", "http://"... -> stream; a
// folder or a pattern with * or ? -> images; anything else -> video file.
SourceSpec::Kind classify_source(const std::string& location);
const char* kind_name(SourceSpec::Kind k);

class FrameSource {
 public:
  enum class Read { Frame, End, Error };

  explicit FrameSource(SourceSpec spec);
  // Opens (or reopens) the source; false and a message if it cannot.
  bool open(std::string* why);
  bool is_open() const;
  // The next frame (CV_8UC1 or CV_8UC3 BGR).
  Read read(cv::Mat& frame, std::string* why);
  const SourceSpec& spec() const { return spec_; }
  bool is_live() const { return spec_.kind == SourceSpec::Kind::Device || spec_.kind == SourceSpec::Kind::Stream; }
  // Images: the files of the sequence, sorted.
  const std::vector<std::string>& files() const { return files_; }

 private:
  SourceSpec spec_;
  cv::VideoCapture cap_;
  std::vector<std::string> files_;
  std::size_t next_ = 0;
  bool opened_ = false;
};

}  // namespace vsgrasp::camera
