#include "vsgrasp/servo/servo_state_machine.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpTranslationVector.h>

#include "vsgrasp/common/pose_convert.hpp"
#include "vsgrasp/hand_command_t.hpp"
#include "vsgrasp/robot_model/inverse_kinematics.hpp"
#include "vsgrasp/servo/velocity_saturation.hpp"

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

namespace {
std::string fmt(double v, int prec = 1) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(prec);
  os << v;
  return os.str();
}
vpHomogeneousMatrix tz(double d) { return vpHomogeneousMatrix(0, 0, d, 0, 0, 0); }
// The pose projected on the floor plane: (x, y, 0) and the yaw of its x axis.
vpHomogeneousMatrix planar_pose(const vpHomogeneousMatrix& M) {
  return vpHomogeneousMatrix(M[0][3], M[1][3], 0, 0, 0, std::atan2(M[1][0], M[0][0]));
}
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
// Mean of poses: translations averaged, rotations averaged as quaternions
// (all in the hemisphere of the first).
vpHomogeneousMatrix mean_pose(const std::vector<vpHomogeneousMatrix>& v) {
  vpTranslationVector t(0, 0, 0);
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  Eigen::Vector4d q0 = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) {
    t = t + v[i].getTranslationVector();
    vpQuaternionVector qi(v[i].getRotationMatrix());
    Eigen::Vector4d e(qi.w(), qi.x(), qi.y(), qi.z());
    if (i == 0) q0 = e;
    if (e.dot(q0) < 0) e = -e;
    q += e;
  }
  t = t / static_cast<double>(v.size());
  q.normalize();
  return vpHomogeneousMatrix(t, vpRotationMatrix(vpQuaternionVector(q[1], q[2], q[3], q[0])));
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
  o.weights << 1, 1, 1, 0.3, 0.3, 0.0;
  Eigen::VectorXd seed(5);
  seed << 0.3, -0.3, 0.0, 0.5, 0.0;
  const IkResult r = solve_ik(kin_.gripper(), to_eigen(kin_.bMt().inverse() * bMh), seed, o);
  if (r.position_error > 0.01)
    throw std::invalid_argument("carry_hand is out of the arm's reach (IK " + fmt(r.position_error * 1e3) + " mm)");
  q_carry_ = r.q;
}

ServoStateMachine::~ServoStateMachine() = default;

bool ServoStateMachine::running() const {
  return state_ != S::STATE_IDLE && state_ != S::STATE_DONE && state_ != S::STATE_FAILED &&
         state_ != S::STATE_STOPPED;
}

std::string ServoStateMachine::on_object_pose(const tracked_pose_t& m, int64_t now) {
  std::string why = check_tracked_pose(m, "o");
  if (why.empty() && object_.received && m.source_utime <= object_.source_utime) why = "not newer than the last object pose";
  if (why.empty() && now > 0 && m.source_utime > now + kFutureBound) why = "from the future";
  if (!why.empty()) {
    ++refusals_.object;
    refusals_.last = "OBJECT_POSE refused: " + why;
    return why;
  }
  object_.received = true;
  object_.status = m.status;
  object_.source_utime = m.source_utime;
  object_.reason = m.reason;
  object_.M = m.status == tracked_pose_t::STATUS_TRACKING ? to_vp(m.pose) : vpHomogeneousMatrix();
  return "";
}

std::string ServoStateMachine::on_hand_pose(const tracked_pose_t& m, int64_t now) {
  std::string why = check_tracked_pose(m, "h");
  if (why.empty() && hand_.received && m.source_utime <= hand_.source_utime) why = "not newer than the last hand pose";
  if (why.empty() && now > 0 && m.source_utime > now + kFutureBound) why = "from the future";
  if (!why.empty()) {
    ++refusals_.hand;
    refusals_.last = "HAND_POSE refused: " + why;
    return why;
  }
  hand_.received = true;
  hand_.status = m.status;
  hand_.source_utime = m.source_utime;
  hand_.reason = m.reason;
  hand_.M = m.status == tracked_pose_t::STATUS_TRACKING ? to_vp(m.pose) : vpHomogeneousMatrix();
  return "";
}

std::string ServoStateMachine::on_robot_state(const joint_state_t& m, int64_t now) {
  RobotInput r;
  std::string why = read_joint_state(m, *model_, &r);
  if (why.empty() && now > 0 && m.utime > now + kFutureBound) why = "from the future";
  if (why.empty() && robot_.received && m.utime < robot_.utime) why = "older than the last robot state";
  if (!why.empty()) {
    ++refusals_.robot;
    refusals_.last = "ROBOT_STATE refused: " + why;
    return why;
  }
  robot_ = r;
  return "";
}

