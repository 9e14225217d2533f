#pragma once
// Pairs every overlay with the image it was computed from, and only that one.
//
// Images are kept in a short history keyed by utime. A pose (or a
// calibration) is attached to the image whose utime equals its source_utime
// (the calibration's utime). An image is complete when every source that is
// active (delivered within `active_s`, or not seen yet during the first
// `startup_s`) has delivered for it. next() hands out
// the newest image that is complete, or, failing that, the newest one that
// has waited `wait_s` (with whatever it has); older images not handed out
// are superseded and never drawn. Poses that cannot be paired are dropped and
// counted: older than every buffered image, for an image already drawn or
// superseded (late), or for an image that never arrived.
//
// Servo status is not an image measurement: the newest status whose
// source_utime is not after the image is attached (exact tells whether it
// was computed from this very image).
#include <cstdint>
#include <deque>
#include <map>
#include <opencv2/core.hpp>
#include <optional>

#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::viewer {

enum class Source { CameraInfo = 0, Object = 1, Hand = 2 };
constexpr int kSources = 3;
const char* source_name(Source s);

struct PairingOptions {
  std::size_t history = 30;  // images kept (2 s at 15 fps)
  double wait_s = 0.5;       // how long an image waits for its poses (wall time)
  double active_s = 2.0;     // a source silent this long is not waited for
  // At start-up nothing says which sources exist: for this long after the
  // first message, a source not seen yet is waited for as if active.
  double startup_s = 1.0;
};

struct PairedFrame {
  int64_t utime = 0;
  cv::Mat image;                          // BGR or grey, as received
  std::optional<camera_info_t> camera;    // same utime, else the newest before the image
  bool camera_exact = false;
  std::optional<tracked_pose_t> object;   // OBJECT_POSE with source_utime == utime
  std::optional<tracked_pose_t> hand;     // HAND_POSE with source_utime == utime
  std::optional<servo_status_t> servo;    // newest with source_utime <= utime
  bool servo_exact = false;
  bool complete = false;                  // every active source delivered
};

struct PairingStats {
  uint64_t images = 0;
  uint64_t frames = 0;          // handed out by next()
  uint64_t complete_frames = 0;
  uint64_t superseded = 0;      // images never handed out: a newer one was ready first
  uint64_t evicted = 0;         // images pushed out of the history before they were ready
  uint64_t paired = 0;          // poses attached to their image
  uint64_t dropped_old = 0;     // poses older than every buffered image
  uint64_t dropped_late = 0;    // poses for an image already drawn or superseded
  uint64_t dropped_no_image = 0;  // poses for an image that never arrived
  uint64_t duplicates = 0;      // a second message of a source for the same image
};

class FramePairing {
 public:
  explicit FramePairing(PairingOptions options = {}) : opt_(options) {}

  // now_us: the wall clock (for waits and source activity).
  void add_image(int64_t utime, cv::Mat image, int64_t now_us);
  void add_camera_info(const camera_info_t& info, int64_t now_us);
  // Returns true if the pose was attached to a buffered image or kept for
  // one that is expected (source_utime newer than every buffered image).
  bool add_pose(Source source, const tracked_pose_t& pose, int64_t now_us);
  void add_servo_status(const servo_status_t& status, int64_t now_us);

  // The frame to draw now, if any (see above).
  std::optional<PairedFrame> next(int64_t now_us);

  const PairingStats& stats() const { return stats_; }
  std::size_t buffered() const { return images_.size(); }
  bool source_active(Source s, int64_t now_us) const;

 private:
  struct Entry {
    cv::Mat image;
    int64_t arrived_us = 0;
    bool done = false;  // handed out or superseded
    std::optional<camera_info_t> camera;
    std::optional<tracked_pose_t> pose[kSources];
    bool has[kSources] = {false, false, false};
  };
  bool complete(const Entry& e, int64_t now_us) const;
  void attach(Entry& e, Source s, const tracked_pose_t* pose, const camera_info_t* info);
  PairedFrame make_frame(int64_t utime, Entry& e, int64_t now_us) const;

  PairingOptions opt_;
  std::map<int64_t, Entry> images_;
  // Messages for images not received yet (source_utime newer than all buffered).
  std::map<int64_t, tracked_pose_t> pending_[kSources];
  std::map<int64_t, camera_info_t> pending_info_;
  std::map<int64_t, camera_info_t> infos_;   // recent calibrations by utime
  std::map<int64_t, servo_status_t> servo_;  // recent servo status by source_utime
  int64_t last_seen_[kSources] = {0, 0, 0};
  int64_t start_us_ = 0;
  bool started_ = false;
  void note_start(int64_t now_us) {
    if (!started_) start_us_ = now_us;
    started_ = true;
  }
  bool seen_[kSources] = {false, false, false};
  PairingStats stats_;
};

}  // namespace vsgrasp::viewer
