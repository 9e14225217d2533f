// vsgrasp-lcm-relay: channel patterns, fault specs, the seeded fault model
// (drop rate within binomial bounds, delay and jitter, duplicates, reorder),
// the delay queue's order, the routes (no loop-back), and the process between
// two private URLs.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "support/test_support.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/lcm_relay/relay.hpp"

using namespace vsgrasp;
using namespace vsgrasp::relay;
using namespace std::chrono_literals;

namespace {
FaultModel model(const std::string& spec, uint64_t seed = 7) { return FaultModel({parse_fault_spec(spec)}, seed); }
// 5 sigma of a binomial count.
void expect_binomial(uint64_t count, int n, double p) {
  const double mean = n * p, sd = std::sqrt(n * p * (1 - p));
  EXPECT_GT(static_cast<double>(count), mean - 5 * sd) << "n " << n << " p " << p;
  EXPECT_LT(static_cast<double>(count), mean + 5 * sd) << "n " << n << " p " << p;
}
}  // namespace

TEST(ChannelPattern, GlobsAndRegexesMatchWholeNames) {
  const ChannelPattern cam("CAMERA_BOTTOM*");
  EXPECT_TRUE(cam.matches("CAMERA_BOTTOM"));
  EXPECT_TRUE(cam.matches("CAMERA_BOTTOM_INFO"));
  EXPECT_FALSE(cam.matches("XCAMERA_BOTTOM"));
  const ChannelPattern cmd("*_COMMAND");
  for (const char* c : {"ARM_COMMAND", "HEAD_COMMAND", "BASE_COMMAND", "HAND_COMMAND"}) EXPECT_TRUE(cmd.matches(c)) << c;
  EXPECT_FALSE(cmd.matches("SIM_CONTROL"));
  EXPECT_FALSE(cmd.matches("ARM_COMMANDS"));
  EXPECT_TRUE(ChannelPattern("?RM_COMMAND").matches("ARM_COMMAND"));
  EXPECT_TRUE(ChannelPattern("[AH]*_COMMAND").matches("HEAD_COMMAND"));
  EXPECT_FALSE(ChannelPattern("[!AH]*_COMMAND").matches("HEAD_COMMAND"));
  EXPECT_TRUE(ChannelPattern("[!AH]*_COMMAND").matches("BASE_COMMAND"));
  // Regex characters in a glob are literal.
  EXPECT_TRUE(ChannelPattern("A.B+").matches("A.B+"));
  EXPECT_FALSE(ChannelPattern("A.B+").matches("AxBB"));
  EXPECT_TRUE(ChannelPattern("re:(ARM|HEAD)_COMMAND").matches("HEAD_COMMAND"));
  EXPECT_FALSE(ChannelPattern("re:(ARM|HEAD)_COMMAND").matches("BASE_COMMAND"));
  EXPECT_FALSE(ChannelPattern("re:ARM").matches("ARM_COMMAND"));  // anchored
  EXPECT_THROW(ChannelPattern(""), PatternError);
  EXPECT_THROW(ChannelPattern("re:"), PatternError);
  EXPECT_THROW(ChannelPattern("re:(unclosed"), PatternError);
  EXPECT_THROW(ChannelPattern("CAM[ERA"), PatternError);
}

