// vsgrasp-naoqi-bridge against a real ROS master (Debian's rosmaster, started
// here on a private port): the safety rules seen from naoqi_driver's side of
// ROS (this test plays naoqi_driver), and a whole PBVS grasp through ROS:
// vsgrasp-sim -- test-almotion-fixture (naoqi_driver's topics, ALMotion's
// behaviour; a TEST FIXTURE) -- ROS -- the bridge -- trackers and servo on an
// LCM URL of their own.
#include <gtest/gtest.h>
#include <geometry_msgs/Twist.h>
#include <naoqi_bridge_msgs/JointAnglesWithSpeed.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "support/test_support.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/base_command_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/joint_command_t.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_scenario/scenario.hpp"
#include "vsgrasp/sim_status_t.hpp"

using namespace std::chrono_literals;
using vsgrasp::test::binary_path;
using vsgrasp::test::Subprocess;

namespace {

using SteadyClock = std::chrono::steady_clock;
double since(SteadyClock::time_point t0) { return std::chrono::duration<double>(SteadyClock::now() - t0).count(); }

// rosmaster --core on a claimed port; this process becomes a ROS node of it.
struct RosMaster {
  int port = vsgrasp::test::claim_test_port();
  std::string uri = "http://127.0.0.1:" + std::to_string(port);
  Subprocess process;
  std::vector<std::string> env() const { return {"ROS_MASTER_URI=" + uri, "ROS_IP=127.0.0.1"}; }
  bool start() {
    process.start({"/usr/bin/rosmaster", "--core", "-p", std::to_string(port)}, env());
    setenv("ROS_IP", "127.0.0.1", 1);
    ros::init(ros::M_string{{"__master", uri}}, "naoqi_contract_test",
              ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
    const auto t0 = SteadyClock::now();
    while (!ros::master::check()) {  // readiness: the master answers
      if (since(t0) > 20 || !process.running()) return false;
      std::this_thread::sleep_for(50ms);
    }
    return true;
  }
};

}  // namespace

// This test is naoqi_driver: it publishes /joint_states and an image, and
// reads /joint_angles and /cmd_vel; it is also the servo (LCM commands).
TEST(NaoqiContract, SafetySeenFromNaoqiDriversSide) {
  for (const char* b : {"vsgrasp-naoqi-bridge"}) ASSERT_EQ(access(binary_path(b).c_str(), X_OK), 0) << b;
  RosMaster master;
  ASSERT_TRUE(master.start()) << master.process.output();
  const std::string url = vsgrasp::test::private_lcm_url();
  Subprocess bridge({binary_path("vsgrasp-naoqi-bridge"), "--lcm-url", url}, master.env());
  ASSERT_TRUE(bridge.wait_for_output("naoqi bridge: ROS master", 20s)) << bridge.output();

  ros::NodeHandle nh;
  ros::Publisher states = nh.advertise<sensor_msgs::JointState>("/joint_states", 10);
  ros::Publisher images = nh.advertise<sensor_msgs::Image>("/naoqi_driver/camera/bottom/image_raw", 2);
  struct Stamped {
    double t;
    geometry_msgs::Twist twist;
  };
  struct StampedAngles {
    double t;
    naoqi_bridge_msgs::JointAnglesWithSpeed m;
  };
  std::vector<Stamped> twists;
  std::vector<StampedAngles> angles;
  const auto t0 = SteadyClock::now();
  ros::Subscriber s1 = nh.subscribe<geometry_msgs::Twist>(
      "/cmd_vel", 50, [&](const geometry_msgs::Twist::ConstPtr& m) { twists.push_back({since(t0), *m}); },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::Subscriber s2 = nh.subscribe<naoqi_bridge_msgs::JointAnglesWithSpeed>(
      "/joint_angles", 200,
      [&](const naoqi_bridge_msgs::JointAnglesWithSpeed::ConstPtr& m) { angles.push_back({since(t0), *m}); },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  vsgrasp::LcmNode lcm(url);
  std::vector<std::pair<double, vsgrasp::image_t>> lcm_images;
  lcm.subscribe<vsgrasp::image_t>("CAMERA_BOTTOM", [&](const vsgrasp::image_t& m, const vsgrasp::MessageInfo&) {
    lcm_images.push_back({since(t0), m});
  });

  const std::vector<std::string> names = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw",
                                          "RHand", "HeadYaw", "HeadPitch", "LShoulderPitch", "HipRoll"};
  bool publish_states = true, send_commands = false;
  double last_command = -1, last_state = -1;
  // One loop: 100 Hz joint states, 20 Hz commands, ROS and LCM dispatch.
  auto run_for = [&](double seconds, const std::function<bool()>& until = nullptr) {
    const double end = since(t0) + seconds;
    int k = 0;
    while (since(t0) < end) {
      if (publish_states) {
        sensor_msgs::JointState j;
        j.header.stamp = ros::Time::now();
        j.name = names;
        j.position = {0.3, -0.3, 0.3, 0.5, 0.3, 0.6, 0.0, 0.0, 1.0, 0.0};
        j.velocity.assign(names.size(), std::nan(""));  // as naoqi_driver without ALMemory values
        states.publish(j);
        last_state = since(t0);
      }
      if (send_commands && k % 5 == 0) {
        const int64_t now = vsgrasp::wall_utime();
        vsgrasp::joint_command_t arm{};
        arm.utime = arm.source_utime = now;
        arm.name = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"};
        arm.num_joints = 5;
        arm.velocity = {0.2, 0, 0, 0, 0};
        lcm.publish("ARM_COMMAND", arm);
        vsgrasp::base_command_t b{};
        b.utime = b.source_utime = now;
        b.vx = 0.1;
        lcm.publish("BASE_COMMAND", b);
        last_command = since(t0);
      }
      ++k;
      ros::spinOnce();
      lcm.handle(0.01);
      if (until && until()) return true;
    }
    return false;
  };
  // Readiness: the bridge is connected both ways.
  const auto ready0 = SteadyClock::now();
  while (states.getNumSubscribers() == 0 || s1.getNumPublishers() == 0 || s2.getNumPublishers() == 0) {
    ASSERT_LT(since(ready0), 20.0) << bridge.output();
    run_for(0.05);
  }
  auto moving = [&](const Stamped& s) { return s.twist.linear.x != 0; };

  // Disarmed: nothing moves.
  send_commands = true;
  run_for(0.5);
  EXPECT_TRUE(std::none_of(twists.begin(), twists.end(), moving));
  EXPECT_TRUE(angles.empty());

  // Armed by a person (SIGUSR1): the commands go out.
  bridge.signal(SIGUSR1);
  ASSERT_TRUE(bridge.wait_for_output("ARMED", 5s)) << bridge.output();
  ASSERT_TRUE(run_for(2.0, [&] { return !twists.empty() && moving(twists.back()) && !angles.empty(); })) << bridge.output();
  run_for(0.5);
  ASSERT_FALSE(angles.empty());
  const auto& a = angles.back().m;
  ASSERT_EQ(a.joint_names.size(), 1u);  // the one moving joint at its own speed
  EXPECT_EQ(a.joint_names[0], "RShoulderPitch");
  EXPECT_NEAR(a.speed, 0.2 / 7.33998, 1e-5);
  EXPECT_NEAR(a.joint_angles[0], 0.3 + 0.2 * 0.15, 1e-5);
  EXPECT_EQ(a.relative, 0);

  // The commands stop: the watchdog sends the zero Twist and the arm's hold.
  send_commands = false;
  const double stopped = last_command;
  const std::size_t nt = twists.size(), na = angles.size();
  run_for(0.6);
  double base_stop = -1, arm_stop = -1;
  for (std::size_t i = nt; i < twists.size(); ++i)
    if (!moving(twists[i]) && base_stop < 0) base_stop = twists[i].t - stopped;
  for (std::size_t i = na; i < angles.size(); ++i)
    if (std::abs(angles[i].m.speed - 0.2f) < 1e-6 && arm_stop < 0) arm_stop = angles[i].t - stopped;
  std::printf("stop after the last command: base %.0f ms, arm %.0f ms\n", base_stop * 1e3, arm_stop * 1e3);
  EXPECT_GE(base_stop, 0.15);
  EXPECT_LT(base_stop, 0.25);
  EXPECT_GE(arm_stop, 0.15);
  EXPECT_LT(arm_stop, 0.25);

  // Stale joint states: commands continue, /joint_states stops: zero Twist, then refusals.
  send_commands = true;
  ASSERT_TRUE(run_for(1.0, [&] { return moving(twists.back()); }));
  publish_states = false;
  const double states_stopped = last_state;
  const std::size_t nt2 = twists.size();
  run_for(0.8);
  std::size_t zero = nt2;  // commands sent before the states went stale may still arrive first
  while (zero < twists.size() && moving(twists[zero])) ++zero;
  ASSERT_LT(zero, twists.size()) << "no zero Twist on stale joint states\n" << bridge.output();
  EXPECT_LT(twists[zero].t - states_stopped, 0.25 + 0.1);
  for (std::size_t i = zero; i < twists.size(); ++i) EXPECT_FALSE(moving(twists[i])) << "moved on stale joint states";
  send_commands = false;
  publish_states = true;

  // An encoding naoqi_driver's depth camera uses is refused; rgb8 passes, stamped at the header.
  sensor_msgs::Image depth;
  depth.header.stamp = ros::Time::now();
  depth.width = 4;
  depth.height = 2;
  depth.encoding = "16UC1";
  depth.step = 8;
  depth.data.assign(16, 0);
  images.publish(depth);
  ASSERT_TRUE(bridge.wait_for_output("16UC1", 5s)) << bridge.output();
  sensor_msgs::Image rgb = depth;
  rgb.header.stamp = ros::Time::now();
  rgb.encoding = "rgb8";
  rgb.step = 12;
  rgb.data.assign(24, 0);
  for (int i = 0; i < 24; ++i) rgb.data[i] = static_cast<uint8_t>(i);
  const auto img0 = SteadyClock::now();
  while (images.getNumSubscribers() == 0 && since(img0) < 5) run_for(0.05);
  images.publish(rgb);
  ASSERT_TRUE(run_for(3.0, [&] { return !lcm_images.empty(); }));
  ASSERT_EQ(lcm_images.size(), 1u);  // the depth image never came out
  const vsgrasp::image_t& out = lcm_images[0].second;
  EXPECT_EQ(out.pixelformat, vsgrasp::image_t::PIXEL_FORMAT_RGB);
  EXPECT_EQ(out.utime, static_cast<int64_t>(rgb.header.stamp.sec) * 1000000 + rgb.header.stamp.nsec / 1000);
  EXPECT_EQ(out.data, rgb.data);

  // On exit the refusals are reported.
  bridge.signal(SIGINT);
  EXPECT_EQ(bridge.wait(10s), 0) << bridge.output();
  const std::string log = bridge.output();
  EXPECT_NE(log.find("exit: "), std::string::npos) << log;
  EXPECT_NE(log.find("ARM_COMMAND disarmed"), std::string::npos) << log;
  EXPECT_NE(log.find("joint states stale"), std::string::npos) << log;
  EXPECT_NE(log.find("image refused"), std::string::npos) << log;
}

// The full loop through ROS: a PBVS grasp must succeed by the simulator's verdict.
// The simulator runs in real time (the fixture is ALMotion, paced on the wall
// clock), so the trackers and the servo must keep up with 15 fps: sanitized,
// they do not (the simulator reached a real-time factor of 0.30 and the servo
// timed out in ACQUIRE, both trackers starved). The bridge's code is still run
// sanitized by SafetySeenFromNaoqiDriversSide and the rosbag test.
// Below this real-time factor of the simulator a failed grasp is skipped as
// "too loaded" (on a quiet 2-core machine the factor is 1.00).
constexpr double kMinRealTimeFactor = 0.6;

TEST(NaoqiContract, PbvsGraspThroughRos) {
  if (VSGRASP_TEST_SANITIZED) GTEST_SKIP() << "a real-time grasp: sanitized processes cannot keep up with 15 fps";
  for (const char* b : {"vsgrasp-naoqi-bridge", "test-almotion-fixture", "vsgrasp-sim", "vsgrasp-hand-tracker",
                        "vsgrasp-object-tracker", "vsgrasp-servo"})
    ASSERT_EQ(access(binary_path(b).c_str(), X_OK), 0) << b << " not built";
  RosMaster master;
  ASSERT_TRUE(master.start()) << master.process.output();
  const std::string robot_url = vsgrasp::test::private_lcm_url();  // the simulator and the fixture
  const std::string url = vsgrasp::test::private_lcm_url();        // bridge, trackers, servo
  const auto env = master.env();
  Subprocess sim({binary_path("vsgrasp-sim"), "--realtime", "--lcm-url", robot_url}, env);
  Subprocess fixture({binary_path("test-almotion-fixture"), "--lcm-url", robot_url}, env);
  ASSERT_TRUE(fixture.wait_for_output("fixture ready", 20s)) << fixture.output();
  Subprocess bridge({binary_path("vsgrasp-naoqi-bridge"), "--lcm-url", url, "--sim-time", "--armed"}, env);
  ASSERT_TRUE(bridge.wait_for_output("naoqi bridge: ROS master", 20s)) << bridge.output();
  Subprocess hand({binary_path("vsgrasp-hand-tracker"), "--lcm-url", url, "--sim-time"});
  Subprocess object({binary_path("vsgrasp-object-tracker"), "--lcm-url", url, "--sim-time"});
  Subprocess servo({binary_path("vsgrasp-servo"), "--lcm-url", url, "--sim-time"});
  ASSERT_TRUE(servo.wait_for_output("mode pbvs", 30s)) << servo.output();

  vsgrasp::LcmNode robot(robot_url), node(url);
  vsgrasp::sim_status_t sim_status{};
  bool have_sim = false;
  bool started = false;
  double min_rtf = INFINITY;  // the simulator's lowest real-time factor during the grasp
  robot.subscribe<vsgrasp::sim_status_t>("SIM_STATUS", [&](const vsgrasp::sim_status_t& m, const vsgrasp::MessageInfo&) {
    sim_status = m;
    have_sim = true;
    if (started) min_rtf = std::min(min_rtf, m.real_time_factor);
  });
  vsgrasp::servo_status_t servo_status{};
  uint64_t servo_count = 0, robot_states = 0;
  node.subscribe<vsgrasp::servo_status_t>("SERVO_STATUS", [&](const vsgrasp::servo_status_t& m, const vsgrasp::MessageInfo&) {
    servo_status = m;
    ++servo_count;
  });
  node.subscribe<vsgrasp::joint_state_t>("ROBOT_STATE", [&](const vsgrasp::joint_state_t&, const vsgrasp::MessageInfo&) {
    ++robot_states;
  });
  auto wait = [&](const std::function<bool()>& done, double seconds) {
    const auto t0 = SteadyClock::now();
    while (!done()) {
      if (since(t0) > seconds) return false;
      robot.handle(0.01);
      node.handle(0.01);
    }
    return true;
  };
  // The simulator is up and its state comes out of the bridge (through ROS).
  ASSERT_TRUE(wait([&] { return have_sim && robot_states > 10; }, 60)) << sim.output() << bridge.output();
  auto control = [&](int8_t command) {
    vsgrasp::servo_control_t c{};
    c.utime = sim_status.utime;
    c.command = command;
    c.mode = command == vsgrasp::servo_control_t::COMMAND_START ? "pbvs" : "";
    node.publish("SERVO_CONTROL", c);
  };
  control(vsgrasp::servo_control_t::COMMAND_RESET);
  vsgrasp::sim_control_t reset{};
  reset.utime = sim_status.utime;
  reset.command = vsgrasp::sim_control_t::COMMAND_RESET;
  reset.seed = 3;
  reset.scenario = vsgrasp::sim::unset_scenario_message(true);
  const int64_t episode = sim_status.episode;
  robot.publish("SIM_CONTROL", reset);
  ASSERT_TRUE(wait([&] { return sim_status.episode > episode && sim_status.frame >= 3; }, 30)) << sim.output();
  const uint64_t before = servo_count;
  control(vsgrasp::servo_control_t::COMMAND_RESET);
  ASSERT_TRUE(wait([&] { return servo_count > before && servo_status.state == vsgrasp::servo_status_t::STATE_IDLE; }, 10));
  control(vsgrasp::servo_control_t::COMMAND_START);
  started = true;
  const auto t0 = SteadyClock::now();
  const bool done = wait(
      [&] {
        return sim_status.grasp_outcome == vsgrasp::sim_status_t::OUTCOME_SUCCESS ||
               servo_status.state == vsgrasp::servo_status_t::STATE_FAILED ||
               !sim.running() || !bridge.running() || !fixture.running();
      },
      180);
  const std::string tail = servo.output().substr(servo.output().size() > 4000 ? servo.output().size() - 4000 : 0);
  // The ALMotion fixture and the bridge's watchdogs run on the wall clock. On
  // a machine so loaded that the simulator falls far behind real time (a
  // parallel campaign on the same cores gave 0.17), the run is not the real
  // time loop this test is about: it is skipped with the figure, not passed.
  if (min_rtf < kMinRealTimeFactor && sim_status.grasp_outcome != vsgrasp::sim_status_t::OUTCOME_SUCCESS)
    GTEST_SKIP() << "the simulator fell behind real time (factor down to " << min_rtf << " < "
                 << kMinRealTimeFactor << "): the machine is too loaded for a real-time grasp; servo "
                 << servo_status.state_name << ": " << servo_status.failure_reason;
  ASSERT_TRUE(done) << "no outcome in 180 s; servo state " << servo_status.state_name << "\n" << tail;
  EXPECT_EQ(sim_status.grasp_outcome, vsgrasp::sim_status_t::OUTCOME_SUCCESS)
      << "servo " << servo_status.state_name << ": " << servo_status.failure_reason << "\n" << tail << "\n"
      << bridge.output();
  std::printf("grasp through ROS: %.1f s wall, real-time factor %.2f (lowest %.2f)\n", since(t0),
              sim_status.real_time_factor, min_rtf);
  bridge.signal(SIGINT);
  bridge.wait(10s);
  std::printf("%s\n", bridge.output().c_str());
}
