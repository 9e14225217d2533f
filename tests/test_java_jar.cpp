// The generated Java jar decodes a message that C++ publishes.
#include <gtest/gtest.h>

#include <thread>

#include "lcmtypes_fill.hpp"
#include "support/test_support.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"

using namespace vsgrasp;
using namespace vsgrasp::test;
using namespace std::chrono_literals;

TEST(JavaJar, DecodesMessagePublishedByCpp) {
  const std::string url = private_lcm_url();
  const std::string cp = std::string(VSGRASP_LCM_JAR) + ":" + VSGRASP_TYPES_JAR + ":" + VSGRASP_TEST_JAVA_DIR;
  Subprocess java({VSGRASP_JAVA, "-cp", cp, "DecodeCheck", url, "HAND_POSE"});
  ASSERT_TRUE(java.wait_for_output("ready", 30s)) << java.output();
  LcmNode node(url);
  const tracked_pose_t m = fill::tracked_pose();
  // Publish until the Java side has it (its subscription may lag "ready").
  for (int i = 0; i < 200 && java.running(); ++i) {
    node.publish("HAND_POSE", m);
    std::this_thread::sleep_for(50ms);  // a resend every 50 ms until the Java side exits
  }
  EXPECT_EQ(java.wait(10s), 0) << java.output();
  EXPECT_NE(java.output().find("decoded HAND_POSE source_utime=1234567 status=1 detector=roundel z=0.41 "
                               "nmarkers=4 u3=330.25"),
            std::string::npos)
      << java.output();
}
