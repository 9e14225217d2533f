#include "vsgrasp/viewer/frame_sinks.hpp"

#include <sys/wait.h>
#include <csignal>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

namespace vsgrasp::viewer {

PngFolderSink::PngFolderSink(const std::string& dir, int every) : dir_(dir), every_(std::max(every, 1)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_)) throw SinkError("cannot create the output folder " + dir_ + ": " + ec.message());
}

std::string PngFolderSink::file_name(int64_t utime) { return "frame_" + std::to_string(utime) + ".png"; }

bool PngFolderSink::write(const cv::Mat& bgr, int64_t utime) {
  if (seen_++ % static_cast<uint64_t>(every_) != 0) return false;
  const std::string path = (std::filesystem::path(dir_) / file_name(utime)).string();
  if (!cv::imwrite(path, bgr)) throw SinkError("cannot write " + path);
  ++written_;
  return true;
}

std::string PngFolderSink::describe() const {
  return "PNGs in " + dir_ + (every_ > 1 ? " (every " + std::to_string(every_) + "th frame)" : "");
}

VideoSink::VideoSink(const std::string& path, double fps, int every) : path_(path), fps_(fps > 0 ? fps : 15), every_(std::max(every, 1)) {
  const auto parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
}

bool VideoSink::write(const cv::Mat& bgr, int64_t) {
  if (closed_) return false;
  if (seen_++ % static_cast<uint64_t>(every_) != 0) return false;
  if (!writer_.isOpened()) {
    size_ = bgr.size();
    if (!writer_.open(path_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps_, size_, true))
      throw SinkError("cannot open the video " + path_ + " for writing (MJPG .avi)");
  }
  if (bgr.size() == size_) {
    writer_.write(bgr);
  } else {
    cv::Mat r;
    cv::resize(bgr, r, size_);
    writer_.write(r);
  }
  ++written_;
  return true;
}

void VideoSink::close() {
  if (closed_) return;
  closed_ = true;
  if (writer_.isOpened()) writer_.release();
}

std::string VideoSink::describe() const { return "video " + path_ + " (MJPG)"; }

WindowSink::WindowSink(const std::string& title) : title_(title) {
  cv::namedWindow(title_, cv::WINDOW_AUTOSIZE);
  open_ = true;
}

bool WindowSink::write(const cv::Mat& bgr, int64_t) {
  if (!open_) return false;
  cv::imshow(title_, bgr);
  poll(1);
  return true;
}

void WindowSink::poll(int ms) {
  if (!open_) return;
  const int key = cv::waitKey(ms);
  if (key == 'q' || key == 'Q' || key == 27) quit_ = true;
  // The window was closed by its close button.
  try {
    if (cv::getWindowProperty(title_, cv::WND_PROP_VISIBLE) < 1) quit_ = true;
  } catch (const cv::Exception&) {
  }
}

void WindowSink::close() {
  if (!open_) return;
  open_ = false;
  try {
    cv::destroyWindow(title_);
    cv::waitKey(1);
  } catch (const cv::Exception&) {
  }
}

bool display_available(std::string* why) {
  const char* d = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if ((!d || !*d) && (!w || !*w)) {
    if (why) *why = "no $DISPLAY";
    return false;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    if (why) *why = "cannot fork to probe the display";
    return false;
  }
  if (pid == 0) {
    // Child: quiet, try a window, report by exit code.
    try {
      cv::namedWindow("vsgrasp-viewer-probe", cv::WINDOW_AUTOSIZE);
      cv::destroyAllWindows();
      _exit(0);
    } catch (...) {
      _exit(3);
    }
  }
  int status = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (true) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 || std::chrono::steady_clock::now() > end) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      if (why) *why = "opening a window timed out";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return true;
  if (why) *why = "a window cannot be opened on display '" + std::string(d && *d ? d : w) + "'";
  return false;
}

}  // namespace vsgrasp::viewer
