// The measures of the network-fault campaign: the simulator's command gates
// counting commands acted on stale data and refusing late ones, the trial
// record of those counters and of HOLD, the campaign table read back from
// trials.csv, and one faulted trial (5% loss through vsgrasp-lcm-relay, the
// simulator in real time) end to end.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/test_support.hpp"
#include "vsgrasp/process/shell_quote.hpp"
#include "vsgrasp/sim_app/command_gate.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/trials/csv_reader.hpp"
#include "vsgrasp/trials/csv_writer.hpp"
#include "vsgrasp/trials/job.hpp"
#include "vsgrasp/trials/network_fault_campaign.hpp"
#include "vsgrasp/trials/options.hpp"
#include "vsgrasp/trials/trial_recorder.hpp"

using namespace vsgrasp;
using namespace vsgrasp::trials;
namespace fs = std::filesystem;
using S = servo_status_t;

namespace {
constexpr int64_t kSec = 1000000;

joint_command_t arm(int64_t utime, int64_t source, double v) {
  joint_command_t c;
  c.utime = utime;
  c.source_utime = source;
  c.num_joints = 1;
  c.name = {"RElbowRoll"};
  c.velocity = {v};
  return c;
}

servo_status_t servo(double t, int8_t state, const char* name) {
  servo_status_t m{};
  m.utime = static_cast<int64_t>(t * kSec);
  m.state = state;
  m.state_name = name;
  m.mode = "pbvs";
  return m;
}

sim_status_t sim_at(double t, int64_t stale, int64_t late, int64_t watchdog, double rtf, int64_t lockstep = 0) {
  sim_status_t m{};
  m.utime = static_cast<int64_t>(t * kSec);
  m.stale_commands = stale;
  m.late_commands = late;
  m.watchdog_stops = watchdog;
  m.real_time_factor = rtf;
  m.lockstep_timeouts = lockstep;
  return m;
}
}  // namespace

TEST(CommandGate, CountsMovingCommandsComputedFromStaleImages) {
  const auto model = RobotModel::load(test::source_path("models/pepper.urdf"));
  vsgrasp::sim::JointVelocityGate gate(*model, {"RShoulderPitch", "RElbowRoll"}, 12.0, 0.2);
  const int64_t now = 50 * kSec;
  std::string why;
  EXPECT_TRUE(gate.accept(arm(now, now - kSec / 10, 0.3), now, &why));  // 100 ms old image: fresh
  EXPECT_EQ(gate.counters().stale, 0u);
  EXPECT_TRUE(gate.accept(arm(now, now - kSec * 3 / 10, 0.3), now, &why));  // 300 ms: acted on stale data
  EXPECT_EQ(gate.counters().stale, 1u);
  EXPECT_TRUE(gate.accept(arm(now, now - kSec, 0.0), now, &why));  // old, but a stop: not counted
  EXPECT_EQ(gate.counters().stale, 1u);
  // Stamped on another clock (seconds ahead of the simulator): not judged.
  EXPECT_TRUE(gate.accept(arm(now + 100 * kSec, now - kSec, 0.3), now, &why));
  EXPECT_EQ(gate.counters().stale, 1u);
  // Late: older than the watchdog when it arrives: refused, counted, not accepted.
  const uint64_t accepted = gate.counters().accepted;
  EXPECT_FALSE(gate.accept(arm(now - kSec * 3 / 10, now - kSec * 3 / 10, 0.3), now, &why));
  EXPECT_NE(why.find("watchdog"), std::string::npos) << why;
  EXPECT_EQ(gate.counters().late, 1u);
  EXPECT_EQ(gate.counters().accepted, accepted);
  EXPECT_EQ(gate.counters().rejected, 0u);  // not a malformed message
  // A tighter bound counts more.
  vsgrasp::sim::JointVelocityGate tight(*model, {"RElbowRoll"}, 12.0, 0.2);
  tight.set_stale_bound(0.05);
  EXPECT_TRUE(tight.accept(arm(now, now - kSec / 10, 0.3), now, &why));
  EXPECT_EQ(tight.counters().stale, 1u);

  vsgrasp::sim::BaseGate base;
  base_command_t b{};
  b.utime = now;
  b.source_utime = now - kSec / 2;
  b.vx = 0.1;
  EXPECT_TRUE(base.accept(b, now, &why));
  EXPECT_EQ(base.counters().stale, 1u);
  b.vx = 0;
  EXPECT_TRUE(base.accept(b, now, &why));
  EXPECT_EQ(base.counters().stale, 1u);
  b.utime = now - kSec;
  EXPECT_FALSE(base.accept(b, now, &why));
  EXPECT_EQ(base.counters().late, 1u);
}

