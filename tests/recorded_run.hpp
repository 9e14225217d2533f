#pragma once
// A short simulated run recorded to an LCM log, for the tests that replay one
// (viewer, trackers): lcm-logger on every channel, both trackers with
// --sim-time, and vsgrasp-sim in real time reset to the hand held over the box
// in view (seed 5). Uses gtest assertions: call it inside ASSERT_NO_FATAL_FAILURE.
#include <gtest/gtest.h>

#include <csignal>
#include <string>
#include <thread>

#include "sim_fixtures.hpp"
#include "support/test_support.hpp"
#include "vsgrasp/common/lcm_node.hpp"

namespace vsgrasp::test {

// `duration_s` of sim time (a reset jumps 1 s, so one second less of images);
// the object tracker's output goes to *object_output if given.
inline void record_hand_over_box_run(const std::string& log, double duration_s, std::string* object_output = nullptr) {
  using namespace std::chrono_literals;
  const std::string url = private_lcm_url();
  LcmNode node(url);
  Subprocess logger({"/usr/bin/lcm-logger", "--lcm-url=" + with_receive_buffer(url, kReceiveBufferBytes), log});
  Subprocess hand({binary_path("vsgrasp-hand-tracker"), "--lcm-url", url, "--sim-time"});
  Subprocess object({binary_path("vsgrasp-object-tracker"), "--lcm-url", url, "--sim-time"});
  ASSERT_TRUE(hand.wait_for_output("LCM ", 20s)) << hand.output();
  ASSERT_TRUE(object.wait_for_output("LCM ", 20s)) << object.output();
  Subprocess sim({binary_path("vsgrasp-sim"), "--lcm-url", url, "--models", source_path("models"), "--realtime", "--paused",
                  "--duration", std::to_string(duration_s)});
  ASSERT_TRUE(sim.wait_for_output("realtime", 20s)) << sim.output();
  std::this_thread::sleep_for(300ms);
  node.publish("SIM_CONTROL", reset_message(hand_over_box_in_view(), 5));
  ASSERT_EQ(sim.wait(30s), 0) << sim.output();
  std::this_thread::sleep_for(800ms);  // the trackers' last poses
  hand.terminate();
  object.terminate();
  logger.signal(SIGINT);
  EXPECT_EQ(logger.wait(10s), 0) << logger.output();
  if (object_output) *object_output = object.output();
}

}  // namespace vsgrasp::test
