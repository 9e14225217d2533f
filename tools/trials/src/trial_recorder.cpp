#include "vsgrasp/trials/trial_recorder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

namespace vsgrasp::trials {

using S = servo_status_t;

namespace {

bool terminal(int8_t s) { return s == S::STATE_DONE || s == S::STATE_FAILED || s == S::STATE_STOPPED; }

}  // namespace

TrialRecorder::TrialRecorder(TrialSpec spec, RecorderLimits limits) : limits_(limits) {
  record_.spec = std::move(spec);
}

void TrialRecorder::start(int64_t sim_utime) {
  phase_ = Phase::Running;
  start_sim_ = sim_utime;
  last_sim_ = sim_utime;
}

void TrialRecorder::set_sim_baseline(const sim_status_t& m) {
  have_baseline_ = true;
  base_stale_ = m.stale_commands;
  base_late_ = m.late_commands;
  base_watchdog_ = m.watchdog_stops;
  base_lockstep_ = m.lockstep_timeouts;
}

double TrialRecorder::since_start(int64_t utime) const {
  const int64_t t0 = servo_started_ ? start_utime_ : start_sim_;
  return static_cast<double>(utime - t0) * 1e-6;
}

void TrialRecorder::close_stage(int64_t utime) {
  if (!stage_open_) return;
  stage_open_ = false;
  const double dt = std::max(0.0, static_cast<double>(utime - state_entry_) * 1e-6);
  for (auto& s : record_.stages)
    if (s.name == state_name_) {
      s.seconds += dt;
      return;
    }
  record_.stages.push_back({state_name_, dt});
}

void TrialRecorder::on_servo_status(const servo_status_t& m) {
  if (phase_ != Phase::Running && phase_ != Phase::AwaitingVerdict) return;
  if (servo_started_ && m.boot_utime != boot_utime_) {
    // Another run of the servo (respawned, in IDLE): this trial cannot go on.
    finish(std::max(last_sim_, last_servo_), "servo restarted during " + state_name_);
    return;
  }
  if (!servo_started_) {
    if (m.state == S::STATE_IDLE) return;  // from before START
    servo_started_ = true;
    boot_utime_ = m.boot_utime;
    start_utime_ = m.utime;
    state_ = m.state;
    state_name_ = m.state_name;
    state_entry_ = m.utime;
    stage_open_ = !terminal(m.state);
    if (stage_open_) record_.stages.push_back({state_name_, 0.0});
  } else if (m.state != state_) {
    if (m.state == S::STATE_HOLD) ++record_.holds;
    close_stage(m.utime);
    state_ = m.state;
    state_name_ = m.state_name;
    state_entry_ = m.utime;
    stage_open_ = !terminal(m.state) && phase_ == Phase::Running;
    if (stage_open_ && std::none_of(record_.stages.begin(), record_.stages.end(),
                                    [&](const StageTime& s) { return s.name == state_name_; }))
      record_.stages.push_back({state_name_, 0.0});
  }
  last_servo_ = std::max(last_servo_, m.utime);
  record_.final_state = m.state_name;

  CycleSample c;
  c.t = since_start(m.utime);
  c.state = m.state;
  for (int i = 0; i < 6; ++i) c.error[static_cast<std::size_t>(i)] = m.error[i];
  c.error_translation = m.error_translation;
  c.error_rotation = m.error_rotation;
  c.gain = m.gain;
  const std::size_t n = std::min<std::size_t>({static_cast<std::size_t>(std::max(0, m.ncommand)), m.command_name.size(),
                                               m.command_velocity.size()});
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < kArmJointNames.size(); ++j)
      if (m.command_name[i] == kArmJointNames[j]) c.arm_velocity[j] = m.command_velocity[i];
  record_.cycles.push_back(c);
  // Commands computed from a LOST object pose, and holds on a contradicted one.
  if (m.state == S::STATE_HOLD && m.transition_reason.find("contradicts") != std::string::npos)
    ++record_.contradicted_holds;
  if (m.state == S::STATE_BASE_APPROACH || m.state == S::STATE_ARM_SERVO) {
    bool moves = false;
    for (std::size_t i = 0; i < n; ++i) moves = moves || m.command_velocity[i] != 0.0;
    const auto seen = std::find_if(object_status_.rbegin(), object_status_.rend(),
                                   [&](const auto& p) { return p.first == m.source_utime; });
    if (moves && seen != object_status_.rend() && seen->second != tracked_pose_t::STATUS_TRACKING)
      ++(m.state == S::STATE_BASE_APPROACH ? record_.lost_pose_commands_base : record_.lost_pose_commands_arm);
  }

