#include "vsgrasp/camera/offline_frames.hpp"

#include <iostream>
#include <opencv2/imgproc.hpp>

#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/camera/frame_source.hpp"

namespace vsgrasp::camera {

bool for_each_offline_frame(const std::string& images, const std::string& video,
                            const std::function<void(const OfflineFrame&)>& fn, std::string* why) {
  SourceSpec spec;
  spec.kind = images.empty() ? SourceSpec::Kind::Video : SourceSpec::Kind::Images;
  spec.location = images.empty() ? video : images;
  FrameSource src(spec);
  if (!src.open(why)) return false;
  cv::Mat frame;
  for (long n = 0; !shutdown_requested(); ++n) {
    OfflineFrame f;
    f.index = n;
    const auto r = src.read(frame, &f.error);
    if (r == FrameSource::Read::End) break;
    f.name = spec.kind == SourceSpec::Kind::Images ? src.files()[static_cast<std::size_t>(n)] : std::to_string(n);
    if (r == FrameSource::Read::Frame) {
      if (frame.channels() == 3) cv::cvtColor(frame, f.gray, cv::COLOR_BGR2GRAY);
      else f.gray = frame;
    }
    fn(f);
  }
  return true;
}

std::unique_ptr<std::ostream, void (*)(std::ostream*)> open_csv(const std::string& path, std::string* why) {
  if (path.empty()) return {&std::cout, [](std::ostream*) {}};
  auto* f = new std::ofstream(path);
  if (!*f) {
    delete f;
    if (why) *why = path + ": cannot write";
    return {nullptr, [](std::ostream*) {}};
  }
  return {f, [](std::ostream* s) { delete s; }};
}

}  // namespace vsgrasp::camera
