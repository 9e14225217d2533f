#pragma once
// Offline mode of the trackers: the grey frames of an image folder (or glob)
// or a video file, one call per frame, and the CSV output they write.
#include <fstream>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <ostream>
#include <string>

namespace vsgrasp::camera {

struct OfflineFrame {
  long index = 0;
  std::string name;   // file name, or the frame number of a video
  cv::Mat gray;       // empty if the frame could not be read
  std::string error;  // why, then
};

// Opens images (a folder or glob) or video (one of the two); false and the
// reason if it cannot. Then calls fn for every frame until the end (or shutdown).
bool for_each_offline_frame(const std::string& images, const std::string& video,
                            const std::function<void(const OfflineFrame&)>& fn, std::string* why);

// The CSV stream: the file, or standard output for "". Null and a reason if the file cannot be written.
std::unique_ptr<std::ostream, void (*)(std::ostream*)> open_csv(const std::string& path, std::string* why);

}  // namespace vsgrasp::camera