  if (std::isfinite(m.min_joint_limit_margin) &&
      !(m.min_joint_limit_margin >= record_.min_joint_limit_margin))  // also replaces NaN
    record_.min_joint_limit_margin = m.min_joint_limit_margin;
  if (m.state == S::STATE_ARM_SERVO && !record_.reached_grasp) {
    record_.final_error_translation = m.error_translation;
    record_.final_error_rotation = m.error_rotation;
  }
  if (m.state == S::STATE_GRASP && !record_.reached_grasp) {
    record_.reached_grasp = true;
    record_.time_to_grasp = since_start(m.utime);
  }

  if (phase_ != Phase::Running) return;
  if (m.state == S::STATE_DONE) {
    phase_ = Phase::AwaitingVerdict;
    terminal_utime_ = m.utime;
    verdict_deadline_ = std::max(last_sim_, m.utime) + static_cast<int64_t>(std::llround(limits_.verdict_grace_s * 1e6));
  } else if (m.state == S::STATE_FAILED || m.state == S::STATE_STOPPED) {
    terminal_utime_ = m.utime;
    std::string cause = m.failure_reason;
    if (cause.empty()) cause = "servo " + m.state_name + (m.transition_reason.empty() ? "" : ": " + m.transition_reason);
    finish(m.utime, cause);
  } else if (m.state == S::STATE_IDLE) {
    finish(m.utime, "servo back in IDLE during the trial (" + m.transition_reason + ")");
  }
}

void TrialRecorder::on_sim_status(const sim_status_t& m) {
  if (phase_ != Phase::Running && phase_ != Phase::AwaitingVerdict) return;
  last_sim_ = std::max(last_sim_, m.utime);
  // The simulator says so from the step the push began (simulator.cpp).
  if (std::isnan(record_.disturbances.push_onset) && m.message.rfind("pushing the box", 0) == 0)
    record_.disturbances.push_onset = since_start(m.utime);
  // A restarted simulator starts its counters again: so does the baseline.
  if (!have_baseline_ || m.stale_commands < base_stale_ || m.late_commands < base_late_ ||
      m.watchdog_stops < base_watchdog_ || m.lockstep_timeouts < base_lockstep_) {
    const TrialRecord kept = record_;
    set_sim_baseline(m);
    base_stale_ -= kept.stale_commands;
    base_late_ -= kept.late_commands;
    base_watchdog_ -= kept.watchdog_stops;
    base_lockstep_ -= kept.lockstep_timeouts;
  }
  const int64_t stale = m.stale_commands - base_stale_;
  if (stale > record_.stale_commands) {
    const std::string state = servo_started_ ? state_name_ : std::string("IDLE");
    auto it = std::find_if(record_.stale_by_state.begin(), record_.stale_by_state.end(),
                           [&](const auto& e) { return e.first == state; });
    if (it == record_.stale_by_state.end()) record_.stale_by_state.emplace_back(state, 0);
    it = std::find_if(record_.stale_by_state.begin(), record_.stale_by_state.end(),
                      [&](const auto& e) { return e.first == state; });
    it->second += stale - record_.stale_commands;
  }
  record_.stale_commands = stale;
  record_.late_commands = m.late_commands - base_late_;
  record_.watchdog_stops = m.watchdog_stops - base_watchdog_;
  record_.lockstep_timeouts = m.lockstep_timeouts - base_lockstep_;
  if (std::isfinite(m.real_time_factor) && m.real_time_factor > 0) {
    rtf_sum_ += m.real_time_factor;
    ++rtf_n_;
    record_.real_time_factor = rtf_sum_ / rtf_n_;
  }
  record_.sim_outcome = m.grasp_outcome;
  record_.box_lift = m.box_lift;
  if (m.grasp_outcome == sim_status_t::OUTCOME_SUCCESS) {
    record_.success = true;
    finish(m.utime, "");
    return;
  }
  if (m.grasp_outcome == sim_status_t::OUTCOME_KNOCKED) {
    finish(m.utime, "box knocked over or off the table (sim KNOCKED)");
    return;
  }
  if (m.grasp_outcome == sim_status_t::OUTCOME_DROPPED) {
    finish(m.utime, "box dropped after the lift (sim DROPPED)");
    return;
  }
  if (phase_ == Phase::AwaitingVerdict && m.utime >= verdict_deadline_) {
    finish(m.utime, fmt::format("servo DONE but no SUCCESS from the simulator within {:.1f} s (outcome {}, box lift "
                                "{:.1f} mm, held {:.1f} s)",
                                limits_.verdict_grace_s, outcome_name(m.grasp_outcome), m.box_lift * 1e3, m.hold_time));
    return;
  }
  if (phase_ == Phase::Running && static_cast<double>(m.utime - start_sim_) * 1e-6 > limits_.timeout_s) {
    record_.timed_out = true;
    finish(m.utime, fmt::format("timeout after {:.1f} s sim in {}", limits_.timeout_s,
                                servo_started_ ? state_name_ : std::string("IDLE (servo never started)")));
  }
}

