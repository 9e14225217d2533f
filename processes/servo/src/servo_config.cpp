#include "vsgrasp/servo/servo_config.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include "vsgrasp/files/config.hpp"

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
  pos(future_bound, "future_bound");
  pos(search_yaw_step, "search_yaw_step");
  pos(search_head_speed, "search_head_speed");
  pos(search_head_gain, "search_head_gain");
  pos(search_dwell_timeout, "search_dwell_timeout");
  pos(search_base_wz, "search_base_wz");
  pos(acquire_turn_tolerance, "acquire_turn_tolerance");
  pos(acquire_turn_gain, "acquire_turn_gain");
  if (!(search_yaw_min <= search_yaw_max)) throw std::invalid_argument("search_yaw_min must be <= search_yaw_max");
  if (search_dwell_images < 1 || search_scans_before_base < 1)
    throw std::invalid_argument("search_dwell_images and search_scans_before_base must be >= 1");
  if (!(base_converged_hysteresis >= 1)) throw std::invalid_argument("base_converged_hysteresis must be >= 1");
  if (!std::isfinite(base_min_linear) || base_min_linear < 0) throw std::invalid_argument("base_min_linear must be >= 0");
  if (!std::isfinite(pair_wait) || pair_wait < 0) throw std::invalid_argument("pair_wait must be >= 0");
  pos(idle_cycle_period, "idle_cycle_period");
  pos(reach_tolerance, "reach_tolerance");
  pos(via_point_tolerance, "via_point_tolerance");
  pos(via_point_progress, "via_point_progress");
  pos(via_point_stall_time, "via_point_stall_time");
  pos(hand_wait_timeout, "hand_wait_timeout");
  pos(prepare_head_gain, "prepare_head_gain");
  pos(cartesian_angular_speed, "cartesian_angular_speed");
  if (!std::isfinite(handover_distance) || handover_distance < 0)
    throw std::invalid_argument("handover_distance must be >= 0");
  if (!std::isfinite(prepare_limit_margin) || prepare_limit_margin < 0)
    throw std::invalid_argument("prepare_limit_margin must be >= 0");
  if (!std::isfinite(prepare_limit_gain) || prepare_limit_gain <= 0)
    throw std::invalid_argument("prepare_limit_gain must be > 0");
  if (!std::isfinite(rise_first_tolerance) || rise_first_tolerance < 0)
    throw std::invalid_argument("rise_first_tolerance must be >= 0");
  if (!std::isfinite(carry_tolerance) || carry_tolerance <= 0)
    throw std::invalid_argument("carry_tolerance must be > 0");
  if (!std::isfinite(contact_time) || contact_time <= 0) throw std::invalid_argument("contact_time must be > 0");
  if (!std::isfinite(contact_settle_time) || contact_settle_time < 0)
    throw std::invalid_argument("contact_settle_time must be >= 0");
  pos(descent_progress, "descent_progress");
  if (!std::isfinite(stall_margin) || stall_margin < 0) throw std::invalid_argument("stall_margin must be >= 0");
  pos(approach_progress, "approach_progress");
  pos(approach_stall_time, "approach_stall_time");
  pos(open_loop_grasp_tolerance, "open_loop_grasp_tolerance");
  pos(teach_timeout, "teach_timeout");
  pos(teach_pair_bound, "teach_pair_bound");
  if (!(approach_back_max_fraction >= 0 && approach_back_max_fraction < 1))
    throw std::invalid_argument("approach_back_max_fraction must be in [0, 1)");
  auto weights = [](const double* w, int n, const char* what) {
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(w[i]) || w[i] < 0) throw std::invalid_argument(std::string(what) + " must be finite and >= 0");
  };
  weights(hand_move_weights, 6, "hand_move_weights");
  weights(grasp_ik_weights, 6, "grasp_ik_weights");
  weights(&grasp_ik_free_yaw_weight, 1, "grasp_ik_free_yaw_weight");
  for (double q : arm_ik_seed)
    if (!std::isfinite(q)) throw std::invalid_argument("arm_ik_seed must be finite");
  if (acquire_frames < 1 || base_converged_cycles < 1 || arm_converged_cycles < 1 || open_loop_object_frames < 1)
    throw std::invalid_argument("frame and cycle counts must be >= 1");
  if (!(avoidance.rho > 0 && avoidance.rho < 0.5 && avoidance.rho1 > 0 && avoidance.rho1 < 1))
    throw std::invalid_argument("avoidance: need 0 < rho < 0.5 and 0 < rho1 < 1");
  follow_options().validate();
  pos(follow_reach_check_distance, "follow_reach_check_distance");
  pos(follow_retreat_height, "follow_retreat_height");
  pos(follow_retreat_time, "follow_retreat_time");
  pos(follow_retreat_carry_tolerance, "follow_retreat_carry_tolerance");
  pos(follow_redescent_error, "follow_redescent_error");
  if (follow_max_reapproaches < 0) throw std::invalid_argument("follow_max_reapproaches must be >= 0");
  pos(avoidance.e0, "avoidance_e0");
  pos(avoidance.min_projection, "avoidance_min_projection");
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

