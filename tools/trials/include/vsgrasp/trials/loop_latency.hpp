#pragma once
// The loop's latency in wall time, per image: from the image's capture to the
// first command computed from it, split by stage. Plain bookkeeping, no LCM:
// loop_latency_probe.hpp feeds it the bus's arrival times.
//
// Every time is a wall-clock utime (us) on one machine: the capture instant
// the simulator stamps into the image's metadata (kCaptureWallKey), and the
// instants a listener on the bus received the image, each tracker's pose and
// the servo's first command whose source_utime is that image.
//
// Stages of one image:
//   camera          capture -> image on the bus (render, conversion, publication, transport)
//     split, where the image also carries the simulator's publish stamp (kPublishWallKey):
//     camera_render    capture -> the simulator's hand-over to LCM (render, lens, sensor, image latency)
//     camera_transport the hand-over -> image on the bus (encoding, sending, reception)
//   hand_tracker    image on the bus -> HAND_POSE of it on the bus
//   object_tracker  image on the bus -> OBJECT_POSE of it on the bus
//   servo           the later of the two poses -> the first command of that image
//   total           capture -> the first command (without a capture stamp: from the image on the bus)
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace vsgrasp::trials {

// The metadata key of image_t that carries the capture's wall utime (decimal text).
constexpr const char* kCaptureWallKey = "capture_wall_utime";
// The key of the wall utime at which the simulator handed the image to LCM.
constexpr const char* kPublishWallKey = "publish_wall_utime";
// The camera stage's two parts (reported beside kLatencyStages, where stamped).
constexpr std::array<const char*, 2> kCameraSplit = {"camera_render", "camera_transport"};

constexpr std::array<const char*, 5> kLatencyStages = {"camera", "hand_tracker", "object_tracker", "servo", "total"};

struct StageLatency {
  int n = 0;
  double median_ms = 0, p99_ms = 0, mean_ms = 0, max_ms = 0;
};

class LoopLatency {
 public:
  // capture_wall <= 0: the image carried no capture stamp; publish_wall <= 0: no publish stamp.
  void on_image(int64_t source_utime, int64_t capture_wall, int64_t arrival_wall, int64_t publish_wall = 0);
  // tracker: "hand" or "object"; processing_us: what the tracker itself reports.
  void on_pose(const std::string& tracker, int64_t source_utime, int64_t arrival_wall, int64_t processing_us);
  // A command (ARM_COMMAND, BASE_COMMAND, HEAD_COMMAND); only the first of each image counts.
  void on_command(int64_t source_utime, int64_t arrival_wall);

  // Samples (ms) per stage, of the images whose command arrived.
  const std::vector<double>& samples(const std::string& stage) const;
  StageLatency stage(const std::string& stage) const;
  // Images seen, and the ones a command came from.
  int images() const { return images_; }
  int commanded() const { return commanded_; }
  // Median of the trackers' own processing_us (ms), for comparison with their stage.
  double tracker_processing_ms(const std::string& tracker) const;
  // Another recorder's samples (jobs run one recorder each).
  void merge(const LoopLatency& other);

 private:
  struct Frame {
    int64_t capture = 0, publish = 0, image = 0, hand = 0, object = 0;
    bool done = false;
  };
  void forget_old(int64_t source_utime);
  std::map<int64_t, Frame> frames_;
  std::map<std::string, std::vector<double>> samples_;
  std::map<std::string, std::vector<double>> processing_;
  int images_ = 0, commanded_ = 0;
};

}  // namespace vsgrasp::trials