TEST(FaultSpec, ParsesKeysAndRefusesBadSpecs) {
  const FaultRule r = parse_fault_spec("CAMERA_BOTTOM*:drop=0.05,delay=0.15,jitter=0.02");
  EXPECT_EQ(r.pattern.text(), "CAMERA_BOTTOM*");
  EXPECT_DOUBLE_EQ(r.params.drop, 0.05);
  EXPECT_DOUBLE_EQ(r.params.delay, 0.15);
  EXPECT_DOUBLE_EQ(r.params.jitter, 0.02);
  EXPECT_EQ(format_fault_params(r.params), "drop=0.05,delay=0.15,jitter=0.02");
  const FaultRule q = parse_fault_spec("re:(ARM|HEAD)_COMMAND:duplicate=0.1,reorder=0.2,gap=0.05");
  EXPECT_TRUE(q.pattern.matches("ARM_COMMAND"));
  EXPECT_DOUBLE_EQ(q.params.duplicate, 0.1);
  EXPECT_DOUBLE_EQ(q.params.reorder, 0.2);
  EXPECT_DOUBLE_EQ(q.params.gap, 0.05);
  for (const char* bad : {"CAMERA_BOTTOM", "CAMERA_BOTTOM:", ":drop=0.1", "X:drop", "X:drop=abc", "X:drop=1.5",
                          "X:drop=-0.1", "X:delay=11", "X:color=3", "X:gap=0", "X:drop=nan", "[X:drop=0.1"}) {
    EXPECT_THROW(parse_fault_spec(bad), FaultSpecError) << bad;
    try {
      parse_fault_spec(bad);
    } catch (const FaultSpecError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();  // names the spec
    }
  }
}

TEST(FaultModel, DropRateWithinBinomialBoundsForAFixedSeed) {
  for (double p : {0.05, 0.2}) {
    std::ostringstream spec;
    spec << "CAMERA_BOTTOM:drop=" << p;
    FaultModel m = model(spec.str(), 11);
    const int n = 20000;
    uint64_t dropped = 0;
    for (int i = 0; i < n; ++i) dropped += m.decide("CAMERA_BOTTOM").dropped ? 1 : 0;
    expect_binomial(dropped, n, p);
  }
  // A channel no rule matches passes at once.
  FaultModel m = model("CAMERA_BOTTOM:drop=1");
  const FaultDecision d = m.decide("ROBOT_STATE");
  EXPECT_FALSE(d.dropped);
  ASSERT_EQ(d.delays_s.size(), 1u);
  EXPECT_EQ(d.delays_s[0], 0.0);
  EXPECT_TRUE(m.decide("CAMERA_BOTTOM").dropped);
}

TEST(FaultModel, SameSeedSameFatesWhateverTheOtherChannels) {
  FaultModel a = model("*:drop=0.3,delay=0.05,jitter=0.04,duplicate=0.2,reorder=0.1", 5);
  FaultModel b = model("*:drop=0.3,delay=0.05,jitter=0.04,duplicate=0.2,reorder=0.1", 5);
  FaultModel c = model("*:drop=0.3,delay=0.05,jitter=0.04,duplicate=0.2,reorder=0.1", 6);
  int differ = 0;
  for (int i = 0; i < 500; ++i) {
    if (i % 3 == 0) b.decide("ROBOT_STATE");  // other traffic in between
    const FaultDecision x = a.decide("CAMERA_BOTTOM"), y = b.decide("CAMERA_BOTTOM"), z = c.decide("CAMERA_BOTTOM");
    EXPECT_EQ(x.dropped, y.dropped);
    EXPECT_EQ(x.delays_s, y.delays_s);
    differ += (x.dropped != z.dropped || x.delays_s != z.delays_s) ? 1 : 0;
  }
  EXPECT_GT(differ, 100);  // another seed, other fates
}

TEST(FaultModel, DelayAndJitterStayInTheirBand) {
  FaultModel m = model("CAMERA_BOTTOM*:delay=0.15,jitter=0.02");
  double sum = 0, lo = 1, hi = 0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const FaultDecision d = m.decide("CAMERA_BOTTOM");
    ASSERT_EQ(d.delays_s.size(), 1u);
    sum += d.delays_s[0];
    lo = std::min(lo, d.delays_s[0]);
    hi = std::max(hi, d.delays_s[0]);
  }
  EXPECT_GE(lo, 0.13 - 1e-12);
  EXPECT_LE(hi, 0.17 + 1e-12);
  EXPECT_NEAR(sum / n, 0.15, 0.002);
  EXPECT_LT(lo, 0.132);  // the band is used, not one value
  EXPECT_GT(hi, 0.168);
  // Jitter larger than the delay is clipped at 0, never negative.
  FaultModel z = model("X:delay=0.01,jitter=0.05");
  for (int i = 0; i < 1000; ++i) EXPECT_GE(z.decide("X").delays_s[0], 0.0);
}