std::string ServoStateMachine::on_control(const servo_control_t& m, int64_t now) {
  auto refuse = [&](const std::string& why) {
    ++refusals_.control;
    refusals_.last = "SERVO_CONTROL refused: " + why;
    return why;
  };
  if (!m.mode.empty() && m.mode != "pbvs" && m.mode != "open-loop") return refuse("unknown mode '" + m.mode + "'");
  if (m.override_gain || m.command == servo_control_t::COMMAND_SET_GAIN) {
    try {
      AdaptiveGainParams{m.base_gain[0], m.base_gain[1], m.base_gain[2]}.validate("base gain");
      AdaptiveGainParams{m.arm_gain[0], m.arm_gain[1], m.arm_gain[2]}.validate("arm gain");
    } catch (const std::invalid_argument& e) {
      return refuse(e.what());
    }
  }
  auto apply_settings = [&] {
    if (!m.mode.empty()) config_.mode = m.mode;
    if (m.override_gain || m.command == servo_control_t::COMMAND_SET_GAIN) {
      config_.base_gain = {m.base_gain[0], m.base_gain[1], m.base_gain[2]};
      config_.arm_gain = {m.arm_gain[0], m.arm_gain[1], m.arm_gain[2]};
      base_pbvs_.set_gain(config_.base_gain);
      arm_pbvs_.set_gain(config_.arm_gain);
    }
    config_.base_single_dof = m.base_single_dof;
    base_pbvs_.set_single_dof(m.base_single_dof);
  };
  switch (m.command) {
    case servo_control_t::COMMAND_START:
      if (running()) return refuse("already running (" + std::string(state_name(state_)) + ")");
      apply_settings();
      if (!offset_) {
        fail("no taught grasp (grasp offset file missing): teach first", now, S::STATE_FAILED);
        return "";
      }
      iteration_ = 0;
      acquire_count_ = 0;
      one_look_.reset();
      looks_.clear();
      sweeps_ = 0;
      hand_ordered_ = true;
      hand_mode_ = hand_command_t::MODE_OPEN;
      failure_reason_.clear();
      transition(S::STATE_ACQUIRE, "START (" + config_.mode + ")", now);
      return "";
    case servo_control_t::COMMAND_STOP:
      if (!running()) return refuse("not running");
      failure_reason_ = "stopped by SERVO_CONTROL";
      transition(S::STATE_STOPPED, "SERVO_CONTROL stop", now);
      return "";
    case servo_control_t::COMMAND_ABORT:
      fail("aborted by SERVO_CONTROL", now, S::STATE_FAILED);
      return "";
    case servo_control_t::COMMAND_RESET:
      failure_reason_.clear();
      transition(S::STATE_IDLE, "SERVO_CONTROL reset", now);
      return "";
    case servo_control_t::COMMAND_TEACH:
      if (running()) return refuse("teach only when not running");
      if (!m.teach_file.empty()) {
        const std::string why = teach_file_problem(m.teach_file);
        if (!why.empty()) return refuse(why);
      }
      teach_pending_ = true;
      teach_file_ = m.teach_file.empty() ? config_.grasp_offset_file : teach_path(config_.grasp_offset_file, m.teach_file);
      teach_since_ = now;
      teach_result_ = "teach pending";
      return "";
    case servo_control_t::COMMAND_SET_MODE:
    case servo_control_t::COMMAND_SET_GAIN:
      if (running()) return refuse("settings change only when not running");
      apply_settings();
      return "";
    default:
      return refuse("unknown command " + std::to_string(m.command));
  }
}

void ServoStateMachine::on_clock_restart(int64_t now) {
  object_ = PoseInput{};
  hand_ = PoseInput{};
  robot_ = RobotInput{};
  if (running()) fail("the clock went back: the robot or the simulator restarted", now, S::STATE_FAILED);
}

void ServoStateMachine::transition(State to, const std::string& reason, int64_t now, bool resume) {
  if (to == state_ && reason == transition_reason_) return;
  previous_ = state_;
  state_ = to;
  transition_reason_ = reason;
  state_entry_ = now;
  transitioned_ = true;
  converged_count_ = 0;
  if (resume) return;  // back from HOLD: the state's progress is kept
  if (to == S::STATE_ARM_PREPARE) {
    prepare_phase_ = 0;
    looks_.clear();
    hand_wait_since_ = 0;
  }
  if (to == S::STATE_ARM_SERVO) {
    arm_phase_ = 0;
    descent_since_ = 0;
    best_arm_error_ = INFINITY;
    arm_progress_utime_ = now;
  }
  if (to == S::STATE_LIFT) lift_top_since_ = 0;
}

void ServoStateMachine::fail(const std::string& reason, int64_t now, State to) {
  failure_reason_ = reason;
  transition(to, reason, now);
}

double ServoStateMachine::state_time(int64_t now) const { return static_cast<double>(now - state_entry_) * 1e-6; }

double ServoStateMachine::state_timeout(State s) const {
  switch (s) {
    case S::STATE_ACQUIRE: return config_.acquire_timeout;
    case S::STATE_BASE_APPROACH: return config_.base_timeout;
    case S::STATE_ARM_PREPARE: return config_.prepare_timeout;
    case S::STATE_ARM_SERVO: return config_.arm_timeout;
    case S::STATE_GRASP: return config_.grasp_timeout;
    case S::STATE_LIFT: return config_.lift_timeout;
    default: return INFINITY;
  }
}

