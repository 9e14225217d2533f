#include "vsgrasp/servo/servo_state.hpp"

namespace vsgrasp::servo {

using S = servo_status_t;

const char* state_name(State s) {
  switch (s) {
    case S::STATE_IDLE: return "IDLE";
    case S::STATE_ACQUIRE: return "ACQUIRE";
    case S::STATE_BASE_APPROACH: return "BASE_APPROACH";
    case S::STATE_ARM_PREPARE: return "ARM_PREPARE";
    case S::STATE_ARM_SERVO: return "ARM_SERVO";
    case S::STATE_GRASP: return "GRASP";
    case S::STATE_LIFT: return "LIFT";
    case S::STATE_DONE: return "DONE";
    case S::STATE_HOLD: return "HOLD";
    case S::STATE_FAILED: return "FAILED";
    case S::STATE_STOPPED: return "STOPPED";
    default: return "?";
  }
}

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::None: return "-";
    case Phase::Measure: return "measure";
    case Phase::LookOnce: return "look once";
    case Phase::OnOdometry: return "on odometry";
    case Phase::HeadToTaught: return "head to taught";
    case Phase::Look: return "look";
    case Phase::Rise: return "rise";
    case Phase::Across: return "across";
    case Phase::Approach: return "approach";
    case Phase::Descent: return "descent";
  }
  return "?";
}

bool is_running(State s) {
  return s != S::STATE_IDLE && s != S::STATE_DONE && s != S::STATE_FAILED && s != S::STATE_STOPPED;
}

int8_t ServoState::stage() const {
  const State s = state == S::STATE_HOLD ? hold.resume : state;
  if (s == S::STATE_BASE_APPROACH) return S::STAGE_BASE;
  if (s == S::STATE_ARM_PREPARE || s == S::STATE_ARM_SERVO) return S::STAGE_ARM;
  return S::STAGE_NONE;
}

Phase ServoState::phase() const {
  if (const auto* b = std::get_if<BaseApproachScratch>(&scratch)) return b->phase;
  if (const auto* p = std::get_if<ArmPrepareScratch>(&scratch)) return p->phase;
  if (const auto* a = std::get_if<ArmServoScratch>(&scratch)) return a->phase;
  return Phase::None;
}

StageScratch enter_stage(State s, ServoMode mode, int64_t now, double hand_height) {
  const bool open_loop = mode == ServoMode::OpenLoop;
  switch (s) {
    case S::STATE_ACQUIRE: return AcquireScratch{};
    case S::STATE_BASE_APPROACH: {
      BaseApproachScratch b;
      b.phase = open_loop ? Phase::LookOnce : Phase::Measure;
      return b;
    }
    case S::STATE_ARM_PREPARE: return ArmPrepareScratch{};
    case S::STATE_ARM_SERVO: {
      ArmServoScratch a;
      a.phase = open_loop ? Phase::None : Phase::Approach;
      a.progress_utime = now;
      return a;
    }
    case S::STATE_LIFT: {
      LiftScratch l;
      l.z0 = hand_height;
      return l;
    }
    default: return std::monostate{};  // IDLE, GRASP and the safe stops keep nothing
  }
}

}  // namespace vsgrasp::servo