TEST(DelayQueue, ReleasesInTimeOrderTiesInArrivalOrder) {
  DelayQueue q;
  auto msg = [](int64_t t, uint64_t seq) {
    QueuedMessage m;
    m.release_us = t;
    m.sequence = seq;
    m.channel = "C" + std::to_string(seq);
    m.data = std::make_shared<const std::vector<uint8_t>>(10, static_cast<uint8_t>(seq));
    return m;
  };
  for (auto [t, s] : std::vector<std::pair<int64_t, uint64_t>>{{300, 0}, {100, 1}, {200, 2}, {100, 3}, {50, 4}})
    ASSERT_TRUE(q.push(msg(t, s)));
  EXPECT_EQ(q.bytes(), 50u);
  EXPECT_EQ(*q.next_release(), 50);
  EXPECT_FALSE(q.pop_due(49).has_value());
  std::vector<std::string> order;
  while (auto m = q.pop_due(250)) order.push_back(m->channel);
  EXPECT_EQ(order, (std::vector<std::string>{"C4", "C1", "C3", "C2"}));
  EXPECT_EQ(q.size(), 1u);
  EXPECT_EQ(q.pop_due(1000)->channel, "C0");
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.bytes(), 0u);
  DelayQueue small(25);
  EXPECT_TRUE(small.push(msg(1, 0)));
  EXPECT_TRUE(small.push(msg(1, 1)));
  EXPECT_FALSE(small.push(msg(1, 2)));  // over the bound: refused
}

TEST(RelayRoutes, DefaultsFollowTheChannelContractAndNeverLoopBack) {
  const RelayRoutes r;
  for (const char* c : {"CAMERA_BOTTOM", "CAMERA_BOTTOM_INFO", "ROBOT_STATE", "SIM_STATUS", "SIM_TRUTH"}) {
    EXPECT_EQ(r.route(Side::Robot, c), Side::Computer) << c;
    EXPECT_FALSE(r.route(Side::Computer, c).has_value()) << c;
  }
  for (const char* c : {"ARM_COMMAND", "HEAD_COMMAND", "BASE_COMMAND", "HAND_COMMAND", "SIM_CONTROL"}) {
    EXPECT_EQ(r.route(Side::Computer, c), Side::Robot) << c;
    EXPECT_FALSE(r.route(Side::Robot, c).has_value()) << c;  // our own output on the robot side
  }
  for (const char* c : {"HAND_POSE", "OBJECT_POSE", "SERVO_STATUS", "SERVO_CONTROL"})
    EXPECT_FALSE(r.route(Side::Computer, c).has_value()) << c;
  // Whatever the patterns, a channel crosses in one direction only: what the
  // relay publishes on a side is never routed again when it hears it there.
  const RelayRoutes overlapping({"*"}, {"*_COMMAND", "re:SIM_.*"});
  for (const char* c : {"CAMERA_BOTTOM", "ARM_COMMAND", "SIM_STATUS", "HAND_POSE", "X"}) {
    for (Side from : {Side::Robot, Side::Computer}) {
      const auto to = overlapping.route(from, c);
      if (to) EXPECT_FALSE(overlapping.route(*to, c).has_value()) << c << " would loop";
    }
  }
}