TEST(CommandGate, SimStatusCarriesTheCounters) {
  vsgrasp::sim::SimulatorOptions o = vsgrasp::sim::options_for_models(test::source_path("models"), true);
  o.camera = false;
  vsgrasp::sim::Simulator s(o, {});
  for (int i = 0; i < 24; ++i) s.step();
  const int64_t now = s.utime();
  EXPECT_TRUE(s.on_arm_command(arm(now, now - kSec / 2, 0.2)));
  joint_command_t head;
  head.utime = now - kSec;  // late
  head.source_utime = now - kSec;
  head.num_joints = 1;
  head.name = {"HeadYaw"};
  head.velocity = {0.1};
  EXPECT_FALSE(s.on_head_command(head));
  const sim_status_t st = s.status();
  EXPECT_EQ(st.stale_commands, 1);
  EXPECT_EQ(st.late_commands, 1);
  EXPECT_EQ(st.rejected_commands, 0);
  vsgrasp::sim::SimulatorOptions bad = o;
  bad.stale_bound = 0;
  EXPECT_THROW(vsgrasp::sim::Simulator(bad, {}), std::invalid_argument);
}

TEST(TrialRecorderFaults, CountersOverTheTrialHoldsAndRealTimeFactor) {
  TrialSpec spec;
  spec.mode = "pbvs";
  TrialRecorder r(spec, RecorderLimits{});
  r.start(10 * kSec);
  r.set_sim_baseline(sim_at(10, 4, 2, 7, 0.9, 3));  // what earlier trials of the job left
  r.on_sim_status(sim_at(10.1, 4, 2, 7, 0.9, 3));
  r.on_servo_status(servo(10.1, S::STATE_ACQUIRE, "ACQUIRE"));
  r.on_sim_status(sim_at(10.2, 5, 2, 7, 0.9, 3));  // one in ACQUIRE (the head sweep)
  r.on_servo_status(servo(11.0, S::STATE_HOLD, "HOLD"));
  r.on_sim_status(sim_at(11.2, 5, 3, 8, 1.1, 5));
  r.on_servo_status(servo(11.5, S::STATE_ACQUIRE, "ACQUIRE"));
  r.on_servo_status(servo(12.0, S::STATE_HOLD, "HOLD"));
  r.on_servo_status(servo(12.25, S::STATE_ACQUIRE, "ACQUIRE"));
  // The simulator restarted: its counters start again, the record goes on.
  r.on_sim_status(sim_at(12.5, 0, 0, 0, 1.0));
  r.on_servo_status(servo(12.55, S::STATE_BASE_APPROACH, "BASE_APPROACH"));
  r.on_sim_status(sim_at(12.6, 1, 0, 1, 1.0, 1));
  const TrialRecord& t = r.record();
  EXPECT_EQ(format_stale_by_state(t), "ACQUIRE:1;BASE_APPROACH:1");
  EXPECT_EQ(stale_in_vision_states(t), 1);
  // ARM_PREPARE moves on the nominal model after its look: not a vision state.
  EXPECT_EQ(stale_in_vision_states("ACQUIRE:2;ARM_PREPARE:3;ARM_SERVO:1;BASE_APPROACH:4;LIFT:7"), 5);
  EXPECT_EQ(stale_in_vision_states(""), 0);
  EXPECT_EQ(t.holds, 2);
  EXPECT_NEAR(stage_seconds(t, "HOLD"), 0.75, 1e-9);
  EXPECT_EQ(t.stale_commands, 2);
  EXPECT_EQ(t.late_commands, 1);
  EXPECT_EQ(t.watchdog_stops, 2);
  EXPECT_EQ(t.lockstep_timeouts, 3);  // 2 before the restart, 1 after
  EXPECT_NEAR(t.real_time_factor, (0.9 + 0.9 + 1.1 + 1.0 + 1.0) / 5, 1e-9);
}

