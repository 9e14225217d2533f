#pragma once
// One simulated scenario: where the box and the robot start, how inaccurate
// the robot is, and how the camera sees. Defaults are the nominal lab; a
// randomised scenario draws what is unset from fixed ranges with a seed, so
// the same seed gives the same world.
#include <cstdint>
#include <map>
#include <string>

#include "vsgrasp/sim_scenario_t.hpp"

namespace vsgrasp::sim {

struct Scenario {
  // World frame: floor z = 0, robot facing +x, table ahead.
  double table_height = 0.70;       // top surface (m)
  double table_near_x = 0.45;       // near edge
  double table_depth = 0.60, table_width = 1.00;
  double box_x = 0.53, box_y = -0.08, box_yaw = 0.0;
  double box_size[3] = {0.043, 0.043, 0.141};
  double box_mass = 0.030;          // kg
  double box_friction = 1.0;
  double robot_x = 0.0, robot_y = 0.0, robot_yaw = 0.0;
  std::map<std::string, double> start_joints;  // overrides of the rest pose
  double calibration_sigma = 0.0349066;  // rad (2 deg)
  double encoder_noise = 0.0005;         // rad
  double velocity_lag = 0.03;            // s
  double light_intensity = 1.0;
  double light_direction[3] = {-0.3, 0.2, 1.0};
  double exposure_gain = 1.0;
  double image_noise_sigma = 1.0;        // grey levels
  double blur_sigma = 0.0;               // px
  std::string hand_plate = "roundel";

  // The rest pose of the robot (arm tucked, hand open, head looking ahead-down).
  static std::map<std::string, double> rest_pose();
};

// Builds the scenario of a SIM_CONTROL reset: set fields are taken, NaN
// (or empty) ones stay at the defaults, or are drawn from the ranges with
// `seed` when msg.randomise is set. Throws std::invalid_argument on values
// that cannot be simulated (negative mass, box larger than the table...).
Scenario scenario_from_message(const sim_scenario_t& msg, int64_t seed);
// A message that asks for exactly this scenario (randomise off).
sim_scenario_t scenario_to_message(const Scenario& s);
// A message with every field unset (NaN) and randomise on or off.
sim_scenario_t unset_scenario_message(bool randomise);

}  // namespace vsgrasp::sim
