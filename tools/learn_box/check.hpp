#pragma once
// Learned keypoints on views they were not learned from: the box at a random
// yaw under random light, seen from random poses over the working range (0.3
// to 1.5 m, 20 to 60 deg elevation) through the simulated sensor noise. How
// often the initialiser finds the box, how often it is wrong (more than 1 cm
// or 5 deg off, the auto-init test's bounds), and how close it is otherwise.
#include <nlohmann/json.hpp>
#include <visp3/core/vpCameraParameters.h>

#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/sim_app/simulator.hpp"

namespace vsgrasp::learn_box {

struct KeypointCheck {
  int views = 0, found = 0, wrong = 0;
  double mean_mm = 0, max_mm = 0, mean_deg = 0, max_deg = 0;  // of the right ones
  double mean_detect_ms = 0;
};

KeypointCheck check_keypoints(sim::Simulator& sim, const vpCameraParameters& cam, object::KeypointInitialiser& kp, int views,
                              unsigned seed);

nlohmann::json to_json(const KeypointCheck& c);

}  // namespace vsgrasp::learn_box