TEST(FaultCampaign, TableFromTrialsCsv) {
  auto record = [](int i, bool ok, double hold, int64_t stale, bool harness) {
    TrialRecord r;
    r.spec.index = i;
    r.spec.group = "pbvs";
    r.spec.mode = "pbvs";
    r.spec.seed = 100 + i;
    r.success = ok;
    r.reached_grasp = ok;
    r.time_to_grasp = ok ? 20.0 + i : kNaN;
    r.failure_cause = ok ? "" : "gave up after 10.0 s in HOLD: hand pose stale (\"250 ms\", old)";
    if (hold > 0) r.stages.push_back({"HOLD", hold});
    r.holds = hold > 0 ? 1 : 0;
    r.stale_commands = stale;
    if (stale > 0) r.stale_by_state = {{"LIFT", stale - 1}, {"ARM_SERVO", 1}};
    r.late_commands = 3;
    r.watchdog_stops = 2;
    r.real_time_factor = 0.9;
    r.harness_error = harness;
    return r;
  };
  std::stringstream csv;
  write_trials_csv(csv, {record(0, true, 0, 0, false), record(1, false, 10.5, 0, false), record(2, true, 1.5, 2, false),
                         record(3, false, 0, 0, true)});
  const std::vector<CsvRow> rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].at("failure_cause"), "gave up after 10.0 s in HOLD: hand pose stale (\"250 ms\", old)");
  EXPECT_EQ(rows[2].at("stale_commands"), "2");
  EXPECT_EQ(rows[2].at("stale_vision_commands"), "1");
  EXPECT_EQ(rows[2].at("stale_by_state"), "LIFT:1;ARM_SERVO:1");
  const auto conditions = default_fault_conditions();
  ASSERT_EQ(conditions.size(), 5u);
  EXPECT_EQ(conditions[2].faults, (std::vector<std::string>{"CAMERA_BOTTOM*:drop=0.2", "*_COMMAND:drop=0.2"}));
  ConditionResult c = summarise_condition(conditions[1], rows);
  EXPECT_EQ(c.n, 3);
  EXPECT_EQ(c.harness_errors, 1);
  EXPECT_EQ(c.successes, 2);
  EXPECT_EQ(c.trials_with_hold, 2);
  EXPECT_NEAR(c.hold_mean_s, 4.0, 1e-9);
  EXPECT_NEAR(c.hold_max_s, 10.5, 1e-9);
  EXPECT_EQ(c.stale_commands, 2);
  EXPECT_EQ(c.stale_vision_commands, 1);
  EXPECT_EQ(c.stale_states, "ARM_SERVO 1, LIFT 1");
  EXPECT_EQ(c.late_commands, 9);
  EXPECT_NEAR(c.time_to_grasp_mean_s, 21.0, 1e-9);
  EXPECT_TRUE(add_relay_channel(
      "{\"CAMERA_BOTTOM\": {\"received\": 200, \"sent\": 190, \"dropped\": 10, \"mean_delay_ms\": 150.7}}",
      "CAMERA_BOTTOM", &c.image));
  EXPECT_FALSE(add_relay_channel("{}", "ARM_COMMAND", &c.arm_command));
  EXPECT_NEAR(c.image.loss(), 0.05, 1e-12);
  EXPECT_NEAR(c.image.mean_delay_ms(), 150.7, 1e-9);
  CampaignParams p;
  const std::string md = fault_table_markdown({c}, p, "vsgrasp-network-faults --trials 10", 600);
  EXPECT_NE(md.find("| 5% loss | 2 of 3 (1 not run) | 4.00 / 10.50 | 2 | 1 | 2 (ARM_SERVO 1, LIFT 1) | 9 | 6 | 21.0 | "
                    "5.0%, 151 ms |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("vsgrasp-network-faults --trials 10"), std::string::npos);
  std::ostringstream js;
  write_fault_table_json(js, {c}, p, "cmd", 600);
  nlohmann::json fj;
  ASSERT_NO_THROW(fj = nlohmann::json::parse(js.str())) << js.str();
  ASSERT_EQ(fj.at("conditions").size(), 1u);
  EXPECT_EQ(fj.at("conditions")[0].at("stale_commands"), 2) << js.str();
  EXPECT_NEAR(fj.at("conditions")[0].at("image_loss").get<double>(), 0.05, 1e-12);
  EXPECT_EQ(fj.at("command"), "cmd");
  const auto argv = condition_trials_argv("/bin/vsgrasp-trials", conditions[4], p, "/tmp/x");
  const std::string joined = process::join_command(argv);
  EXPECT_NE(joined.find("--relay --fault 'CAMERA_BOTTOM*:delay=0.15' --fault '*_COMMAND:delay=0.15'"),
            std::string::npos)
      << joined;
}

TEST(FaultOptions, FaultImpliesRelayAndRealtime) {
  const ParseResult a = parse_trials_arguments({"--trials", "1", "--seed", "5", "--mode", "pbvs", "--out", "/tmp/x",
                                                "--fault", "CAMERA_BOTTOM*:drop=0.05", "--fault", "*_COMMAND:delay=0.1"});
  ASSERT_EQ(a.exit_code, -1) << a.output;
  EXPECT_TRUE(a.options.relay);
  EXPECT_TRUE(a.options.realtime);
  EXPECT_EQ(a.options.faults.size(), 2u);
  EXPECT_EQ(a.options.fault_seed, 5);
  const ParseResult b =
      parse_trials_arguments({"--trials", "1", "--seed", "5", "--mode", "pbvs", "--out", "/tmp/x", "--fault", "X:drop=3"});
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.output.find("drop=3"), std::string::npos) << b.output;
  const ParseResult c = parse_trials_arguments({"--trials", "1", "--seed", "5", "--mode", "pbvs", "--out", "/tmp/x"});
  EXPECT_FALSE(c.options.relay);
  EXPECT_FALSE(c.options.realtime);
  // The job's processes: the simulator in real time on the robot URL, the relay between.
  JobNetwork net;
  net.realtime = true;
  net.robot_url = robot_lcm_url(0, 1234);
  net.link.enabled = true;
  net.link.faults = {"CAMERA_BOTTOM*:drop=0.05"};
  net.link.seed = 9;
  const auto cmds = job_process_commands(test::binary_path(""), job_lcm_url(0, 1234), nullptr, net);
  ASSERT_GE(cmds.size(), 2u);
  const std::string sim = process::join_command(cmds[0].argv), relay = process::join_command(cmds[1].argv);
  EXPECT_NE(sim.find("--realtime --lcm-url '" + net.robot_url + "'"), std::string::npos) << sim;
  EXPECT_NE(relay.find("--robot-url '" + net.robot_url + "' --computer-url '" + job_lcm_url(0, 1234) + "'"),
            std::string::npos)
      << relay;
  EXPECT_NE(relay.find("--fault 'CAMERA_BOTTOM*:drop=0.05' --seed 9"), std::string::npos) << relay;
  EXPECT_NE(robot_lcm_url(0, 1234), job_lcm_url(0, 1234));
}