std::string ServoStateMachine::pose_problem(const PoseInput& p, const char* what, int64_t now) const {
  if (!p.received) return std::string("no ") + what + " pose yet";
  if (p.status != tracked_pose_t::STATUS_TRACKING)
    return std::string(what) + " " + (p.status == tracked_pose_t::STATUS_LOST ? "LOST" : "INITIALISING") +
           (p.reason.empty() ? "" : ": " + p.reason);
  const double age = static_cast<double>(now - p.source_utime) * 1e-6;
  if (age > config_.stale_bound) return std::string(what) + " pose stale (" + fmt(age * 1e3, 0) + " ms old)";
  return "";
}

std::string ServoStateMachine::needs(State s, int64_t now) const {
  if (!robot_.received) return "no robot state yet";
  const double age = static_cast<double>(now - robot_.utime) * 1e-6;
  if (age > config_.stale_bound) return "robot state stale (" + fmt(age * 1e3, 0) + " ms old)";
  const bool open_loop = config_.mode == "open-loop";
  const bool looked = open_loop && one_look_.has_value();
  const bool need_object = (s == S::STATE_BASE_APPROACH && !looked) || (s == S::STATE_ARM_PREPARE && prepare_phase_ <= 1 && !looked) ||
                           (s == S::STATE_ARM_SERVO && !open_loop && !config_.latch_object);
  const bool need_hand = s == S::STATE_ARM_SERVO && !open_loop;
  if (need_object) {
    const std::string p = pose_problem(object_, "object", now);
    if (!p.empty()) return p;
  }
  if (need_hand) {
    const std::string p = pose_problem(hand_, "hand", now);
    if (!p.empty()) return p;
    const double skew = static_cast<double>(std::abs(object_.source_utime - hand_.source_utime)) * 1e-6;
    if (skew > config_.pair_bound)
      return "hand and object poses come from images " + fmt(skew * 1e3, 0) + " ms apart (bound " +
             fmt(config_.pair_bound * 1e3, 0) + " ms)";
  }
  return "";
}

vpHomogeneousMatrix ServoStateMachine::odom_M_base() const {
  return vpHomogeneousMatrix(robot_.odometry[0], robot_.odometry[1], 0, 0, 0, robot_.odometry[2]);
}

Eigen::Vector2d ServoStateMachine::head_to(const Eigen::Vector2d& target) const {
  Eigen::Vector2d v = config_.head_track_gain * (target - robot_.head);
  return saturate_keep_direction(v, Eigen::Vector2d::Constant(config_.head_max_speed));
}

Eigen::Vector2d ServoStateMachine::head_look_at_object() const {
  const vpHomogeneousMatrix tMo = kin_.tMc(robot_.head) * object_.M;
  return head_look_at(Eigen::Vector3d(tMo[0][3], tMo[1][3], tMo[2][3]));
}

Eigen::Vector2d ServoStateMachine::stage2_head() const {
  // The head keeps the hand and the grasp point in view: it aims at their
  // midpoint (the grasp point from the latched object, or the tracker's).
  // Eye-to-hand, the error does not depend on the camera's pose; a latched
  // object is carried into the moved camera by the nominal head model, which
  // costs about (head motion) x (head calibration error) x (distance): 2 mm
  // for 0.15 rad of motion with 2 deg of error at 0.4 m.
  const vpHomogeneousMatrix tMc = kin_.tMc(robot_.head);
  if (!config_.latch_object && !object_.tracking()) return Eigen::Vector2d::Zero();
  const vpHomogeneousMatrix tMg = tMc * stage2_object() * oMh_sel_;  // the grasp point
  const vpHomogeneousMatrix tMh = hand_.tracking() ? tMc * hand_.M : kin_.tMh(robot_.arm);
  return head_look_at(Eigen::Vector3d(0.5 * (tMg[0][3] + tMh[0][3]), 0.5 * (tMg[1][3] + tMh[1][3]),
                                      0.5 * (tMg[2][3] + tMh[2][3])));
}

vpHomogeneousMatrix ServoStateMachine::stage2_object() const {
  if (!config_.latch_object) return object_.M;
  // Exact while the head is at the latch angles; if it has moved, the nominal
  // head model carries the latched pose into the current camera.
  return kin_.tMc(robot_.head).inverse() * kin_.tMc(head_latched_) * cMo_latched_;
}

Eigen::Vector2d ServoStateMachine::head_look_at_hand_and_object() const {
  const vpHomogeneousMatrix tMc = kin_.tMc(robot_.head);
  const vpHomogeneousMatrix tMo = tMc * object_.M;
  // The hand as tracked, else where the nominal model puts it.
  const vpHomogeneousMatrix tMh = hand_.tracking() ? tMc * hand_.M : kin_.tMh(robot_.arm);
  return head_look_at(Eigen::Vector3d(0.5 * (tMo[0][3] + tMh[0][3]), 0.5 * (tMo[1][3] + tMh[1][3]),
                                      0.5 * (tMo[2][3] + tMh[2][3])));
}

