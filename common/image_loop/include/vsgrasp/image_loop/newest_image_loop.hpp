#pragma once
// The online loop of an image-processing process: follow IMAGE and
// IMAGE_INFO, and process only the newest image whenever the queue is
// drained (older frames are counted as skipped, never processed late).
#include <cstdint>
#include <functional>
#include <string>

#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"

namespace vsgrasp {

struct NewestImageStats {
  uint64_t processed = 0;
  uint64_t skipped = 0;  // frames replaced by a newer one before they were processed
  uint64_t refused_time = 0;  // images and calibrations whose utime the clock refused
};

// on_camera is called for the first calibration and whenever it changes; it
// may throw to refuse one (logged, counted as rejected). process gets the
// newest image and the wall time it was received. Runs until shutdown.
// The clock checks the utime of every image and calibration first: one it
// refuses (far future, invalid) is counted and dropped before anything sees it.
NewestImageStats run_newest_image_loop(LcmNode& node, const std::string& image_channel, Clock& clock,
                                       const std::function<void(const camera_info_t&)>& on_camera,
                                       const std::function<void(const image_t&, int64_t recv_utime)>& process);

// True if the two calibrations are the same (size, K, distortion).
bool same_calibration(const camera_info_t& a, const camera_info_t& b);

}  // namespace vsgrasp
