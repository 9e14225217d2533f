#include "vsgrasp/servo/servo_config.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include "vsgrasp/common/config.hpp"

namespace vsgrasp::servo {

void ServoConfig::validate() const {
  base_gain.validate("base_gain");
  arm_gain.validate("arm_gain");
  auto pos = [](double v, const char* what) {
    if (!std::isfinite(v) || !(v > 0)) throw std::invalid_argument(std::string(what) + " must be > 0");
  };
  pos(stale_bound, "stale_bound");
  pos(pair_bound, "pair_bound");
  pos(hold_timeout, "hold_timeout");
  pos(base_max_linear, "base_max_linear");
  pos(base_max_angular, "base_max_angular");
  pos(arm_max_speed, "arm_max_speed");
  pos(head_max_speed, "head_max_speed");
  pos(arm_tolerance_translation, "arm_tolerance_translation");
  pos(arm_tolerance_rotation, "arm_tolerance_rotation");
  pos(lift_speed, "lift_speed");
  if (mode != "pbvs" && mode != "open-loop") throw std::invalid_argument("mode must be 'pbvs' or 'open-loop'");
  if (acquire_frames < 1 || base_converged_cycles < 1 || arm_converged_cycles < 1 || open_loop_object_frames < 1)
    throw std::invalid_argument("frame and cycle counts must be >= 1");
  if (!(avoidance.rho > 0 && avoidance.rho < 0.5 && avoidance.rho1 > 0 && avoidance.rho1 < 1))
    throw std::invalid_argument("avoidance: need 0 < rho < 0.5 and 0 < rho1 < 1");
}

namespace {
AdaptiveGainParams read_gain(const ConfigNode& n) {
  const auto v = n.as_doubles(3);
  AdaptiveGainParams g{v[0], v[1], v[2]};
  try {
    g.validate(n.path());
  } catch (const std::invalid_argument& e) {
    n.fail(e.what());
  }
  return g;
}
}  // namespace

ServoConfig load_servo_config(const std::string& path, ServoConfig c) {
  const auto root = load_config(path);
  if (!root->is_map()) root->fail("expected a map of servo settings");
  using Setter = std::function<void(const ConfigNode&)>;
  auto dbl = [](double& d) { return Setter([&d](const ConfigNode& n) { d = n.as_double(); }); };
  auto integer = [](int& i) { return Setter([&i](const ConfigNode& n) { i = n.as_int(); }); };
  auto boolean = [](bool& b) { return Setter([&b](const ConfigNode& n) { b = n.as_bool(); }); };
  auto str = [](std::string& s) { return Setter([&s](const ConfigNode& n) { s = n.as_string(); }); };
  auto gain = [](AdaptiveGainParams& g) { return Setter([&g](const ConfigNode& n) { g = read_gain(n); }); };
  const std::map<std::string, Setter> keys = {
      {"stale_bound", dbl(c.stale_bound)}, {"pair_bound", dbl(c.pair_bound)}, {"hold_timeout", dbl(c.hold_timeout)},
      {"acquire_frames", integer(c.acquire_frames)}, {"search_pitch", dbl(c.search_pitch)},
      {"search_yaw_min", dbl(c.search_yaw_min)}, {"search_yaw_max", dbl(c.search_yaw_max)},
      {"search_head_speed", dbl(c.search_head_speed)}, {"search_sweeps_before_base", integer(c.search_sweeps_before_base)},
      {"search_base_wz", dbl(c.search_base_wz)}, {"acquire_timeout", dbl(c.acquire_timeout)},
      {"base_gain", gain(c.base_gain)}, {"base_single_dof", boolean(c.base_single_dof)},
      {"base_max_linear", dbl(c.base_max_linear)}, {"base_max_angular", dbl(c.base_max_angular)},
      {"base_tolerance_translation", dbl(c.base_tolerance_translation)},
      {"base_tolerance_rotation", dbl(c.base_tolerance_rotation)}, {"base_converged_cycles", integer(c.base_converged_cycles)},
      {"head_track_gain", dbl(c.head_track_gain)}, {"head_max_speed", dbl(c.head_max_speed)}, {"head_dead_band", dbl(c.head_dead_band)},
      {"base_timeout", dbl(c.base_timeout)}, {"approach_height", dbl(c.approach_height)},
      {"prepare_joint_gain", dbl(c.prepare_joint_gain)}, {"cartesian_gain", dbl(c.cartesian_gain)},
      {"cartesian_speed", dbl(c.cartesian_speed)}, {"cartesian_tolerance", dbl(c.cartesian_tolerance)},
      {"approach_back", dbl(c.approach_back)}, {"prepare_tolerance", dbl(c.prepare_tolerance)},
      {"head_tolerance", dbl(c.head_tolerance)}, {"prepare_timeout", dbl(c.prepare_timeout)},
      {"arm_gain", gain(c.arm_gain)}, {"control_rotation_z", boolean(c.control_rotation_z)},
      {"joint_limit_avoidance", boolean(c.joint_limit_avoidance)}, {"latch_object", boolean(c.latch_object)}, {"avoidance_rho", dbl(c.avoidance.rho)},
      {"avoidance_rho1", dbl(c.avoidance.rho1)}, {"avoidance_lambda_tune", dbl(c.avoidance.lambda_tune)},
      {"arm_max_speed", dbl(c.arm_max_speed)}, {"approach_tolerance", dbl(c.approach_tolerance)},
      {"arm_tolerance_translation", dbl(c.arm_tolerance_translation)},
      {"arm_tolerance_rotation", dbl(c.arm_tolerance_rotation)}, {"arm_converged_cycles", integer(c.arm_converged_cycles)},
      {"settle_time", dbl(c.settle_time)}, {"stall_time", dbl(c.stall_time)},
      {"stall_translation", dbl(c.stall_translation)}, {"settle_translation", dbl(c.settle_translation)},
      {"settle_rotation", dbl(c.settle_rotation)}, {"joint_danger_margin", dbl(c.joint_danger_margin)},
      {"arm_timeout", dbl(c.arm_timeout)}, {"grasp_close_time", dbl(c.grasp_close_time)},
      {"hand_closed_empty", dbl(c.hand_closed_empty)}, {"lift_height", dbl(c.lift_height)},
      {"lift_speed", dbl(c.lift_speed)}, {"lift_hold", dbl(c.lift_hold)}, {"grasp_timeout", dbl(c.grasp_timeout)},
      {"lift_timeout", dbl(c.lift_timeout)}, {"open_loop_object_frames", integer(c.open_loop_object_frames)},
      {"grasp_offset_file", str(c.grasp_offset_file)}, {"mode", str(c.mode)},
      {"carry_hand", Setter([&c](const ConfigNode& n) {
         const auto v = n.as_doubles(3);
         for (int i = 0; i < 3; ++i) c.carry_hand[i] = v[static_cast<std::size_t>(i)];
       })},
  };
  for (const auto& k : root->keys()) {
    auto it = keys.find(k);
    if (it == keys.end()) root->child(k).fail("unknown servo setting");
    it->second(root->child(k));
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    root->fail(e.what());
  }
  return c;
}

}  // namespace vsgrasp::servo