Eigen::Vector2d ServoStateMachine::head_look_at(const Eigen::Vector3d& p) const {
  double err = 0;
  Eigen::Vector2d v = kin_.head_pointing_velocity(robot_.head, p, config_.head_track_gain, &err);
  if (err < config_.head_dead_band) v.setZero();  // the head stays still while the target is near the centre
  return saturate_keep_direction(v, Eigen::Vector2d::Constant(config_.head_max_speed));
}

Eigen::VectorXd ServoStateMachine::joint_move(const Eigen::VectorXd& target) const {
  const Eigen::VectorXd v = config_.prepare_joint_gain * (target - robot_.arm);
  return saturate_keep_direction(v, Eigen::VectorXd::Constant(5, config_.arm_max_speed));
}

void ServoStateMachine::do_teach(int64_t now) {
  const std::string po = pose_problem(object_, "object", now), ph = pose_problem(hand_, "hand", now);
  const double skew = static_cast<double>(std::abs(object_.source_utime - hand_.source_utime)) * 1e-6;
  if (!po.empty() || !ph.empty() || !robot_.received || skew > 1e-3) {
    if (static_cast<double>(now - teach_since_) * 1e-6 > 3.0) {
      teach_pending_ = false;
      teach_result_ = "teach failed: " + (!po.empty() ? po : !ph.empty() ? ph : !robot_.received ? "no robot state" : "hand and object poses not from the same image");
      transition_reason_ = teach_result_;
      transitioned_ = true;
    }
    return;
  }
  GraspOffset g;
  g.oMh_star = object_.M.inverse() * hand_.M;
  g.cMdBox = object_.M;
  g.head_yaw = robot_.head[0];
  g.head_pitch = robot_.head[1];
  g.symmetry_order = offset_ ? offset_->symmetry_order : 0;
  g.arm_taught.assign(robot_.arm.data(), robot_.arm.data() + 5);
  g.taught = "teach mode, image utime " + std::to_string(object_.source_utime);
  teach_pending_ = false;
  try {
    if (teach_file_.empty()) throw std::runtime_error("no teach file given and no grasp_offset_file configured");
    save_grasp_offset(g, teach_file_);
    offset_ = g;
    teach_result_ = "taught oMh* |t| " + fmt(g.oMh_star.getTranslationVector().frobeniusNorm() * 1e3, 1) +
                    " mm, saved to " + teach_file_;
  } catch (const std::exception& e) {
    teach_result_ = std::string("teach failed: ") + e.what();
  }
  transition_reason_ = teach_result_;
  transitioned_ = true;
}

void ServoStateMachine::run_acquire(int64_t now, ServoCommands& c) {
  if (object_.tracking() && pose_problem(object_, "object", now).empty()) {
    if (object_.source_utime != last_counted_utime_) {
      ++acquire_count_;
      last_counted_utime_ = object_.source_utime;
    }
    c.head = head_look_at_object();
    if (acquire_count_ >= config_.acquire_frames) {
      transition(S::STATE_BASE_APPROACH, "object TRACKING for " + std::to_string(acquire_count_) + " frames", now);
      c.head.setZero();
    }
    return;
  }
  acquire_count_ = 0;
  // Search: sweep the head in yaw at the search pitch; after some sweeps, turn the base too.
  if (robot_.head[0] >= config_.search_yaw_max && sweep_dir_ > 0) {
    sweep_dir_ = -1;
    ++sweeps_;
  } else if (robot_.head[0] <= config_.search_yaw_min && sweep_dir_ < 0) {
    sweep_dir_ = 1;
    ++sweeps_;
  }
  c.head[0] = sweep_dir_ * config_.search_head_speed;
  c.head[1] = std::clamp(config_.head_track_gain * (config_.search_pitch - robot_.head[1]), -config_.head_max_speed,
                         config_.head_max_speed);
  if (sweeps_ >= config_.search_sweeps_before_base) c.base[2] = -config_.search_base_wz;
}