TEST(Relay, DropsDuplicatesAndCountsWithoutLoopingBack) {
  Relay relay(RelayRoutes(), FaultModel({parse_fault_spec("CAMERA_BOTTOM:drop=0.2"),
                                         parse_fault_spec("ARM_COMMAND:duplicate=0.3")},
                                        3));
  // A two-bus world: what is published on a side is heard on it again by the relay itself.
  std::map<std::pair<Side, std::string>, int> published;
  int64_t now = 1000000;
  std::function<bool(Side, const std::string&, const uint8_t*, std::size_t)> publish;
  publish = [&](Side to, const std::string& ch, const uint8_t* d, std::size_t n) {
    ++published[{to, ch}];
    relay.on_message(to, ch, d, n, now);  // loop-back of the bus
    return true;
  };
  const std::vector<uint8_t> bytes(100, 0xab);
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    relay.on_message(Side::Robot, "CAMERA_BOTTOM", bytes.data(), bytes.size(), now);
    relay.on_message(Side::Computer, "ARM_COMMAND", bytes.data(), bytes.size(), now);
    relay.on_message(Side::Computer, "HAND_POSE", bytes.data(), bytes.size(), now);
    relay.release_due(now, publish);
    now += 1000;
  }
  const auto& cam = relay.stats().all().at({Side::Robot, "CAMERA_BOTTOM"});
  EXPECT_EQ(cam.received, static_cast<uint64_t>(n));
  expect_binomial(cam.dropped, n, 0.2);
  EXPECT_EQ(cam.sent, cam.received - cam.dropped);
  const auto& arm = relay.stats().all().at({Side::Computer, "ARM_COMMAND"});
  expect_binomial(arm.duplicated, n, 0.3);
  EXPECT_EQ(arm.sent, n + arm.duplicated);
  EXPECT_EQ((published[{Side::Computer, "CAMERA_BOTTOM"}]), static_cast<int>(cam.sent));
  EXPECT_EQ((published[{Side::Robot, "ARM_COMMAND"}]), static_cast<int>(arm.sent));
  // Nothing went back: no camera on the robot side, no command on the computer side, no HAND_POSE anywhere.
  EXPECT_EQ((published.count({Side::Robot, "CAMERA_BOTTOM"})), 0u);
  EXPECT_EQ((published.count({Side::Computer, "ARM_COMMAND"})), 0u);
  EXPECT_EQ((published.count({Side::Robot, "HAND_POSE"})), 0u);
  EXPECT_EQ(relay.stats().ignored, static_cast<uint64_t>(n) + cam.sent + arm.sent);
  std::ostringstream js;
  relay.stats().write_json(js, 1.0);
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(js.str())) << js.str();
  const auto& up = j.at("directions").at("robot_to_computer");
  EXPECT_EQ(up.at("channels").at("CAMERA_BOTTOM").at("received"), n) << js.str();
  EXPECT_EQ(up.at("channels").at("CAMERA_BOTTOM").at("dropped"), cam.dropped);
  EXPECT_EQ(up.at("total").at("sent"), cam.sent);
  EXPECT_EQ(j.at("directions").at("computer_to_robot").at("channels").at("ARM_COMMAND").at("duplicated"), arm.duplicated);
  EXPECT_EQ(j.at("ignored"), relay.stats().ignored);
  EXPECT_NE(relay.stats().line(0, 0).find("computer->robot"), std::string::npos);
}

TEST(Relay, DelayKeepsOrderReorderOvertakes) {
  auto run = [](const std::string& spec) {
    Relay relay(RelayRoutes(), FaultModel({parse_fault_spec(spec)}, 9));
    std::vector<int> order;
    std::vector<double> delays;
    int64_t now = 0;
    auto publish = [&](Side, const std::string&, const uint8_t* d, std::size_t) {
      order.push_back(d[0] | (d[1] << 8));
      return true;
    };
    for (int i = 0; i < 300; ++i) {
      const uint8_t b[2] = {static_cast<uint8_t>(i & 0xff), static_cast<uint8_t>(i >> 8)};
      relay.on_message(Side::Robot, "CAMERA_BOTTOM", b, 2, now);
      for (int k = 0; k < 10; ++k) {  // 10 ms between messages, released every ms
        now += 1000;
        relay.release_due(now, publish);
      }
    }
    for (int k = 0; k < 1000; ++k) {  // the tail, still released every ms
      now += 1000;
      relay.release_due(now, publish);
    }
    const auto& c = relay.stats().all().at({Side::Robot, "CAMERA_BOTTOM"});
    return std::make_tuple(order, c.mean_delay_s(), c.reordered);
  };
  const auto [plain, plain_delay, plain_reordered] = run("CAMERA_BOTTOM:delay=0.15");
  ASSERT_EQ(plain.size(), 300u);
  EXPECT_TRUE(std::is_sorted(plain.begin(), plain.end()));  // a fixed delay keeps the order
  EXPECT_NEAR(plain_delay, 0.15, 0.0011);
  EXPECT_EQ(plain_reordered, 0u);
  const auto [held, held_delay, held_reordered] = run("CAMERA_BOTTOM:delay=0.05,reorder=0.2,gap=0.1");
  ASSERT_EQ(held.size(), 300u);  // nothing lost, nothing added
  EXPECT_EQ(std::set<int>(held.begin(), held.end()).size(), 300u);
  EXPECT_FALSE(std::is_sorted(held.begin(), held.end()));
  expect_binomial(held_reordered, 300, 0.2);
  EXPECT_GT(held_delay, 0.05);
}

