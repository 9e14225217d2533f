// vsgrasp-teach-grasp: makes models/grasp_offset.yaml in the simulator, the
// way a user teaches the real robot: the hand is placed at the grasp pose
// (here by resetting the simulator with the arm at that posture: the top
// grasp of the box, solved by IK on the nominal model, with no calibration
// error), the trackers measure cMo and cMh, and the servo's teach mode
// records oMh* = cMo^-1 cMh, cMdBox = cMo and the head and arm joints.
//
// Needs vsgrasp-sim, both trackers and vsgrasp-servo running on the same LCM
// URL (procman.cfg's script "teach" starts them and runs this).
#include <chrono>
#include <cmath>
#include <functional>
#include <filesystem>
#include <thread>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/grasp_offset/grasp_offset.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/robot_model/inverse_kinematics.hpp"
#include "vsgrasp/servo/nominal_kinematics.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_scenario/scenario.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

using namespace vsgrasp;
using namespace vsgrasp::servo;

int main(int argc, char** argv) {
  CLI::App app{"vsgrasp-teach-grasp: teach the grasp (oMh*, cMdBox) in the simulator"};
  CommonOptions common;
  add_common_options(app, common);
  std::string out = "grasp_offset.yaml";
  std::string model_path = models_dir() + "/pepper.urdf";
  double ahead = 0.26, right = 0.20, head_yaw = NAN, head_pitch = NAN, aim_below = 0.02, timeout = 120;
  app.add_option("--out", out,
                 "file name the servo writes, beside its own --grasp-offset file (a bare name: the servo refuses paths)")
      ->capture_default_str();
  app.add_option("--model", model_path, "nominal robot model")->capture_default_str();
  app.add_option("--box-ahead", ahead, "box centre ahead of the torso (m)")->capture_default_str();
  app.add_option("--box-right", right, "box centre right of the torso (m)")->capture_default_str();
  app.add_option("--head-yaw", head_yaw, "head yaw at the teach (rad; default: aimed at the box)");
  app.add_option("--head-pitch", head_pitch, "head pitch at the teach (rad; default: aimed at the box)");
  app.add_option("--aim-below", aim_below, "aim the camera this far below the box centre (m): the hand covers its top")
      ->capture_default_str();
  app.add_option("--timeout", timeout, "wall seconds to wait for the trackers and the servo")->capture_default_str();
  if (int rc = parse_command_line(app, argc, argv, common, "vsgrasp-teach-grasp"); rc >= 0) return rc;
  if (const std::string why = teach_file_problem(out); !why.empty()) {
    log_error("--out: ", why, " (the servo writes only beside its own grasp-offset file)");
    return 2;
  }

  std::shared_ptr<const RobotModel> model;
  try {
    model = RobotModel::load(model_path);
  } catch (const std::exception& e) {
    log_error(e.what());
    return 2;
  }
  const NominalKinematics kin(model);
  const sim::Scenario lab;  // the default lab: box on the table at (box_x, box_y)
  const double table_top = lab.table_height, box_h = lab.box_size[2];
  // The robot stands so that the box is `ahead` and `right` of its torso.
  const double robot_x = lab.box_x - ahead, robot_y = lab.box_y + right;
  // Top grasp: the grasp frame at the centre of the box's top face, hand level.
  const vpHomogeneousMatrix bMt = kin.bMt();
  const vpHomogeneousMatrix bMh_target(ahead, -right, table_top + box_h, 0, 0, 0);
  IkOptions o;
  o.weights << 1, 1, 1, 0.3, 0.3, 0.0;  // yaw free: the box is turned to match the hand
  Eigen::VectorXd q0(5);
  q0 << 0.3, -0.3, 0.0, 0.5, 0.0;
  const IkResult ik = solve_ik(kin.gripper(), to_eigen(bMt.inverse() * bMh_target), q0, o);
  if (ik.position_error > 1e-3) {
    log_error("the grasp pose is out of reach (IK error ", ik.position_error * 1e3, " mm): move --box-ahead/--box-right");
    return 1;
  }
  const vpHomogeneousMatrix tMh = kin.tMh(ik.q);
  const double yaw = std::atan2(tMh[1][0], tMh[0][0]);
  // The head aims at the box (below its centre: the hand hides the top), so
  // that stage 2 sees the hand and most of the box.
  if (!std::isfinite(head_yaw) || !std::isfinite(head_pitch)) {
    const vpHomogeneousMatrix tMb = bMt.inverse() * vpHomogeneousMatrix(ahead, -right, table_top + box_h / 2 - aim_below, 0, 0, 0);
    Eigen::Vector2d q(0, 0);
    for (int i = 0; i < 200; ++i) q += 0.05 * kin.head_pointing_velocity(q, Eigen::Vector3d(tMb[0][3], tMb[1][3], tMb[2][3]), 1.0);
    if (!std::isfinite(head_yaw)) head_yaw = q[0];
    if (!std::isfinite(head_pitch)) head_pitch = q[1];
  }

  sim_control_t reset{};
  reset.command = sim_control_t::COMMAND_RESET;
  reset.seed = 1;
  reset.scenario = sim::unset_scenario_message(false);
  reset.scenario.robot_xy_yaw[0] = robot_x;
  reset.scenario.robot_xy_yaw[1] = robot_y;
  reset.scenario.robot_xy_yaw[2] = 0;
  reset.scenario.box_xy_yaw[0] = lab.box_x;
  reset.scenario.box_xy_yaw[1] = lab.box_y;
  reset.scenario.box_xy_yaw[2] = yaw;
  reset.scenario.calibration_sigma = 0;  // the teach sees the nominal robot
  reset.scenario.encoder_noise = 0;
  for (std::size_t i = 0; i < kArmJoints.size(); ++i) {
    reset.scenario.start_joint_name.push_back(kArmJoints[i]);
    reset.scenario.start_joint_position.push_back(ik.q[static_cast<Eigen::Index>(i)]);
  }
  reset.scenario.start_joint_name.insert(reset.scenario.start_joint_name.end(), {"HeadYaw", "HeadPitch", "RHand"});
  reset.scenario.start_joint_position.insert(reset.scenario.start_joint_position.end(), {head_yaw, head_pitch, 1.0});
  reset.scenario.num_start_joints = static_cast<int32_t>(reset.scenario.start_joint_name.size());

  auto node = open_lcm_node(common.lcm_url);
  if (!node) return 2;
  int64_t object_ok = 0, hand_ok = 0, reset_seen_after = 0;
  int both = 0;
  std::string result;
  node->subscribe<tracked_pose_t>("OBJECT_POSE", [&](const tracked_pose_t& m, const MessageInfo&) {
    if (m.status == tracked_pose_t::STATUS_TRACKING && m.source_utime > reset_seen_after) object_ok = m.source_utime;
    if (object_ok && object_ok == hand_ok) ++both;
  });
  node->subscribe<tracked_pose_t>("HAND_POSE", [&](const tracked_pose_t& m, const MessageInfo&) {
    if (m.status == tracked_pose_t::STATUS_TRACKING && m.source_utime > reset_seen_after) hand_ok = m.source_utime;
    if (hand_ok && object_ok == hand_ok) ++both;
  });
  int64_t last_status_utime = 0;
  node->subscribe<servo_status_t>("SERVO_STATUS", [&](const servo_status_t& m, const MessageInfo&) {
    last_status_utime = m.utime;
    if (m.transition_reason.rfind("taught", 0) == 0 || m.transition_reason.rfind("teach failed", 0) == 0)
      result = m.transition_reason;
  });

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  auto spin_until = [&](const std::function<bool()>& done) {
    while (!done() && !shutdown_requested() && std::chrono::steady_clock::now() < deadline) node->handle(0.05);
    return done();
  };
  if (!spin_until([&] { return last_status_utime > 0; })) {
    log_error("no SERVO_STATUS: is vsgrasp-servo running on ", node->url(), "?");
    return 1;
  }
  servo_control_t idle{};
  idle.command = servo_control_t::COMMAND_RESET;
  node->publish("SERVO_CONTROL", idle);
  node->publish("SIM_CONTROL", reset);
  reset_seen_after = last_status_utime;  // poses of images before the reset do not count
  log_info("robot at (", robot_x, ", ", robot_y, "), box ", ahead, " m ahead and ", right,
           " m right of the torso, arm at the top grasp; waiting for both trackers");
  // The box settles and the trackers lock on: ask for 10 frames with both poses.
  both = 0;
  if (!spin_until([&] { return both >= 10; })) {
    log_error("the trackers did not both track the hand and the box (object ", object_ok ? "ok" : "never", ", hand ",
              hand_ok ? "ok" : "never", ")");
    return 1;
  }
  servo_control_t teach{};
  teach.command = servo_control_t::COMMAND_TEACH;
  teach.teach_file = out;
  node->publish("SERVO_CONTROL", teach);
  if (!spin_until([&] { return !result.empty(); })) {
    log_error("the servo did not answer the teach order");
    return 1;
  }
  log_info(result);
  return result.rfind("taught", 0) == 0 ? 0 : 1;
}