void ServoStateMachine::run_base(int64_t now, ServoCommands& c) {
  // The base moves in the plane: both poses are projected on the floor
  // (x, y, yaw of the object's x axis), so that a tilt of the measured or the
  // taught object (a few degrees of tracker error, times its 0.77 m height)
  // does not turn into a position error.
  // The open-loop baseline looks once (5 poses averaged, before the base
  // moves) and then drives on odometry alone; PBVS measures every image.
  if (config_.mode == "open-loop" && !one_look_) {
    if (object_.source_utime != last_look_utime_) {
      looks_.push_back(odom_M_base() * kin_.bMc(robot_.head) * object_.M);
      last_look_utime_ = object_.source_utime;
    }
    if (static_cast<int>(looks_.size()) < config_.open_loop_object_frames) return;
    one_look_ = mean_pose(looks_);
    looks_.clear();
  }
  const vpHomogeneousMatrix bMo = planar_pose(config_.mode == "open-loop" ? odom_M_base().inverse() * *one_look_
                                                                          : kin_.bMc(robot_.head) * object_.M);
  const vpHomogeneousMatrix bMo_taught =
      planar_pose(kin_.bMc(Eigen::Vector2d(offset_->head_yaw, offset_->head_pitch)) * offset_->cMdBox);
  const vpHomogeneousMatrix bMo_des = closest_symmetric_object_pose(bMo_taught, offset_->symmetry_order, bMo);
  const BasePbvsOutput out = base_pbvs_.compute(BasePbvs::base_error(bMo_des, bMo));
  error_ = out.error;
  gain_ = out.gain;
  error_t_ = config_.base_single_dof ? std::abs(out.error[0]) : std::hypot(out.error[0], out.error[1]);
  error_r_ = config_.base_single_dof ? 0.0 : std::abs(out.error[5]);
  c.base = saturate_keep_direction(
      out.velocity, Eigen::Vector3d(config_.base_max_linear, config_.base_max_linear, config_.base_max_angular));
  c.head = config_.mode == "open-loop" ? Eigen::Vector2d::Zero() : head_look_at_object();
  c.arm = joint_move(q_carry_);
  if (error_t_ < config_.base_tolerance_translation && error_r_ < config_.base_tolerance_rotation) {
    if (++converged_count_ >= config_.base_converged_cycles) {
      c.base.setZero();
      transition(S::STATE_ARM_PREPARE,
                 "stage 1 converged: " + fmt(error_t_ * 1e3) + " mm, " + fmt(error_r_ * 180 / M_PI) + " deg", now);
    }
  } else {
    converged_count_ = 0;
  }
}

void ServoStateMachine::run_prepare(int64_t now, ServoCommands& c) {
  const Eigen::Vector2d head_taught(offset_->head_yaw, offset_->head_pitch);
  c.head = head_to(head_taught);
  const bool open_loop = config_.mode == "open-loop";
  if (prepare_phase_ == 0) {  // head to the taught angles
    if ((head_taught - robot_.head).cwiseAbs().maxCoeff() < config_.head_tolerance) prepare_phase_ = 1;
    return;
  }
  if (prepare_phase_ == 1) {  // look at the object (averaged and latched; open loop: the one look) and plan
    if (open_loop && one_look_) {
      looks_.assign(1, kin_.bMt().inverse() * odom_M_base().inverse() * *one_look_);
    } else if (object_.source_utime != last_look_utime_) {
      looks_.push_back(kin_.tMc(robot_.head) * object_.M);
      last_look_utime_ = object_.source_utime;
    }
    if (!(open_loop && one_look_) &&
        static_cast<int>(looks_.size()) < (config_.latch_object ? config_.open_loop_object_frames : 1))
      return;
    const vpHomogeneousMatrix tMo = mean_pose(looks_);
    // The latched object: stage 2 uses this look (the object is static; the
    // head's later motion is carried by the nominal head model), not the
    // tracker's later poses, which the approaching hand occludes and drags
    // (ViSP's edges and KLT points lock onto the hand's outline).
    head_latched_ = robot_.head;
    cMo_latched_ = kin_.tMc(robot_.head).inverse() * tMo;
    const vpHomogeneousMatrix tMh_taught = kin_.tMc(head_taught) * offset_->cMdBox * offset_->oMh_star;
    oMh_sel_ = closest_symmetric_offset(offset_->oMh_star, offset_->symmetry_order, tMo, tMh_taught);
    const KinematicChain& grip = kin_.gripper();
    // Reachability on the nominal model (IK from the taught arm posture when
    // the file has it, first holding the taught yaw, then with the yaw nearly
    // free: the hand's yaw about the vertical is not servoed with 5 DOF). The
    // motion itself follows the Cartesian waypoints below.
    Eigen::VectorXd seed(5);
    seed << 0.3, -0.3, 0.0, 0.5, 0.0;
    if (offset_->arm_taught.size() == 5)
      for (Eigen::Index i = 0; i < 5; ++i) seed[i] = offset_->arm_taught[static_cast<std::size_t>(i)];
    auto solve = [&](const vpHomogeneousMatrix& target, Eigen::VectorXd* q) {
      IkOptions o;
      o.weights << 1, 1, 1, 0.5, 0.5, 0.3;
      const IkResult r1 = solve_ik(grip, to_eigen(target), seed, o);
      o.weights[5] = config_.control_rotation_z ? 0.5 : 0.01;
      const IkResult r2 = solve_ik(grip, to_eigen(target), r1.q, o);
      *q = r2.q;
      return r2.position_error;
    };
    const double e_pre = solve(tMo * oMh_sel_ * tz(config_.approach_height), &q_pre_);
    const double e_grasp = solve(tMo * oMh_sel_, &q_grasp_);
    if (e_pre > 0.01 || e_grasp > 0.01) {
      fail("grasp pose out of reach of the nominal model (IK " + fmt(std::max(e_pre, e_grasp) * 1e3) + " mm)", now,
           S::STATE_FAILED);
      return;
    }
    // Waypoints of the nominal model: first up to the pre-grasp height, short
    // of the object (pulled back towards the torso), then across to the
    // pre-grasp pose, so that the hand and its open fingers (they point
    // forward, 8-10 cm past the palm) never sweep through the object.
    tMh_pre_ = tMo * oMh_sel_ * tz(config_.approach_height);
    tMh_grasp_ = tMo * oMh_sel_;
    tMh_up_ = tMh_pre_;
    const double r = std::hypot(tMh_pre_[0][3], tMh_pre_[1][3]);
    const double back = std::min(config_.approach_back, 0.5 * r);
    tMh_up_[0][3] -= back * tMh_pre_[0][3] / r;
    tMh_up_[1][3] -= back * tMh_pre_[1][3] / r;
    best_waypoint_distance_ = INFINITY;
    waypoint_progress_utime_ = now;
    prepare_phase_ = 2;
    return;
  }
  if (prepare_phase_ == 2) {  // rise
    double dist = 0;
    c.arm = cartesian_move(tMh_up_, &dist);
    c.head = stage2_head();
    // A via point: near enough, or no longer getting nearer (the arm's reach).
    if (dist < best_waypoint_distance_ - 0.002) {
      best_waypoint_distance_ = dist;
      waypoint_progress_utime_ = now;
    }
    if (dist < 0.03 || static_cast<double>(now - waypoint_progress_utime_) * 1e-6 > 1.0) prepare_phase_ = 3;
    return;
  }
  // Phase 3: across to the pre-grasp pose, hand open; the head keeps hand and
  // object in view.
  double dist = 0;
  c.arm = cartesian_move(tMh_pre_, &dist);
  c.head = stage2_head();
  if (dist < config_.cartesian_tolerance) {
    c.arm.setZero();
    if (open_loop) {
      transition(S::STATE_ARM_SERVO, "pre-grasp pose reached (open loop: down to the grasp pose of the one look)", now);
      return;
    }
    if (hand_.tracking() && pose_problem(hand_, "hand", now).empty()) {
      transition(S::STATE_ARM_SERVO, "pre-grasp pose reached, hand TRACKING", now);
      return;
    }
    if (hand_wait_since_ == 0) hand_wait_since_ = now;
    if (static_cast<double>(now - hand_wait_since_) * 1e-6 > 3.0)
      fail("hand not visible at the pre-grasp pose (" + pose_problem(hand_, "hand", now) + ")", now, S::STATE_FAILED);
  }
}