void TrialRecorder::on_sim_truth(const sim_truth_t& m) {
  if (phase_ != Phase::Running) return;
  truths_.push_back(m);
  while (truths_.size() > 64) truths_.pop_front();
}

namespace {

// Quaternions (w, x, y, z) of pose_t.
using Quat = std::array<double, 4>;
Quat quat(const pose_t& p) { return {p.quaternion[0], p.quaternion[1], p.quaternion[2], p.quaternion[3]}; }
Quat conj(const Quat& q) { return {q[0], -q[1], -q[2], -q[3]}; }
Quat mul(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
Quat normalised(Quat q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0)
    for (double& x : q) x /= n;
  return q;
}
// v rotated by q.
std::array<double, 3> rotate(const Quat& q, const std::array<double, 3>& v) {
  const Quat r = mul(mul(q, {0, v[0], v[1], v[2]}), conj(q));
  return {r[1], r[2], r[3]};
}

}  // namespace

void TrialRecorder::on_object_pose(const tracked_pose_t& m) {
  if (phase_ == Phase::Running) {
    object_status_.emplace_back(m.source_utime, m.status);
    while (object_status_.size() > 32) object_status_.pop_front();
  }
  if (phase_ != Phase::Running || !servo_started_ || state_ != S::STATE_ARM_SERVO) return;
  ObjectSample o;
  o.t = since_start(m.source_utime);
  o.status = m.status;
  o.nfeatures = m.nfeatures;
  o.projection_error = m.reprojection_error;
  o.reason = m.reason;
  // The truth of the image: the SIM_TRUTH of that render (frame_utime), else
  // the one nearest its capture, within 50 ms.
  const sim_truth_t* best = nullptr;
  int64_t best_dt = 0;
  for (const auto& t : truths_) {
    const int64_t dt = t.frame_utime == m.source_utime ? -1 : std::llabs(t.utime - m.source_utime);
    if (!best || dt < best_dt) best = &t, best_dt = dt;
  }
  if (best && best_dt > 50000) best = nullptr;
  if (best)
    o.hand_distance = std::hypot(best->wMh.translation[0] - best->wMo.translation[0],
                                 best->wMh.translation[1] - best->wMo.translation[1],
                                 best->wMh.translation[2] - best->wMo.translation[2]);
  if (m.status != tracked_pose_t::STATUS_TRACKING) {
    ++record_.object_not_tracking;
    record_.object_samples.push_back(o);
    return;
  }
  if (best) {
    // cMo = wMc^-1 wMo: the box's origin in the camera Rc^T (p_o - p_c), its
    // rotation q_c^-1 q_o.
    const Quat qc = normalised(quat(best->wMc)), qo = normalised(quat(best->wMo));
    const std::array<double, 3> d = {best->wMo.translation[0] - best->wMc.translation[0],
                                     best->wMo.translation[1] - best->wMc.translation[1],
                                     best->wMo.translation[2] - best->wMc.translation[2]};
    const std::array<double, 3> c_o = rotate(conj(qc), d);
    for (std::size_t i = 0; i < 3; ++i) o.error_xyz[i] = m.pose.translation[i] - c_o[i];
    o.error = std::hypot(o.error_xyz[0], o.error_xyz[1], o.error_xyz[2]);
    const Quat true_q = mul(conj(qc), qo), est_q = normalised(quat(m.pose));
    const double dot = std::fabs(true_q[0] * est_q[0] + true_q[1] * est_q[1] + true_q[2] * est_q[2] + true_q[3] * est_q[3]);
    o.rotation_error = 2 * std::acos(std::min(1.0, dot));
    record_.object_errors.push_back(o.error);
  }
  record_.object_samples.push_back(o);
}

void TrialRecorder::abort(const std::string& cause) {
  if (phase_ == Phase::Finished) return;
  if (phase_ == Phase::NotStarted) {
    phase_ = Phase::Finished;
    record_.harness_error = true;
    record_.failure_cause = cause;
    return;
  }
  record_.harness_error = true;
  finish(std::max(last_sim_, last_servo_), cause);
}

void TrialRecorder::finish(int64_t utime, const std::string& cause) {
  // A terminal servo state closed its stage already; otherwise the current
  // state lasted until now.
  close_stage(std::max(utime, state_entry_));
  record_.total_time = std::max(0.0, since_start(utime));
  record_.failure_cause = cause;
  if (record_.success) record_.failure_cause.clear();
  phase_ = Phase::Finished;
}

}  // namespace vsgrasp::trials