TEST(Relay, AnyBytesAnyChannelEveryMessageAccountedFor) {
  Relay relay(RelayRoutes(), FaultModel({parse_fault_spec("*:drop=0.5,delay=0.01,duplicate=0.5")}, 1), 1000);
  int sent = 0;
  auto publish = [&](Side, const std::string&, const uint8_t*, std::size_t) { return ++sent, true; };
  const std::vector<uint8_t> big(600, 1);
  relay.on_message(Side::Robot, "", nullptr, 0, 0);
  relay.on_message(Side::Robot, std::string("\x01\xff weird", 8), big.data(), 1, 0);
  for (int i = 0; i < 50; ++i) relay.on_message(Side::Robot, "CAMERA_BOTTOM", big.data(), big.size(), i);
  relay.release_due(1000000, publish);
  // Every message accounted for: heard = routed + ignored; each routed one
  // dropped, or its copies (1, 2 with a duplicate) sent or refused by the full queue.
  const ChannelCounters t = relay.stats().total(Side::Robot);
  EXPECT_EQ(t.received + relay.stats().ignored, 52u);
  EXPECT_EQ(t.sent + t.overflow, t.received - t.dropped + t.duplicated);
  EXPECT_EQ(t.sent, static_cast<uint64_t>(sent));
  EXPECT_EQ(t.publish_errors, 0u);
  // 1000 bytes of queue and nothing released before the end: one 600-byte
  // image at most went through, the rest were refused and counted.
  const ChannelCounters cam = relay.stats().all().at({Side::Robot, "CAMERA_BOTTOM"});
  EXPECT_EQ(cam.received, 50u);
  EXPECT_LE(cam.sent, 1u);
  EXPECT_GT(cam.overflow, 0u);
  EXPECT_EQ(cam.sent + cam.overflow, cam.received - cam.dropped + cam.duplicated);
  EXPECT_GT(sent, 0);
}

// The process: between two private URLs, raw LCM on both sides.
namespace {
struct Counter {
  std::map<std::string, int> n;
  std::map<std::string, std::set<int>> seq;
  void on(const lcm::ReceiveBuffer* rb, const std::string& ch) {
    ++n[ch];
    if (rb->data_size < sizeof(int)) return;
    int v = 0;
    std::memcpy(&v, rb->data, sizeof v);
    seq[ch].insert(v);
  }
};
void spin(lcm::LCM& a, lcm::LCM& b, std::chrono::milliseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < end) {
    a.handleTimeout(1);
    b.handleTimeout(1);
  }
}
}  // namespace

