#include "vsgrasp/camera/frame_source.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace vsgrasp::camera {

namespace fs = std::filesystem;

SourceSpec::Kind classify_source(const std::string& s) {
  if (s.rfind("/dev/video", 0) == 0 || (!s.empty() && std::all_of(s.begin(), s.end(), ::isdigit)))
    return SourceSpec::Kind::Device;
  if (s.find(" ! ") != std::string::npos) return SourceSpec::Kind::Pipeline;
  for (const char* p : {"rtsp://", "http://", "https://", "udp://", "tcp://", "rtmp://"})
    if (s.rfind(p, 0) == 0) return SourceSpec::Kind::Stream;
  std::error_code ec;
  if (fs::is_directory(s, ec) || s.find_first_of("*?") != std::string::npos) return SourceSpec::Kind::Images;
  return SourceSpec::Kind::Video;
}

const char* kind_name(SourceSpec::Kind k) {
  switch (k) {
    case SourceSpec::Kind::Device: return "device";
    case SourceSpec::Kind::Video: return "video file";
    case SourceSpec::Kind::Images: return "images";
    case SourceSpec::Kind::Pipeline: return "GStreamer pipeline";
    case SourceSpec::Kind::Stream: return "network stream";
  }
  return "?";
}

namespace {
bool is_image_file(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  for (const char* x : {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif", ".tiff"})
    if (e == x) return true;
  return false;
}
// Glob match of one file name with * and ?.
bool match(const char* pat, const char* s) {
  if (!*pat) return !*s;
  if (*pat == '*') return match(pat + 1, s) || (*s && match(pat, s + 1));
  if (*s && (*pat == '?' || *pat == *s)) return match(pat + 1, s + 1);
  return false;
}
}  // namespace

FrameSource::FrameSource(SourceSpec spec) : spec_(std::move(spec)) {}

bool FrameSource::is_open() const { return opened_; }

bool FrameSource::open(std::string* why) {
  opened_ = false;
  if (spec_.kind == SourceSpec::Kind::Images) {
    files_.clear();
    fs::path dir = spec_.location, pattern = "*";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      pattern = dir.filename();
      dir = dir.parent_path().empty() ? "." : dir.parent_path();
    }
    if (!fs::is_directory(dir, ec)) {
      if (why) *why = "no such folder: " + dir.string();
      return false;
    }
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file() && is_image_file(e.path()) && match(pattern.c_str(), e.path().filename().c_str()))
        files_.push_back(e.path().string());
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) {
      if (why) *why = "no images match " + spec_.location;
      return false;
    }
    next_ = 0;
    opened_ = true;
    return true;
  }
  if (cap_.isOpened()) cap_.release();
  bool ok = false;
  try {
    switch (spec_.kind) {
      case SourceSpec::Kind::Device: {
        const std::string& s = spec_.location;
        const int index = std::isdigit(static_cast<unsigned char>(s.back())) && s.rfind("/dev/video", 0) == 0
                              ? std::stoi(s.substr(10))
                              : (std::all_of(s.begin(), s.end(), ::isdigit) ? std::stoi(s) : -1);
        ok = index >= 0 ? cap_.open(index, cv::CAP_V4L2) : cap_.open(s, cv::CAP_V4L2);
        if (ok) {
          if (spec_.width > 0) cap_.set(cv::CAP_PROP_FRAME_WIDTH, spec_.width);
          if (spec_.height > 0) cap_.set(cv::CAP_PROP_FRAME_HEIGHT, spec_.height);
          if (spec_.fps > 0) cap_.set(cv::CAP_PROP_FPS, spec_.fps);
        }
        break;
      }
      case SourceSpec::Kind::Pipeline: ok = cap_.open(spec_.location, cv::CAP_GSTREAMER); break;
      default: ok = cap_.open(spec_.location, cv::CAP_ANY); break;
    }
  } catch (const cv::Exception& e) {
    if (why) *why = std::string("OpenCV: ") + e.what();
    return false;
  }
  if (!ok || !cap_.isOpened()) {
    if (why) *why = std::string("cannot open ") + kind_name(spec_.kind) + " '" + spec_.location + "'";
    return false;
  }
  opened_ = true;
  return true;
}

FrameSource::Read FrameSource::read(cv::Mat& frame, std::string* why) {
  if (!opened_) {
    if (why) *why = "source not open";
    return Read::Error;
  }
  if (spec_.kind == SourceSpec::Kind::Images) {
    if (next_ >= files_.size()) {
      if (!spec_.loop) return Read::End;
      next_ = 0;
    }
    const std::string& f = files_[next_++];
    frame = cv::imread(f, cv::IMREAD_UNCHANGED);
    if (frame.empty()) {
      if (why) *why = "cannot decode " + f;
      return Read::Error;
    }
  } else {
    bool ok = false;
    try {
      ok = cap_.read(frame);
    } catch (const cv::Exception& e) {
      if (why) *why = std::string("OpenCV: ") + e.what();
      return Read::Error;
    }
    if (!ok || frame.empty()) {
      if (spec_.kind == SourceSpec::Kind::Video) {
        if (spec_.loop && cap_.set(cv::CAP_PROP_POS_FRAMES, 0) && cap_.read(frame) && !frame.empty()) return Read::Frame;
        return Read::End;
      }
      opened_ = false;  // a live source that stops giving frames is gone
      if (why) *why = std::string(kind_name(spec_.kind)) + " stopped delivering frames";
      return Read::Error;
    }
  }
  if (frame.depth() != CV_8U) frame.convertTo(frame, CV_8U, frame.depth() == CV_16U ? 1.0 / 256 : 1.0);
  if (frame.channels() == 4) cv::cvtColor(frame, frame, cv::COLOR_BGRA2BGR);
  if (frame.channels() != 1 && frame.channels() != 3) {
    if (why) *why = "unsupported number of channels " + std::to_string(frame.channels());
    return Read::Error;
  }
  return Read::Frame;
}

}  // namespace vsgrasp::camera