Eigen::VectorXd ServoStateMachine::cartesian_move(const vpHomogeneousMatrix& tMh_target, double* distance) const {
  // Resolved rate on the nominal model: the hand's position error (gain, speed
  // limit) and its tilt error, the yaw about the vertical left free.
  const Eigen::Isometry3d now = kin_.gripper().fk(robot_.arm);
  const Eigen::Matrix<double, 6, 1> e = pose_error(now, to_eigen(tMh_target));
  *distance = e.head<3>().norm();
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = config_.cartesian_gain * e.head<3>();
  if (v.head<3>().norm() > config_.cartesian_speed) v.head<3>() *= config_.cartesian_speed / v.head<3>().norm();
  v.tail<3>() = config_.cartesian_gain * e.tail<3>();
  Eigen::Matrix<double, 6, 1> w;
  w << 1, 1, 1, 0.3, 0.3, 0.0;
  const Eigen::MatrixXd J = w.asDiagonal() * kin_.gripper().jacobian_base(robot_.arm);
  const Eigen::VectorXd qdot = J.completeOrthogonalDecomposition().solve((w.asDiagonal() * v).eval());
  return saturate_keep_direction(qdot, Eigen::VectorXd::Constant(5, config_.arm_max_speed));
}

void ServoStateMachine::run_arm(int64_t now, ServoCommands& c) {
  if (config_.mode == "open-loop") {
    // The baseline: down to the grasp pose computed from the one look, on the
    // nominal model alone (the hand is not tracked).
    c.head = head_to(Eigen::Vector2d(offset_->head_yaw, offset_->head_pitch));
    double dist = 0;
    c.arm = cartesian_move(tMh_grasp_, &dist);
    error_t_ = dist;
    error_r_ = 0;
    if (dist < best_arm_error_ - 0.0005) {
      best_arm_error_ = dist;
      arm_progress_utime_ = now;
    }
    // As a planner's trajectory would: once the motion has ended (reached, or
    // no more progress for stall_time: resting on the object or the table),
    // the hand closes wherever it is. The baseline has no way to know better.
    const bool blocked = static_cast<double>(now - arm_progress_utime_) * 1e-6 > config_.stall_time;
    if (dist < 0.002 || blocked) {
      c.arm.setZero();
      transition(S::STATE_GRASP, "open loop: at the grasp pose of the nominal model", now);
    }
    return;
  }
  c.head = stage2_head();
  const double height = arm_phase_ == 0 ? config_.approach_height : 0.0;
  const vpHomogeneousMatrix hsMh = ArmPbvs::hand_error(stage2_object(), oMh_sel_ * tz(height), hand_.M);
  const ArmPbvsOutput out = arm_pbvs_.compute(hsMh, robot_.arm);
  error_ = out.error;
  gain_ = out.gain;
  error_t_ = out.error.head<3>().norm();
  error_r_ = config_.control_rotation_z ? out.error.tail<3>().norm() : out.error.segment<2>(3).norm();
  c.arm = saturate_keep_direction(out.qdot, Eigen::VectorXd::Constant(5, config_.arm_max_speed));
  const double margin = min_joint_limit_margin(robot_.arm, kin_.arm().lower(), kin_.arm().upper());
  if (margin < config_.joint_danger_margin) {
    c.arm.setZero();
    fail("joint-limit danger: an arm joint is " + fmt(margin * 180 / M_PI, 2) + " deg from its limit", now,
         S::STATE_FAILED);
    return;
  }
  if (arm_phase_ == 0) {
    if (error_t_ < config_.approach_tolerance) {
      arm_phase_ = 1;
      descent_since_ = now;
      best_arm_error_ = INFINITY;
      arm_progress_utime_ = now;
    }
    return;
  }
  // Contact: the palm resting on the object's top stops the descent short of
  // a target that the trackers place a few mm low. The hand is then where the
  // grasp needs it: no progress for stall_time, above the target (h* z > 0),
  // within stall_translation.
  if (error_t_ < best_arm_error_ - 0.0005) {
    best_arm_error_ = error_t_;
    arm_progress_utime_ = now;
  }
  const bool blocked = static_cast<double>(now - arm_progress_utime_) * 1e-6 > config_.stall_time &&
                       error_t_ < config_.stall_translation && out.error[2] > 0 &&
                       error_r_ < config_.settle_rotation;
  if (blocked) {
    c.arm.setZero();
    transition(S::STATE_GRASP,
               "stage 2 blocked on the object's top: " + fmt(error_t_ * 1e3, 2) + " mm, " +
                   fmt(error_r_ * 180 / M_PI, 2) + " deg",
               now);
    return;
  }
  const bool tight = error_t_ < config_.arm_tolerance_translation && error_r_ < config_.arm_tolerance_rotation;
  const bool settled = static_cast<double>(now - descent_since_) * 1e-6 > config_.settle_time &&
                       error_t_ < config_.settle_translation && error_r_ < config_.settle_rotation;
  if (tight || settled) {
    if (++converged_count_ >= config_.arm_converged_cycles) {
      c.arm.setZero();
      transition(S::STATE_GRASP,
                 std::string(tight ? "stage 2 converged: " : "stage 2 settled: ") + fmt(error_t_ * 1e3, 2) + " mm, " +
                     fmt(error_r_ * 180 / M_PI, 2) + " deg",
                 now);
    }
  } else {
    converged_count_ = 0;
  }
}