// One faulted trial (5% loss on images and commands) through the whole runner.
// The outcome is not asserted (a short time-out); the new fields are.
TEST(FaultedTrialProcess, FivePercentLossEndToEnd) {
  for (const char* b : {"vsgrasp-trials", "vsgrasp-sim", "vsgrasp-hand-tracker", "vsgrasp-object-tracker",
                        "vsgrasp-servo", "vsgrasp-lcm-relay"})
    ASSERT_EQ(access(test::binary_path(b).c_str(), X_OK), 0) << b << " not built (a dependency of test_fault_measures)";
  const fs::path out = fs::temp_directory_path() / ("vsgrasp_faulted_e2e_" + std::to_string(getpid()));
  fs::remove_all(out);
  test::Subprocess p({test::binary_path("vsgrasp-trials"), "--trials", "1", "--jobs", "1", "--seed", "3", "--mode",
                      "pbvs", "--out", out.string(), "--timeout-per-trial", "8", "--startup-timeout", "90",
                      "--fault", "CAMERA_BOTTOM*:drop=0.05", "--fault", "*_COMMAND:drop=0.05", "--no-plots",
                      "--lcm-url", test::private_lcm_url()});
  const int rc = p.wait(std::chrono::seconds(170));
  ASSERT_NE(rc, -1) << "still running after 170 s:\n" << p.output();
  EXPECT_EQ(rc, 0) << p.output();
  std::ifstream csv(out / "trials.csv");
  const std::vector<CsvRow> rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 1u) << p.output();
  const CsvRow& r = rows[0];
  EXPECT_EQ(r.at("harness_error"), "0") << r.at("failure_cause");
  for (const char* k : {"holds", "stale_commands", "late_commands", "watchdog_stops", "lockstep_timeouts"}) {
    ASSERT_TRUE(r.count(k)) << k;
    EXPECT_FALSE(r.at(k).empty()) << k;
    EXPECT_GE(std::stoll(r.at(k)), 0) << k;
  }
  EXPECT_EQ(r.at("stale_vision_commands"), "0");  // the servo never acts on stale poses
  ASSERT_FALSE(r.at("real_time_factor").empty());
  EXPECT_GT(std::stod(r.at("real_time_factor")), 0.0);
  std::ifstream sim_log(out / "logs/job0/vsgrasp-sim.log");
  std::stringstream sl;
  sl << sim_log.rdbuf();
  EXPECT_NE(sl.str().find("realtime"), std::string::npos) << sl.str();
  std::ifstream stats(out / "logs/job0/relay_stats.json");
  std::stringstream js;
  js << stats.rdbuf();
  MeasuredChannel cam;
  ASSERT_TRUE(add_relay_channel(js.str(), "CAMERA_BOTTOM", &cam)) << js.str();
  EXPECT_GT(cam.received, 50u);
  EXPECT_GT(cam.dropped, 0u);
  EXPECT_LT(cam.loss(), 0.2);
  std::ifstream summary(out / "summary.json");
  std::stringstream ss;
  ss << summary.rdbuf();
  nlohmann::json sj;
  ASSERT_NO_THROW(sj = nlohmann::json::parse(ss.str())) << ss.str();
  EXPECT_EQ(sj.at("configuration").at("faults"), nlohmann::json({"CAMERA_BOTTOM*:drop=0.05", "*_COMMAND:drop=0.05"}))
      << ss.str();
  EXPECT_EQ(sj.at("configuration").at("simulator"), "realtime");
  fs::remove_all(out);
}
