#pragma once
// What the servo needs in each state: one table of the inputs each stage
// cannot run without, by mode and phase. Every running state needs a fresh
// ROBOT_STATE; the table adds the trackers' poses. A running state whose needs
// are not met goes to HOLD in the same cycle (zero velocity) and resumes when
// they are met again (src/stages/hold.cpp).
//
// A pose is met when it is received, TRACKING and not older than stale_bound;
// "same image" when the hand and object poses come from images at most
// pair_bound apart (so they are never used together otherwise).
#include <cstdint>
#include <string>

#include "vsgrasp/servo/servo_config.hpp"
#include "vsgrasp/servo/servo_inputs.hpp"
#include "vsgrasp/servo/servo_mode.hpp"
#include "vsgrasp/servo/servo_state.hpp"
#include "vsgrasp/servo/stage_phase.hpp"
#include "vsgrasp/servo_status_t.hpp"

namespace vsgrasp::servo {

enum class Need : uint8_t {
  No,
  Yes,
  UnlessLatched,  // needed unless latch_object: stage 2 then uses ARM_PREPARE's latched look
};

struct StageNeeds {
  Need object = Need::No;   // OBJECT_POSE
  bool hand = false;        // HAND_POSE
  bool same_image = false;  // hand and object poses from the same image
};

enum class Modes : uint8_t { Both, Pbvs, OpenLoop };

struct StageNeedsRow {
  State state;
  Modes modes;
  Phase phase;
  StageNeeds needs;
};

namespace needs_table {
using S = servo_status_t;
constexpr StageNeeds kNothing{};
constexpr StageNeeds kObject{Need::Yes, false, false};
constexpr StageNeeds kHandAndObject{Need::UnlessLatched, true, true};

// clang-format off
inline constexpr StageNeedsRow kRows[] = {
  // state                 modes            phase                 needs (beyond ROBOT_STATE)
  {S::STATE_ACQUIRE,       Modes::Both,     Phase::None,          kNothing},  // it looks for the object itself
  {S::STATE_BASE_APPROACH, Modes::Pbvs,     Phase::Measure,       kObject},
  {S::STATE_BASE_APPROACH, Modes::OpenLoop, Phase::LookOnce,      kObject},
  {S::STATE_BASE_APPROACH, Modes::OpenLoop, Phase::OnOdometry,    kNothing},
  {S::STATE_ARM_PREPARE,   Modes::Pbvs,     Phase::HeadToTaught,  kObject},
  {S::STATE_ARM_PREPARE,   Modes::Pbvs,     Phase::Look,          kObject},
  {S::STATE_ARM_PREPARE,   Modes::Pbvs,     Phase::Rise,          kNothing},
  {S::STATE_ARM_PREPARE,   Modes::Pbvs,     Phase::Across,        kNothing},  // at its end it waits for the hand itself
  {S::STATE_ARM_PREPARE,   Modes::OpenLoop, Phase::HeadToTaught,  kNothing},  // the open loop has looked once already
  {S::STATE_ARM_PREPARE,   Modes::OpenLoop, Phase::Look,          kNothing},
  {S::STATE_ARM_PREPARE,   Modes::OpenLoop, Phase::Rise,          kNothing},
  {S::STATE_ARM_PREPARE,   Modes::OpenLoop, Phase::Across,        kNothing},
  {S::STATE_ARM_SERVO,     Modes::Pbvs,     Phase::Approach,      kHandAndObject},
  {S::STATE_ARM_SERVO,     Modes::Pbvs,     Phase::Descent,       kHandAndObject},
  {S::STATE_ARM_SERVO,     Modes::OpenLoop, Phase::None,          kNothing},  // the nominal model alone
  {S::STATE_GRASP,         Modes::Both,     Phase::None,          kNothing},
  {S::STATE_LIFT,          Modes::Both,     Phase::None,          kNothing},
};
// clang-format on
}  // namespace needs_table

// The row of (state, mode, phase); throws std::logic_error for a combination
// the machine never reaches (HOLD and the stopped states have no row).
StageNeeds stage_needs(State s, ServoMode mode, Phase phase);

// "" if the inputs meet `needs` at `now` (us), else the first unmet one, as
// HOLD reports it ("object LOST: ...", "hand pose stale (250 ms old)", ...).
std::string unmet_need(const StageNeeds& needs, const ServoInputs& in, const ServoConfig& config, int64_t now);

// "" if the pose is received, TRACKING and fresh at `now`, else why not.
std::string pose_problem(const PoseInput& p, const char* what, int64_t now, double stale_bound);

}  // namespace vsgrasp::servo