void ServoStateMachine::run_grasp(int64_t now, ServoCommands& c) {
  hand_mode_ = hand_command_t::MODE_CLOSE;
  if (state_time(now) < config_.grasp_close_time) return;
  if (robot_.hand < config_.hand_closed_empty) {
    fail("hand closed on nothing (RHand " + fmt(robot_.hand, 3) + ")", now, S::STATE_FAILED);
    return;
  }
  lift_z0_ = kin_.tMh(robot_.arm)[2][3];
  transition(S::STATE_LIFT, "hand closed on the object (RHand " + fmt(robot_.hand, 3) + ")", now);
}

void ServoStateMachine::run_lift(int64_t now, ServoCommands& c) {
  const double lifted = kin_.tMh(robot_.arm)[2][3] - lift_z0_;
  if (robot_.hand < config_.hand_closed_empty) {
    fail("the object slipped out of the hand while lifting (RHand " + fmt(robot_.hand, 3) + ")", now,
         S::STATE_FAILED);
    return;
  }
  if (lifted < config_.lift_height && lift_top_since_ == 0) {
    Eigen::Matrix<double, 6, 1> v;
    v << 0, 0, config_.lift_speed, 0, 0, 0;
    const Eigen::MatrixXd J = kin_.gripper().jacobian_base(robot_.arm);
    c.arm = saturate_keep_direction(J.completeOrthogonalDecomposition().solve(v),
                                    Eigen::VectorXd::Constant(5, config_.arm_max_speed));
    return;
  }
  if (lift_top_since_ == 0) lift_top_since_ = now;
  if (static_cast<double>(now - lift_top_since_) * 1e-6 >= config_.lift_hold)
    transition(S::STATE_DONE, "lifted " + fmt(lifted * 1e3, 0) + " mm and held " + fmt(config_.lift_hold) + " s", now);
}

