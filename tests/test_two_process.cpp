// Two processes over a private LCM URL: 1000 messages, none lost on loopback.
#include <gtest/gtest.h>

#include "support/test_support.hpp"

using namespace vsgrasp::test;
using namespace std::chrono_literals;

TEST(TwoProcess, ThousandMessagesNoneLost) {
  const std::string url = private_lcm_url();
  Subprocess sub({binary_path("vsgrasp-test-lcm-peer"), "sub", "--lcm-url", url, "--count", "1000",
                  "--timeout", "20"});
  ASSERT_TRUE(sub.wait_for_output("ready", 10s)) << sub.output();
  Subprocess pub({binary_path("vsgrasp-test-lcm-peer"), "pub", "--lcm-url", url, "--count", "1000",
                  "--rate", "5000"});
  EXPECT_EQ(pub.wait(30s), 0) << pub.output();
  EXPECT_EQ(sub.wait(30s), 0) << sub.output();
  EXPECT_NE(sub.output().find("received 1000 lost 0 out_of_order 0 duplicates 0 rejected 0"),
            std::string::npos)
      << sub.output();
  std::printf("%s%s", pub.output().c_str(), sub.output().c_str());
}
