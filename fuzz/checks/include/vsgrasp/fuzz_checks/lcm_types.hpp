#pragma once
// The LCM types the lcm_decode surface covers, in a fixed order: byte 0 of a
// fuzz input picks one (modulo their number), the rest is the buffer.
#include "bot_procman/command2_t.hpp"
#include "bot_procman/deputy_cmd2_t.hpp"
#include "bot_procman/discovery_t.hpp"
#include "bot_procman/info2_t.hpp"
#include "bot_procman/orders2_t.hpp"
#include "bot_procman/printf_t.hpp"
#include "bot_procman/sheriff_cmd2_t.hpp"
#include "vsgrasp/base_command_t.hpp"
#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/camera_status_t.hpp"
#include "vsgrasp/contact_t.hpp"
#include "vsgrasp/hand_command_t.hpp"
#include "vsgrasp/image_metadata_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/joint_command_t.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/marker_detection_t.hpp"
#include "vsgrasp/pose_t.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_scenario_t.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/sim_truth_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/trial_result_t.hpp"

// X(index, C++ type, file name of its seed) for every type; new types go at the end.
#define VSGRASP_FUZZ_LCM_TYPES(X)                      \
  X(0, vsgrasp::image_t, image_t)                      \
  X(1, vsgrasp::camera_info_t, camera_info_t)          \
  X(2, vsgrasp::camera_status_t, camera_status_t)      \
  X(3, vsgrasp::tracked_pose_t, tracked_pose_t)        \
  X(4, vsgrasp::joint_state_t, joint_state_t)          \
  X(5, vsgrasp::joint_command_t, joint_command_t)      \
  X(6, vsgrasp::base_command_t, base_command_t)        \
  X(7, vsgrasp::hand_command_t, hand_command_t)        \
  X(8, vsgrasp::servo_status_t, servo_status_t)        \
  X(9, vsgrasp::servo_control_t, servo_control_t)      \
  X(10, vsgrasp::sim_control_t, sim_control_t)         \
  X(11, vsgrasp::sim_truth_t, sim_truth_t)             \
  X(12, vsgrasp::sim_status_t, sim_status_t)           \
  X(13, vsgrasp::trial_result_t, trial_result_t)       \
  X(14, vsgrasp::pose_t, pose_t)                       \
  X(15, vsgrasp::marker_detection_t, marker_detection_t) \
  X(16, vsgrasp::image_metadata_t, image_metadata_t)   \
  X(17, vsgrasp::contact_t, contact_t)                 \
  X(18, vsgrasp::sim_scenario_t, sim_scenario_t)       \
  X(19, bot_procman::orders2_t, bp_orders2_t)          \
  X(20, bot_procman::info2_t, bp_info2_t)              \
  X(21, bot_procman::printf_t, bp_printf_t)            \
  X(22, bot_procman::discovery_t, bp_discovery_t)      \
  X(23, bot_procman::command2_t, bp_command2_t)        \
  X(24, bot_procman::sheriff_cmd2_t, bp_sheriff_cmd2_t) \
  X(25, bot_procman::deputy_cmd2_t, bp_deputy_cmd2_t)

namespace vsgrasp::fuzz {
constexpr int kLcmTypeCount = 26;
}