TEST(RelayProcess, DeliversBothWaysDropsAsConfiguredNoLoopBack) {
  const std::string robot_url = test::private_lcm_url(), computer_url = test::private_lcm_url();
  test::Subprocess relay({test::binary_path("vsgrasp-lcm-relay"), "--robot-url", robot_url, "--computer-url",
                          computer_url, "--fault", "TEST_LOSSY:drop=0.25", "--fault", "TEST_SLOW:delay=0.2",
                          "--seed", "4", "--stats-interval", "0.5"});
  ASSERT_TRUE(relay.wait_for_output("relaying", 20s)) << relay.output();
  lcm::LCM robot(robot_url), computer(computer_url);
  ASSERT_TRUE(robot.good() && computer.good());
  Counter on_robot, on_computer;
  robot.subscribe(".*", &Counter::on, &on_robot);
  computer.subscribe(".*", &Counter::on, &on_computer);
  // Readiness: until one message made it across (generous deadline, loaded machines).
  int probe = 0;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (on_computer.n["TEST_PROBE"] == 0 && std::chrono::steady_clock::now() < deadline) {
    robot.publish("TEST_PROBE", &probe, sizeof probe);
    ++probe;
    spin(robot, computer, 50ms);
  }
  ASSERT_GT(on_computer.n["TEST_PROBE"], 0) << relay.output();
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    robot.publish("TEST_PASS", &i, sizeof i);
    robot.publish("TEST_LOSSY", &i, sizeof i);
    computer.publish("ARM_COMMAND", &i, sizeof i);
    spin(robot, computer, 2ms);
  }
  const auto slow_sent = std::chrono::steady_clock::now();
  int one = 1;
  robot.publish("TEST_SLOW", &one, sizeof one);
  bool slow_early = false;
  while (std::chrono::steady_clock::now() < slow_sent + 150ms) {
    spin(robot, computer, 5ms);
    slow_early = slow_early || on_computer.n["TEST_SLOW"] > 0;
  }
  EXPECT_FALSE(slow_early) << "a message delayed 0.2 s arrived within 0.15 s";
  const auto settle = std::chrono::steady_clock::now() + 20s;
  while ((on_computer.seq["TEST_PASS"].size() < static_cast<std::size_t>(n) ||
          on_robot.seq["ARM_COMMAND"].size() < static_cast<std::size_t>(n) || on_computer.n["TEST_SLOW"] == 0) &&
         std::chrono::steady_clock::now() < settle)
    spin(robot, computer, 20ms);
  spin(robot, computer, 300ms);
  EXPECT_EQ(on_computer.seq["TEST_PASS"].size(), static_cast<std::size_t>(n));  // relayed robot -> computer
  EXPECT_EQ(on_robot.seq["ARM_COMMAND"].size(), static_cast<std::size_t>(n));   // and computer -> robot
  EXPECT_EQ(on_computer.n["TEST_SLOW"], 1);
  const int lossy = on_computer.n["TEST_LOSSY"];
  EXPECT_GT(lossy, n * 0.75 - 5 * std::sqrt(n * 0.25 * 0.75));
  EXPECT_LT(lossy, n * 0.75 + 5 * std::sqrt(n * 0.25 * 0.75));
  // No loop-back: each side saw its own messages once (LCM's self-delivery)
  // and the relayed ones once, never again from the relay.
  EXPECT_EQ(on_robot.n["TEST_PASS"], n);
  EXPECT_EQ(on_computer.n["ARM_COMMAND"], n);
  EXPECT_EQ(on_computer.n["TEST_PASS"], n);
  relay.signal(SIGINT);
  EXPECT_EQ(relay.wait(10s), 0) << relay.output();
  EXPECT_NE(relay.output().find("stopped after"), std::string::npos) << relay.output();
}

TEST(RelayProcess, RefusesOneBusAndBadFaultsWithExit2) {
  const std::string url = test::private_lcm_url();
  test::Subprocess same({test::binary_path("vsgrasp-lcm-relay"), "--robot-url", url, "--computer-url",
                         url + "&recv_buf_size=100000"});
  EXPECT_EQ(same.wait(10s), 2) << same.output();
  EXPECT_NE(same.output().find("same bus"), std::string::npos) << same.output();
  test::Subprocess bad({test::binary_path("vsgrasp-lcm-relay"), "--robot-url", test::private_lcm_url(),
                        "--computer-url", test::private_lcm_url(), "--fault", "CAMERA_BOTTOM:drop=2"});
  EXPECT_EQ(bad.wait(10s), 2) << bad.output();
  EXPECT_NE(bad.output().find("drop=2"), std::string::npos) << bad.output();
}