ObjectFollowOptions ServoConfig::follow_options() const {
  ObjectFollowOptions o;
  o.filter_time = follow_filter_time;
  o.gate_translation = follow_gate_translation;
  o.gate_rotation = follow_gate_rotation;
  o.max_speed = follow_max_speed;
  o.max_angular_speed = follow_max_angular_speed;
  o.reanchor_images = follow_reanchor_images;
  return o;
}

ServoConfig load_servo_config(const std::string& path, ServoConfig c) {
  const auto root = load_config(path);
  if (!root->is_map()) root->fail("expected a map of servo settings");
  using Setter = std::function<void(const ConfigNode&)>;
  auto dbl = [](double& d) { return Setter([&d](const ConfigNode& n) { d = n.as_double(); }); };
  auto integer = [](int& i) { return Setter([&i](const ConfigNode& n) { i = n.as_int(); }); };
  auto boolean = [](bool& b) { return Setter([&b](const ConfigNode& n) { b = n.as_bool(); }); };
  auto str = [](std::string& s) { return Setter([&s](const ConfigNode& n) { s = n.as_string(); }); };
  auto gain = [](AdaptiveGainParams& g) { return Setter([&g](const ConfigNode& n) { g = read_gain(n); }); };
  auto array = [](double* a, std::size_t size) {
    return Setter([a, size](const ConfigNode& n) {
      const auto v = n.as_doubles(size);
      for (std::size_t i = 0; i < size; ++i) a[i] = v[i];
    });
  };
  auto mode = [](ServoMode& m) {
    return Setter([&m](const ConfigNode& n) {
      const auto parsed = parse_mode(n.as_string());
      if (!parsed) n.fail("mode must be 'pbvs' or 'open-loop'");
      m = *parsed;
    });
  };
  const std::map<std::string, Setter> keys = {
      {"stale_bound", dbl(c.stale_bound)}, {"pair_bound", dbl(c.pair_bound)}, {"hold_timeout", dbl(c.hold_timeout)},
      {"future_bound", dbl(c.future_bound)}, {"pair_wait", dbl(c.pair_wait)},
      {"idle_cycle_period", dbl(c.idle_cycle_period)},
      {"acquire_frames", integer(c.acquire_frames)}, {"search_pitch", dbl(c.search_pitch)},
      {"search_yaw_min", dbl(c.search_yaw_min)}, {"search_yaw_max", dbl(c.search_yaw_max)},
      {"search_head_speed", dbl(c.search_head_speed)}, {"search_scans_before_base", integer(c.search_scans_before_base)},
      {"search_base_wz", dbl(c.search_base_wz)}, {"acquire_timeout", dbl(c.acquire_timeout)},
      {"search_yaw_step", dbl(c.search_yaw_step)}, {"search_head_gain", dbl(c.search_head_gain)}, {"search_dwell_images", integer(c.search_dwell_images)},
      {"search_dwell_timeout", dbl(c.search_dwell_timeout)}, {"search_base_turn", dbl(c.search_base_turn)},
      {"acquire_turn_threshold", dbl(c.acquire_turn_threshold)}, {"acquire_turn_tolerance", dbl(c.acquire_turn_tolerance)},
      {"acquire_turn_gain", dbl(c.acquire_turn_gain)}, {"acquire_turn_min_distance", dbl(c.acquire_turn_min_distance)}, {"base_converged_hysteresis", dbl(c.base_converged_hysteresis)},
      {"base_min_linear", dbl(c.base_min_linear)},
      {"base_gain", gain(c.base_gain)}, {"base_single_dof", boolean(c.base_single_dof)},
      {"base_max_linear", dbl(c.base_max_linear)}, {"base_max_angular", dbl(c.base_max_angular)},
      {"base_tolerance_translation", dbl(c.base_tolerance_translation)},
      {"base_tolerance_rotation", dbl(c.base_tolerance_rotation)}, {"base_converged_cycles", integer(c.base_converged_cycles)},
      {"head_track_gain", dbl(c.head_track_gain)}, {"head_max_speed", dbl(c.head_max_speed)}, {"head_dead_band", dbl(c.head_dead_band)},
      {"base_timeout", dbl(c.base_timeout)}, {"approach_height", dbl(c.approach_height)},
      {"prepare_joint_gain", dbl(c.prepare_joint_gain)}, {"prepare_head_gain", dbl(c.prepare_head_gain)},
      {"cartesian_gain", dbl(c.cartesian_gain)}, {"handover_distance", dbl(c.handover_distance)},
      {"prepare_limit_margin", dbl(c.prepare_limit_margin)}, {"prepare_limit_gain", dbl(c.prepare_limit_gain)},
      {"rise_first_tolerance", dbl(c.rise_first_tolerance)}, {"carry_tolerance", dbl(c.carry_tolerance)},
      {"predict_hand", boolean(c.predict_hand)},
      {"cartesian_speed", dbl(c.cartesian_speed)}, {"cartesian_angular_speed", dbl(c.cartesian_angular_speed)}, {"cartesian_tolerance", dbl(c.cartesian_tolerance)},
      {"approach_back", dbl(c.approach_back)}, {"approach_back_max_fraction", dbl(c.approach_back_max_fraction)},
      {"arm_ik_seed", array(c.arm_ik_seed, 5)}, {"reach_tolerance", dbl(c.reach_tolerance)},
      {"hand_move_weights", array(c.hand_move_weights, 6)}, {"grasp_ik_weights", array(c.grasp_ik_weights, 6)},
      {"grasp_ik_free_yaw_weight", dbl(c.grasp_ik_free_yaw_weight)},
      {"via_point_tolerance", dbl(c.via_point_tolerance)}, {"via_point_progress", dbl(c.via_point_progress)},
      {"via_point_stall_time", dbl(c.via_point_stall_time)}, {"hand_wait_timeout", dbl(c.hand_wait_timeout)},
      {"descent_progress", dbl(c.descent_progress)},
      {"open_loop_grasp_tolerance", dbl(c.open_loop_grasp_tolerance)},
      {"teach_timeout", dbl(c.teach_timeout)}, {"teach_pair_bound", dbl(c.teach_pair_bound)},
      {"head_tolerance", dbl(c.head_tolerance)}, {"prepare_timeout", dbl(c.prepare_timeout)},
      {"arm_gain", gain(c.arm_gain)}, {"control_rotation_z", boolean(c.control_rotation_z)},
      {"joint_limit_avoidance", boolean(c.joint_limit_avoidance)}, {"latch_object", boolean(c.latch_object)},
      {"follow_filter_time", dbl(c.follow_filter_time)}, {"follow_gate_translation", dbl(c.follow_gate_translation)},
      {"follow_gate_rotation", dbl(c.follow_gate_rotation)}, {"follow_max_speed", dbl(c.follow_max_speed)},
      {"follow_max_angular_speed", dbl(c.follow_max_angular_speed)},
      {"follow_reanchor_images", integer(c.follow_reanchor_images)},
      {"follow_reach_check_distance", dbl(c.follow_reach_check_distance)},
      {"follow_max_reapproaches", integer(c.follow_max_reapproaches)},
      {"follow_retreat_height", dbl(c.follow_retreat_height)}, {"follow_retreat_time", dbl(c.follow_retreat_time)},
      {"follow_retreat_carry_tolerance", dbl(c.follow_retreat_carry_tolerance)},
      {"follow_redescent_error", dbl(c.follow_redescent_error)}, {"avoidance_rho", dbl(c.avoidance.rho)},
      {"avoidance_rho1", dbl(c.avoidance.rho1)}, {"avoidance_lambda_tune", dbl(c.avoidance.lambda_tune)}, {"avoidance_e0", dbl(c.avoidance.e0)},
      {"avoidance_min_projection", dbl(c.avoidance.min_projection)},
      {"arm_max_speed", dbl(c.arm_max_speed)}, {"approach_tolerance", dbl(c.approach_tolerance)},
      {"arm_tolerance_translation", dbl(c.arm_tolerance_translation)},
      {"arm_tolerance_rotation", dbl(c.arm_tolerance_rotation)}, {"arm_converged_cycles", integer(c.arm_converged_cycles)},
      {"settle_time", dbl(c.settle_time)}, {"stall_time", dbl(c.stall_time)},
      {"stall_translation", dbl(c.stall_translation)},
      {"contact_time", dbl(c.contact_time)}, {"contact_settle_time", dbl(c.contact_settle_time)}, {"settle_translation", dbl(c.settle_translation)},
      {"stall_margin", dbl(c.stall_margin)}, {"approach_progress", dbl(c.approach_progress)},
      {"approach_stall_time", dbl(c.approach_stall_time)},
      {"settle_rotation", dbl(c.settle_rotation)}, {"joint_danger_margin", dbl(c.joint_danger_margin)},
      {"arm_timeout", dbl(c.arm_timeout)}, {"grasp_close_time", dbl(c.grasp_close_time)},
      {"hand_closed_empty", dbl(c.hand_closed_empty)}, {"lift_height", dbl(c.lift_height)},
      {"lift_speed", dbl(c.lift_speed)}, {"lift_hold", dbl(c.lift_hold)}, {"grasp_timeout", dbl(c.grasp_timeout)},
      {"lift_timeout", dbl(c.lift_timeout)}, {"open_loop_object_frames", integer(c.open_loop_object_frames)},
      {"grasp_offset_file", str(c.grasp_offset_file)}, {"mode", mode(c.mode)},
      {"carry_hand", array(c.carry_hand, 3)},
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
