// The machine: inputs in, one cycle per image (guard, the state's body, the
// transition it asks for, the safe-stop rules), control messages, status out.
// The stages' bodies are in stages/, one file each.
#include "vsgrasp/servo/servo_state_machine.hpp"

#include <stdexcept>

#include "servo_status.hpp"
#include "stages/follow.hpp"
#include "stages/hold.hpp"
#include "stages/stage.hpp"
#include "teach.hpp"
#include "text.hpp"
#include "vsgrasp/hand_command_t.hpp"
#include "vsgrasp/robot_model/inverse_kinematics.hpp"
#include "vsgrasp/servo/stage_needs.hpp"

namespace vsgrasp::servo {

using S = servo_status_t;

namespace {
ArmPbvsOptions arm_options(const ServoConfig& c) {
  ArmPbvsOptions o;
  o.gain = c.arm_gain;
  o.control_rotation_z = c.control_rotation_z;
  o.joint_limit_avoidance = c.joint_limit_avoidance;
  o.avoidance = c.avoidance;
  return o;
}
BasePbvsOptions base_options(const ServoConfig& c) {
  BasePbvsOptions o;
  o.gain = c.base_gain;
  o.single_dof = c.base_single_dof;
  return o;
}
int64_t to_us(double s) { return static_cast<int64_t>(s * 1e6); }
// A re-approach from stage 2 (the box out of reach, or an Approach without
// progress): ARM_PREPARE plans afresh after stage 1, and the hand first rises
// off the box, the base still (stages/follow.hpp).
void begin_reapproach(GraspRun& run, const NominalKinematics& kin, const ServoConfig& k, const Eigen::VectorXd& arm,
                      int64_t now) {
  run.plan.reset();
  vpHomogeneousMatrix tMh_up = kin.tMh(arm);
  tMh_up[2][3] += k.follow_retreat_height;
  run.retreat = FollowRetreat{false, tMh_up, now};
}
// A resume from HOLD: the held stage's clocks skip the time in HOLD, as its
// time-out does. The robot stood still in HOLD, so "no progress since" must
// not count that time: a descent held for 0.5 s would otherwise read as a
// hand resting on the box's top (contact_time) at its first cycle back, and
// close above it.
void discount_hold(StageScratch& scratch, int64_t held_us) {
  auto shift = [held_us](int64_t& t) {
    if (t != 0) t += held_us;
  };
  if (auto* p = std::get_if<ArmPrepareScratch>(&scratch)) {
    shift(p->progress_utime);
    shift(p->hand_wait_since);
  } else if (auto* a = std::get_if<ArmServoScratch>(&scratch)) {
    shift(a->descent_since);
    shift(a->progress_utime);
    shift(a->contact_since);
  } else if (auto* l = std::get_if<LiftScratch>(&scratch)) {
    shift(l->top_since);
  }
}
}  // namespace

ServoStateMachine::ServoStateMachine(std::shared_ptr<const RobotModel> model, ServoConfig config,
                                     std::optional<GraspOffset> offset)
    : model_(std::move(model)),
      kin_(model_),
      config_((config.validate(), config)),
      offset_(std::move(offset)),
      arm_pbvs_(kin_.arm(), kin_.eMh(), arm_options(config_)),
      base_pbvs_(base_options(config_)) {
  // The carry posture: IK of the carry hand position, palm down.
  const vpHomogeneousMatrix bMh(config_.carry_hand[0], config_.carry_hand[1], config_.carry_hand[2], 0, 0, 0);
  IkOptions o;
  o.weights = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(config_.hand_move_weights);
  const Eigen::VectorXd seed = Eigen::Map<const Eigen::VectorXd>(config_.arm_ik_seed, 5);
  const IkResult r = solve_ik(kin_.gripper(), to_eigen(kin_.bMt().inverse() * bMh), seed, o);
  if (r.position_error > config_.reach_tolerance)
    throw std::invalid_argument("carry_hand is out of the arm's reach (IK " + fixed(r.position_error * 1e3) + " mm)");
  q_carry_ = r.q;
}

ServoStateMachine::~ServoStateMachine() = default;

// ---- Inputs ----

std::string ServoStateMachine::refuse(uint64_t& count, const char* channel, const std::string& why) {
  ++count;
  s_.inputs.refusals.last = std::string(channel) + " refused: " + why;
  return why;
}

std::string ServoStateMachine::on_pose(const tracked_pose_t& m, int64_t now, bool object) {
  ServoInputs& in = s_.inputs;
  const std::string why = accept_tracked_pose(m, object ? "o" : "h", object ? "object" : "hand", now,
                                              to_us(config_.future_bound), object ? &in.object : &in.hand);
  if (why.empty()) return why;
  return object ? refuse(in.refusals.object, "OBJECT_POSE", why) : refuse(in.refusals.hand, "HAND_POSE", why);
}

std::string ServoStateMachine::on_object_pose(const tracked_pose_t& m, int64_t now) { return on_pose(m, now, true); }
std::string ServoStateMachine::on_hand_pose(const tracked_pose_t& m, int64_t now) { return on_pose(m, now, false); }

std::string ServoStateMachine::on_robot_state(const joint_state_t& m, int64_t now) {
  ServoInputs& in = s_.inputs;
  const std::string why = accept_robot_state(m, *model_, now, to_us(config_.future_bound), &in.robot);
  if (!why.empty()) return refuse(in.refusals.robot, "ROBOT_STATE", why);
  in.joints.add(JointSample{in.robot.utime, in.robot.arm, in.robot.head});
  return why;
}

std::string ServoStateMachine::on_control(const servo_control_t& m, int64_t now) {
  auto refused = [&](const std::string& why) { return refuse(s_.inputs.refusals.control, "SERVO_CONTROL", why); };
  ServoMode mode = config_.mode;  // "" keeps the mode
  if (!m.mode.empty()) {
    const std::optional<ServoMode> named = parse_mode(m.mode);
    if (!named) return refused("unknown mode '" + m.mode + "'");
    mode = *named;
  }
  const bool set_gain = m.override_gain || m.command == servo_control_t::COMMAND_SET_GAIN;
  const AdaptiveGainParams base_gain{m.base_gain[0], m.base_gain[1], m.base_gain[2]};
  const AdaptiveGainParams arm_gain{m.arm_gain[0], m.arm_gain[1], m.arm_gain[2]};
  if (set_gain) {
    try {
      base_gain.validate("base gain");
      arm_gain.validate("arm gain");
    } catch (const std::invalid_argument& e) {
      return refused(e.what());
    }
  }
  auto apply_settings = [&] {
    config_.mode = mode;
    if (set_gain) {
      config_.base_gain = base_gain;
      config_.arm_gain = arm_gain;
      base_pbvs_.set_gain(config_.base_gain);
      arm_pbvs_.set_gain(config_.arm_gain);
    }
    config_.base_single_dof = m.base_single_dof;
    base_pbvs_.set_single_dof(m.base_single_dof);
  };
  switch (m.command) {
    case servo_control_t::COMMAND_START:
      if (s_.running()) return refused("already running (" + std::string(state_name(s_.state)) + ")");
      apply_settings();
      if (!offset_) {
        fail("no taught grasp (grasp offset file missing): teach first", now);
        return "";
      }
      s_.iteration = 0;
      s_.run = GraspRun{};
      s_.run.hand_ordered = true;
      s_.run.hand_mode = hand_command_t::MODE_OPEN;
      s_.failure_reason.clear();
      transition(S::STATE_ACQUIRE, std::string("START (") + mode_name(config_.mode) + ")", now);
      return "";
    case servo_control_t::COMMAND_STOP:
      if (!s_.running()) return refused("not running");
      s_.failure_reason = "stopped by SERVO_CONTROL";
      transition(S::STATE_STOPPED, "SERVO_CONTROL stop", now);
      return "";
    case servo_control_t::COMMAND_ABORT:
      fail("aborted by SERVO_CONTROL", now);
      return "";
    case servo_control_t::COMMAND_RESET:
      s_.failure_reason.clear();
      transition(S::STATE_IDLE, "SERVO_CONTROL reset", now);
      return "";
    case servo_control_t::COMMAND_TEACH:
      if (s_.running()) return refused("teach only when not running");
      if (!m.teach_file.empty()) {
        const std::string why = teach_file_problem(m.teach_file);
        if (!why.empty()) return refused(why);
      }
      s_.teach.pending = true;
      s_.teach.file =
          m.teach_file.empty() ? config_.grasp_offset_file : teach_path(config_.grasp_offset_file, m.teach_file);
      s_.teach.since = now;
      s_.teach.result = "teach pending";
      return "";
    case servo_control_t::COMMAND_SET_MODE:
    case servo_control_t::COMMAND_SET_GAIN:
      if (s_.running()) return refused("settings change only when not running");
      apply_settings();
      return "";
    default:
      return refused("unknown command " + std::to_string(m.command));
  }
}

void ServoStateMachine::on_clock_restart(int64_t now) {
  s_.inputs.object = PoseInput{};
  s_.inputs.hand = PoseInput{};
  s_.inputs.robot = RobotInput{};
  s_.inputs.joints.clear();
  if (s_.running()) fail("the clock went back: the robot or the simulator restarted", now);
}

// ---- Transitions ----

void ServoStateMachine::transition(State to, const std::string& reason, int64_t now, bool resume) {
  if (to == s_.state && reason == s_.transition_reason) return;
  s_.previous = s_.state;
  s_.state = to;
  s_.transition_reason = reason;
  s_.entry = now;
  s_.transitioned = true;
  s_.converged_cycles = 0;
  // HOLD keeps the held stage's scratch, and a resume carries on with it;
  // entering any other state starts that state's scratch afresh.
  if (resume || to == S::STATE_HOLD) return;
  const double hand_height = to == S::STATE_LIFT ? kin_.tMh(s_.inputs.robot.arm)[2][3] : 0.0;
  s_.scratch = enter_stage(to, config_.mode, now, hand_height);
}

void ServoStateMachine::fail(const std::string& reason, int64_t now, State to) {
  s_.failure_reason = reason;
  transition(to, reason, now);
}

// ---- The cycle ----

void ServoStateMachine::guard(int64_t now) {
  using A = stages::Guard::Action;
  const stages::Guard g = stages::guard(s_, config_, now);
  switch (g.action) {
    case A::Run: return;
    case A::EnterHold:
      s_.hold.resume = s_.state;
      s_.hold.resume_entry = s_.entry;
      s_.hold.since = now;
      s_.hold.reason = g.reason;
      transition(S::STATE_HOLD, g.reason, now);
      return;
    case A::Resume: {
      const int64_t entry = s_.hold.resume_entry + (now - s_.hold.since);
      discount_hold(s_.scratch, now - s_.hold.since);
      transition(s_.hold.resume, g.reason, now, true);
      s_.entry = entry;  // time in HOLD does not count against the state's time-out
      return;
    }
    case A::UpdateReason:
      s_.hold.reason = g.reason;
      s_.transition_reason = "HOLD: " + g.reason;
      return;
    case A::Fail: fail(g.reason, now); return;
  }
}

void ServoStateMachine::follow(int64_t now) {
  const State held = s_.state == S::STATE_HOLD ? s_.hold.resume : s_.state;
  const stages::StageContext ctx{config_, kin_, *offset_, s_.inputs, now, s_.time_in_state(now)};
  if (stages::gates_base_approach(config_, held))
    if (auto* b = std::get_if<BaseApproachScratch>(&s_.scratch)) stages::gate_base_object(ctx, *b, s_.run.follow);
  if (!s_.run.plan || !stages::follows_object(config_, held, s_.phase())) return;
  const std::optional<stages::Transition> next = stages::follow_object(ctx, *s_.run.plan, s_.run.follow);
  if (!next) {
    // The box moved under the descending hand: the last cycle's error across
    // the approach axis, on the followed pose, beyond follow_redescent_error.
    // The descent starts again from above (Approach), its scratch afresh, so
    // that the hand lifts off the box rather than dragging it at its top.
    if (s_.state == S::STATE_ARM_SERVO && s_.phase() != Phase::Approach &&
        s_.task.error.head<2>().norm() > config_.follow_redescent_error) {
      ++s_.run.follow.redescents;
      s_.scratch = enter_stage(S::STATE_ARM_SERVO, config_.mode, now, 0.0);
      s_.converged_cycles = 0;
    }
    return;
  }
  if (next->to == S::STATE_FAILED) return fail(next->reason, now);
  begin_reapproach(s_.run, kin_, config_, s_.inputs.robot.arm, now);
  transition(next->to, next->reason, now);
}

void ServoStateMachine::count_follow(const ServoCommands& c, int64_t now) {
  if (config_.mode != ServoMode::Pbvs) return;
  FollowCounts& n = s_.run.follow;
  const bool contradicted = s_.run.plan && s_.run.plan->follow.contradicted();
  if (s_.state == S::STATE_HOLD && !config_.latch_object &&
      !stages::follow_contradiction(s_, config_, s_.hold.resume).empty())
    ++n.held_cycles;
  // The states whose commands are computed from the live object pose.
  const bool bad_pose = !pose_problem(s_.inputs.object, "object", now, config_.stale_bound).empty();
  const bool moves = !c.arm.isZero() || !c.base.isZero();
  if (moves && s_.state == S::STATE_BASE_APPROACH && bad_pose) ++n.bad_pose_commands;
  if (moves && s_.state == S::STATE_ARM_SERVO && !config_.latch_object && (bad_pose || contradicted))
    ++n.bad_pose_commands;
}

void ServoStateMachine::run_stage(int64_t now, ServoCommands& c) {
  if (!s_.running() || s_.state == S::STATE_HOLD) return;
  const stages::StageContext ctx{config_, kin_, *offset_, s_.inputs, now, s_.time_in_state(now)};
  stages::StageStep step;
  switch (s_.state) {
    case S::STATE_ACQUIRE: step = stages::acquire(ctx, std::get<AcquireScratch>(s_.scratch)); break;
    case S::STATE_BASE_APPROACH:
      if (s_.run.retreat) {  // a re-approach retreats first, the base still
        if (stages::retreat(ctx, *s_.run.retreat, q_carry_, &step.motion)) s_.run.retreat.reset();
        break;
      }
      step = stages::base_approach(ctx, std::get<BaseApproachScratch>(s_.scratch), s_.run, base_pbvs_, q_carry_,
                                   s_.task, s_.converged_cycles);
      break;
    case S::STATE_ARM_PREPARE: step = stages::arm_prepare(ctx, std::get<ArmPrepareScratch>(s_.scratch), s_.run, q_carry_); break;
    case S::STATE_ARM_SERVO:
      if (config_.mode == ServoMode::OpenLoop)
        step = stages::open_loop_descent(ctx, std::get<ArmServoScratch>(s_.scratch), *s_.run.plan, s_.task);
      else
        step = stages::arm_servo(ctx, std::get<ArmServoScratch>(s_.scratch), *s_.run.plan, arm_pbvs_, s_.task,
                                 s_.converged_cycles);
      break;
    case S::STATE_GRASP: step = stages::grasp(ctx); break;
    case S::STATE_LIFT: step = stages::lift(ctx, std::get<LiftScratch>(s_.scratch)); break;
    default: return;
  }
  static_cast<Motion&>(c) = step.motion;
  if (step.hand_mode) s_.run.hand_mode = *step.hand_mode;
  if (!step.next) return;
  if (s_.state == S::STATE_ARM_SERVO && step.next->to == S::STATE_BASE_APPROACH) {
    // An Approach without progress: re-approach, or FAILED when nothing can be gained.
    step.next = stages::approach_stalled(ctx, *s_.run.plan, s_.run.follow, step.next->reason);
    if (step.next->to == S::STATE_BASE_APPROACH) begin_reapproach(s_.run, kin_, config_, s_.inputs.robot.arm, now);
  }
  if (step.next->to == S::STATE_FAILED)
    fail(step.next->reason, now);
  else
    transition(step.next->to, step.next->reason, now);
}

ServoCycle ServoStateMachine::step(int64_t now, int64_t source_utime) {
  ServoCommands c;
  c.source_utime = source_utime;
  if (s_.teach.pending) {
    run_teach(s_.teach, s_.inputs, config_, &offset_, now);
    if (!s_.teach.pending) {
      s_.transition_reason = s_.teach.result;
      s_.transitioned = true;
    }
  }
  if (s_.running()) {
    ++s_.iteration;
    follow(now);
    if (s_.running()) guard(now);
    run_stage(now, c);
    // A transition to a safe stop or HOLD in this cycle zeroes everything at
    // once; HOLD from BASE_APPROACH turns the head back to the box (hold.hpp).
    if (!s_.running() || s_.state == S::STATE_HOLD) c.stop();
    if (s_.state == S::STATE_HOLD && offset_)
      c.head = stages::hold_head({config_, kin_, *offset_, s_.inputs, now, s_.time_in_state(now)}, s_);
    count_follow(c, now);
  }
  c.send_hand = s_.run.hand_ordered;
  c.hand_mode = s_.run.hand_mode;
  if (!c.finite()) {
    c.stop();
    fail("non-finite command computed (singular configuration?)", now);
  }
  ServoCycle out;
  out.commands = c;
  out.transitioned = s_.transitioned;  // also a transition made by a control message since the last cycle
  s_.transitioned = false;
  out.status = make_status(s_, config_, kin_, c, now);
  return out;
}

}  // namespace vsgrasp::servo
