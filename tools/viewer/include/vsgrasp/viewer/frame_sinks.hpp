#pragma once
// Where annotated frames go: a window (OpenCV highgui), a folder of PNGs
// (frame_<utime>.png, every Nth), or an MJPG .avi (cv::VideoWriter).
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <string>

namespace vsgrasp::viewer {

class SinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Returns true if the frame was written (a sink may skip frames).
  virtual bool write(const cv::Mat& bgr, int64_t utime) = 0;
  // Flushes and closes (idempotent; the destructor closes too).
  virtual void close() {}
  virtual std::string describe() const = 0;
};

// Writes DIR/frame_<utime>.png for the 1st, (N+1)th, ... frame it is given.
class PngFolderSink : public FrameSink {
 public:
  PngFolderSink(const std::string& dir, int every = 1);  // creates the folder; throws SinkError
  bool write(const cv::Mat& bgr, int64_t utime) override;
  std::string describe() const override;
  uint64_t written() const { return written_; }
  static std::string file_name(int64_t utime);

 private:
  std::string dir_;
  int every_;
  uint64_t seen_ = 0, written_ = 0;
};

// An MJPG .avi at `fps`, opened at the first frame with its size; frames of
// another size are resized to it.
class VideoSink : public FrameSink {
 public:
  VideoSink(const std::string& path, double fps = 15, int every = 1);
  ~VideoSink() override { close(); }
  bool write(const cv::Mat& bgr, int64_t utime) override;
  void close() override;
  std::string describe() const override;
  uint64_t written() const { return written_; }

 private:
  std::string path_;
  double fps_;
  int every_;
  cv::VideoWriter writer_;
  cv::Size size_;
  uint64_t seen_ = 0, written_ = 0;
  bool closed_ = false;
};

// A highgui window; write() also pumps its events. quit_requested() after q or Esc.
class WindowSink : public FrameSink {
 public:
  explicit WindowSink(const std::string& title);
  ~WindowSink() override { close(); }
  bool write(const cv::Mat& bgr, int64_t utime) override;
  void close() override;
  std::string describe() const override { return "window '" + title_ + "'"; }
  // Pumps window events without a new frame (call when idle).
  void poll(int ms = 1);
  bool quit_requested() const { return quit_; }

 private:
  std::string title_;
  bool open_ = false, quit_ = false;
};

// True if a highgui window can be opened here: $DISPLAY (or $WAYLAND_DISPLAY)
// is set, and a child process could open and close a window (OpenCV's GTK
// back end exits the process when the display cannot be opened). Sets *why
// otherwise. Call before any thread is started.
bool display_available(std::string* why);

}  // namespace vsgrasp::viewer