ServoCycle ServoStateMachine::step(int64_t now, int64_t source_utime) {
  last_now_ = now;
  ServoCommands c;
  c.source_utime = source_utime;
  if (teach_pending_) do_teach(now);

  if (running()) {
    ++iteration_;
    if (state_ == S::STATE_HOLD) {
      const std::string why = needs(resume_, now);
      const double held = static_cast<double>(now - hold_since_) * 1e-6;
      if (why.empty()) {
        const int64_t entry = state_entry_;
        const int64_t resumed_entry = state_entry_at_hold_ + (now - hold_since_);
        transition(resume_, "inputs back after " + fmt(held, 2) + " s in HOLD", now, true);
        state_entry_ = resumed_entry;  // time in HOLD does not count against the state's time-out
        (void)entry;
      } else if (held > config_.hold_timeout) {
        fail("gave up after " + fmt(held, 1) + " s in HOLD: " + why, now, S::STATE_FAILED);
      } else if (why != hold_reason_) {
        hold_reason_ = why;
        transition_reason_ = "HOLD: " + why;
      }
    } else {
      const std::string why = needs(state_, now);
      if (!why.empty()) {
        resume_ = state_;
        state_entry_at_hold_ = state_entry_;
        hold_since_ = now;
        hold_reason_ = why;
        transition(S::STATE_HOLD, why, now);
      } else if (state_time(now) > state_timeout(state_)) {
        fail(std::string("time-out in ") + state_name(state_) + " after " + fmt(state_time(now), 1) + " s", now,
             S::STATE_FAILED);
      }
    }
    switch (state_) {
      case S::STATE_ACQUIRE: run_acquire(now, c); break;
      case S::STATE_BASE_APPROACH: run_base(now, c); break;
      case S::STATE_ARM_PREPARE: run_prepare(now, c); break;
      case S::STATE_ARM_SERVO: run_arm(now, c); break;
      case S::STATE_GRASP: run_grasp(now, c); break;
      case S::STATE_LIFT: run_lift(now, c); break;
      default: break;  // HOLD and the safe stops: zero velocity
    }
    // A transition to a safe stop or HOLD in this cycle zeroes everything at once.
    if (!running() || state_ == S::STATE_HOLD) {
      c.arm.setZero();
      c.head.setZero();
      c.base.setZero();
    }
  }
  c.send_hand = hand_ordered_;
  c.hand_mode = hand_mode_;
  if (!c.arm.allFinite() || !c.head.allFinite() || !c.base.allFinite()) {
    c.arm.setZero();
    c.head.setZero();
    c.base.setZero();
    fail("non-finite command computed (singular configuration?)", now, S::STATE_FAILED);
  }

  ServoCycle out;
  out.commands = c;
  out.transitioned = transitioned_;  // also a transition made by a control message since the last cycle
  transitioned_ = false;
  servo_status_t& s = out.status;
  s.utime = now;
  s.source_utime = source_utime;
  s.iteration = iteration_;
  s.state = state_;
  s.state_name = state_name(state_);
  s.previous_state = previous_;
  s.transition_reason = transition_reason_;
  s.stage = state_ == S::STATE_BASE_APPROACH ? S::STAGE_BASE
            : (state_ == S::STATE_ARM_SERVO || state_ == S::STATE_ARM_PREPARE) ? S::STAGE_ARM
                                                                               : S::STAGE_NONE;
  if (state_ == S::STATE_HOLD)
    s.stage = resume_ == S::STATE_BASE_APPROACH ? S::STAGE_BASE
              : (resume_ == S::STATE_ARM_SERVO || resume_ == S::STATE_ARM_PREPARE) ? S::STAGE_ARM
                                                                                   : S::STAGE_NONE;
  s.mode = config_.mode;
  for (int i = 0; i < 6; ++i) s.error[i] = error_[i];
  s.error_translation = error_t_;
  s.error_rotation = error_r_;
  s.gain = gain_;
  s.time_in_state = state_time(now);
  for (std::size_t i = 0; i < kArmJoints.size(); ++i) {
    s.command_name.push_back(kArmJoints[i]);
    s.command_velocity.push_back(c.arm[static_cast<Eigen::Index>(i)]);
  }
  for (std::size_t i = 0; i < kHeadJoints.size(); ++i) {
    s.command_name.push_back(kHeadJoints[i]);
    s.command_velocity.push_back(c.head[static_cast<Eigen::Index>(i)]);
  }
  const char* base_names[3] = {"base_vx", "base_vy", "base_wz"};
  for (int i = 0; i < 3; ++i) {
    s.command_name.push_back(base_names[i]);
    s.command_velocity.push_back(c.base[i]);
  }
  s.ncommand = static_cast<int32_t>(s.command_name.size());
  s.min_joint_limit_margin =
      robot_.received ? min_joint_limit_margin(robot_.arm, kin_.arm().lower(), kin_.arm().upper()) : 0.0;
  s.failure_reason = failure_reason_;
  return out;
}

}  // namespace vsgrasp::servo
