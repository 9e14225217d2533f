#pragma once
// A listener on a job's bus that feeds LoopLatency (loop_latency.hpp) with
// the LCM receive wall time of every CAMERA_BOTTOM image (and the capture
// stamp in its metadata), HAND_POSE, OBJECT_POSE and the first ARM_COMMAND /
// BASE_COMMAND / HEAD_COMMAND of each image. It runs on a thread of its own
// with its own LCM node, so that the trial runner's loop does not delay it.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "vsgrasp/image_t.hpp"
#include "vsgrasp/trials/loop_latency.hpp"

namespace vsgrasp::trials {

// The capture wall utime an image carries under kCaptureWallKey (0 when none).
int64_t capture_wall_utime(const image_t& img);
// The wall utime of the simulator's hand-over to LCM, under kPublishWallKey (0 when none).
int64_t publish_wall_utime(const image_t& img);

class LoopLatencyProbe {
 public:
  // Throws LcmError when the URL cannot be opened.
  explicit LoopLatencyProbe(const std::string& url);
  ~LoopLatencyProbe();
  LoopLatencyProbe(const LoopLatencyProbe&) = delete;
  LoopLatencyProbe& operator=(const LoopLatencyProbe&) = delete;

  // Stops listening (idempotent).
  void stop();
  // What was recorded so far.
  LoopLatency snapshot() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsgrasp::trials
