// vsgrasp-trials: the trial bookkeeping on synthetic message streams, the
// writers, the gnuplot scripts, argument parsing, and one end-to-end run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/test_support.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/trials/binaries.hpp"
#include "vsgrasp/trials/csv_reader.hpp"
#include "vsgrasp/trials/csv_writer.hpp"
#include "vsgrasp/trials/gnuplot_scripts.hpp"
#include "vsgrasp/trials/job.hpp"
#include "vsgrasp/trials/json_summary.hpp"
#include "vsgrasp/trials/markdown_tables.hpp"
#include "vsgrasp/trials/options.hpp"
#include "vsgrasp/trials/progress.hpp"
#include "vsgrasp/trials/summary.hpp"
#include "vsgrasp/trials/trial_plan.hpp"
#include "vsgrasp/trials/trial_recorder.hpp"

using namespace vsgrasp;
using namespace vsgrasp::trials;
namespace fs = std::filesystem;
using S = servo_status_t;

namespace {

constexpr int64_t kSec = 1000000;

const char* name_of(int8_t s) {
  static const char* names[] = {"IDLE", "ACQUIRE", "BASE_APPROACH", "ARM_PREPARE", "ARM_SERVO", "GRASP",
                                "LIFT", "DONE",    "HOLD",          "FAILED",      "STOPPED"};
  return names[s];
}

servo_status_t status(double t, int8_t state, double et = 0.01, double er = 0.02) {
  servo_status_t m{};
  m.utime = static_cast<int64_t>(std::llround(t * kSec));
  m.state = state;
  m.state_name = name_of(state);
  m.mode = "pbvs";
  m.error[0] = et;
  m.error[3] = er;
  m.error_translation = et;
  m.error_rotation = er;
  m.gain = 0.3;
  m.ncommand = 2;
  m.command_name = {"RElbowRoll", "base_vx"};
  m.command_velocity = {0.25, 0.1};
  m.min_joint_limit_margin = 0.5;
  return m;
}

sim_status_t sim(double t, int8_t outcome = sim_status_t::OUTCOME_NONE) {
  sim_status_t m{};
  m.utime = static_cast<int64_t>(std::llround(t * kSec));
  m.grasp_outcome = outcome;
  return m;
}

TrialSpec spec(int index = 0, const std::string& group = "pbvs") {
  TrialSpec s;
  s.index = index;
  s.group = group;
  s.mode = group == "open-loop" ? "open-loop" : "pbvs";
  s.seed = 10 + index;
  return s;
}

// START at sim 100 s; IDLE at 100.0 (before START), ACQUIRE at 100.1 ...
TrialRecorder successful_trial() {
  TrialRecorder r(spec(), RecorderLimits{120, 4});
  r.start(100 * kSec);
  r.on_servo_status(status(100.0, S::STATE_IDLE));
  r.on_servo_status(status(100.1, S::STATE_ACQUIRE));
  r.on_sim_status(sim(100.2));
  r.on_servo_status(status(101.1, S::STATE_BASE_APPROACH));
  r.on_servo_status(status(105.1, S::STATE_ARM_PREPARE));
  r.on_servo_status(status(107.1, S::STATE_ARM_SERVO, 0.05, 0.1));
  auto s = status(110.1, S::STATE_HOLD);
  s.min_joint_limit_margin = 0.2;
  r.on_servo_status(s);
  r.on_servo_status(status(111.1, S::STATE_ARM_SERVO, 0.004, 0.03));
  r.on_servo_status(status(112.0, S::STATE_ARM_SERVO, 0.002, 0.01));
  r.on_servo_status(status(112.1, S::STATE_GRASP, 0.0015, 0.005));  // not an ARM_SERVO cycle
  r.on_servo_status(status(113.1, S::STATE_LIFT));
  r.on_sim_status(sim(113.5, sim_status_t::OUTCOME_LIFTING));
  r.on_servo_status(status(115.1, S::STATE_DONE));
  EXPECT_EQ(r.phase(), TrialRecorder::Phase::AwaitingVerdict);
  r.on_sim_status(sim(116.0, sim_status_t::OUTCOME_LIFTING));
  EXPECT_FALSE(r.finished());
  r.on_sim_status(sim(117.0, sim_status_t::OUTCOME_SUCCESS));
  return r;
}

}  // namespace

TEST(TrialRecorder, SuccessfulTrialTimesAndErrors) {
  const TrialRecorder rec = successful_trial();
  ASSERT_TRUE(rec.finished());
  const TrialRecord& r = rec.record();
  EXPECT_TRUE(r.success);
  EXPECT_TRUE(r.reached_grasp);
  EXPECT_EQ(r.failure_cause, "");
  EXPECT_NEAR(r.time_to_grasp, 12.0, 1e-9);   // 100.1 -> 112.1
  EXPECT_NEAR(r.total_time, 16.9, 1e-9);      // 100.1 -> 117.0
  EXPECT_NEAR(stage_seconds(r, "ACQUIRE"), 1.0, 1e-9);
  EXPECT_NEAR(stage_seconds(r, "BASE_APPROACH"), 4.0, 1e-9);
  EXPECT_NEAR(stage_seconds(r, "ARM_PREPARE"), 2.0, 1e-9);
  EXPECT_NEAR(stage_seconds(r, "ARM_SERVO"), 3.0 + 1.0, 1e-9);  // 107.1-110.1 and 111.1-112.1
  EXPECT_NEAR(stage_seconds(r, "HOLD"), 1.0, 1e-9);
  EXPECT_NEAR(stage_seconds(r, "GRASP"), 1.0, 1e-9);
  EXPECT_NEAR(stage_seconds(r, "LIFT"), 2.0, 1e-9);
  EXPECT_EQ(stage_seconds(r, "DONE"), 0.0);
  ASSERT_GE(r.stages.size(), 3u);
  EXPECT_EQ(r.stages[0].name, "ACQUIRE");
  EXPECT_EQ(r.stages[1].name, "BASE_APPROACH");
  EXPECT_DOUBLE_EQ(r.final_error_translation, 0.002);  // last ARM_SERVO cycle before GRASP
  EXPECT_DOUBLE_EQ(r.final_error_rotation, 0.01);
  EXPECT_DOUBLE_EQ(r.min_joint_limit_margin, 0.2);
  // One sample per status after START, with the arm velocity by name.
  EXPECT_EQ(r.cycles.size(), 10u);
  EXPECT_NEAR(r.cycles.front().t, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.cycles.front().arm_velocity[3], 0.25);  // RElbowRoll
  EXPECT_DOUBLE_EQ(r.cycles.front().arm_velocity[0], 0.0);
  EXPECT_EQ(outcome_name(r.sim_outcome), "SUCCESS");
}

TEST(TrialRecorder, DoneWithoutSimulatorSuccessIsAFailure) {
  TrialRecorder r(spec(), RecorderLimits{120, 4});
  r.start(10 * kSec);
  r.on_servo_status(status(10.0, S::STATE_ACQUIRE));
  r.on_servo_status(status(11.0, S::STATE_ARM_SERVO));
  r.on_servo_status(status(12.0, S::STATE_GRASP));
  r.on_servo_status(status(13.0, S::STATE_DONE));
  r.on_sim_status(sim(16.9, sim_status_t::OUTCOME_LIFTING));
  EXPECT_FALSE(r.finished());
  r.on_sim_status(sim(17.0, sim_status_t::OUTCOME_LIFTING));  // 4 s after DONE
  ASSERT_TRUE(r.finished());
  EXPECT_FALSE(r.record().success);
  EXPECT_TRUE(r.record().reached_grasp);
  EXPECT_NE(r.record().failure_cause.find("no SUCCESS from the simulator"), std::string::npos);
  EXPECT_NEAR(r.record().total_time, 7.0, 1e-9);
}

TEST(TrialRecorder, ServoFailureReasonIsTheCause) {
  TrialRecorder r(spec(), RecorderLimits{});
  r.start(5 * kSec);
  r.on_servo_status(status(5.0, S::STATE_ACQUIRE));
  auto f = status(8.0, S::STATE_FAILED);
  f.failure_reason = "joint-limit danger: an arm joint is 1.50 deg from its limit";
  r.on_servo_status(f);
  ASSERT_TRUE(r.finished());
  EXPECT_FALSE(r.record().success);
  EXPECT_EQ(r.record().failure_cause, f.failure_reason);
  EXPECT_TRUE(std::isnan(r.record().time_to_grasp));
  EXPECT_TRUE(std::isnan(r.record().final_error_translation));
  EXPECT_NEAR(stage_seconds(r.record(), "ACQUIRE"), 3.0, 1e-9);
  EXPECT_EQ(failure_category(f.failure_reason), "joint-limit danger: an arm joint is # deg from its limit");
}

TEST(TrialRecorder, ImmediateFailureOnStart) {
  TrialRecorder r(spec(), RecorderLimits{});
  r.start(5 * kSec);
  r.on_servo_status(status(5.0, S::STATE_IDLE));
  auto f = status(5.0, S::STATE_FAILED);
  f.failure_reason = "no taught grasp (grasp offset file missing): teach first";
  r.on_servo_status(f);
  ASSERT_TRUE(r.finished());
  EXPECT_EQ(r.record().failure_cause, f.failure_reason);
  EXPECT_TRUE(r.record().stages.empty());
  EXPECT_EQ(r.record().total_time, 0.0);
}

TEST(TrialRecorder, TimeoutIsCountedInSimTime) {
  TrialRecorder r(spec(), RecorderLimits{10, 4});
  r.start(50 * kSec);
  r.on_servo_status(status(50.1, S::STATE_ACQUIRE));
  r.on_servo_status(status(52.0, S::STATE_ARM_SERVO));
  r.on_sim_status(sim(60.0));
  EXPECT_FALSE(r.finished());
  r.on_sim_status(sim(60.2));
  ASSERT_TRUE(r.finished());
  EXPECT_TRUE(r.record().timed_out);
  EXPECT_FALSE(r.record().success);
  EXPECT_EQ(failure_category(r.record().failure_cause), "timeout after # s sim in ARM_SERVO");
  EXPECT_NEAR(stage_seconds(r.record(), "ARM_SERVO"), 8.2, 1e-9);
}

TEST(TrialRecorder, KnockedAndDroppedEndTheTrial) {
  for (int8_t o : {sim_status_t::OUTCOME_KNOCKED, sim_status_t::OUTCOME_DROPPED}) {
    TrialRecorder r(spec(), RecorderLimits{});
    r.start(1 * kSec);
    r.on_servo_status(status(1.0, S::STATE_ARM_SERVO));
    r.on_sim_status(sim(3.0, o));
    ASSERT_TRUE(r.finished());
    EXPECT_FALSE(r.record().success);
    EXPECT_NE(r.record().failure_cause.find(o == sim_status_t::OUTCOME_KNOCKED ? "KNOCKED" : "DROPPED"),
              std::string::npos);
  }
}

TEST(TrialRecorder, OnlyOutcomeSuccessCounts) {
  // Servo DONE and the box lifted, but never OUTCOME_SUCCESS: no success.
  TrialRecorder r(spec(), RecorderLimits{120, 1});
  r.start(0);
  r.on_servo_status(status(0.1, S::STATE_GRASP));
  r.on_servo_status(status(0.2, S::STATE_DONE));
  for (double t = 0.3; t < 2.0; t += 0.1) r.on_sim_status(sim(t, sim_status_t::OUTCOME_LIFTING));
  ASSERT_TRUE(r.finished());
  EXPECT_FALSE(r.record().success);
  // Messages before start() and after the end are ignored.
  TrialRecorder q(spec(), RecorderLimits{});
  q.on_sim_status(sim(1, sim_status_t::OUTCOME_SUCCESS));
  EXPECT_EQ(q.phase(), TrialRecorder::Phase::NotStarted);
  q.abort("processes did not start");
  EXPECT_TRUE(q.finished());
  EXPECT_TRUE(q.record().harness_error);
}

TEST(TrialRecord, ToTrialResultMessage) {
  const TrialRecord r = successful_trial().record();
  const trial_result_t m = to_trial_result(r, 42);
  EXPECT_EQ(m.utime, 42);
  EXPECT_TRUE(m.success);
  EXPECT_EQ(m.seed, 10);
  EXPECT_EQ(m.mode, "pbvs");
  EXPECT_EQ(m.nstages, static_cast<int>(m.stage_name.size()));
  EXPECT_EQ(m.stage_time.size(), m.stage_name.size());
  EXPECT_TRUE(std::isnan(m.gain[0]));  // the servo's own gain
  // It encodes.
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
}

TEST(Options, ParsesEverything) {
  const ParseResult p = parse_trials_arguments({"--trials", "3", "--seed", "7", "--mode", "pbvs", "--jobs", "2",
                                                "--gain", "0.7,0.08,3", "--out", "/tmp/x", "--sweep-linf",
                                                "0.02,0.07,0.1", "--plot-trial", "4", "--timeout-per-trial", "30",
                                                "--keep-logs", "--compare-open-loop"});
  ASSERT_EQ(p.exit_code, -1) << p.output;
  const TrialsOptions& o = p.options;
  EXPECT_EQ(o.trials, 3);
  EXPECT_EQ(o.seed, 7);
  EXPECT_EQ(o.jobs, 2);
  ASSERT_TRUE(o.gain);
  EXPECT_DOUBLE_EQ(o.gain->l0, 0.7);
  EXPECT_DOUBLE_EQ(o.gain->linf, 0.08);
  EXPECT_EQ(o.sweep_linf.size(), 3u);
  EXPECT_EQ(*o.plot_trial, 4);
  EXPECT_DOUBLE_EQ(o.timeout_per_trial, 30);
  EXPECT_TRUE(o.keep_logs);
  EXPECT_TRUE(o.compare_open_loop);
  EXPECT_EQ(campaign_size(o), 15);

  const auto plan = make_plan(o);
  ASSERT_EQ(plan.size(), 15u);
  EXPECT_EQ(plan[0].group, "pbvs");
  EXPECT_EQ(plan[3].group, "open-loop");
  EXPECT_EQ(plan[3].seed, 7);  // same seeds
  EXPECT_EQ(plan[5].seed, 9);
  EXPECT_EQ(plan[6].group, "pbvs linf=0.02");
  EXPECT_TRUE(plan[6].sweep);
  EXPECT_DOUBLE_EQ(plan[6].arm_gain.linf, 0.02);
  EXPECT_DOUBLE_EQ(plan[6].arm_gain.l0, 0.7);
  EXPECT_EQ(plan[14].index, 14);
  EXPECT_EQ(group_names(plan).size(), 5u);
}

TEST(Options, DefaultsAndHelp) {
  const ParseResult p = parse_trials_arguments({"--trials", "1", "--seed", "0", "--mode", "open-loop", "--out", "d"});
  ASSERT_EQ(p.exit_code, -1) << p.output;
  EXPECT_EQ(p.options.jobs, 1);
  EXPECT_FALSE(p.options.gain);
  EXPECT_DOUBLE_EQ(p.options.timeout_per_trial, 120);
  EXPECT_DOUBLE_EQ(p.options.base_gain.linf, 0.07);
  const auto plan = make_plan(p.options);
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_FALSE(plan[0].override_gain);
  const ParseResult h = parse_trials_arguments({"--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.output.find("--sweep-linf"), std::string::npos);
}

TEST(Options, UsageErrorsExitTwo) {
  const std::vector<std::string> base = {"--trials", "2", "--seed", "1", "--out", "d"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return parse_trials_arguments(a);
  };
  EXPECT_EQ(with({}).exit_code, 2);  // --mode missing
  EXPECT_EQ(with({"--mode", "ibvs"}).exit_code, 2);
  EXPECT_EQ(with({"--mode", "pbvs", "--gain", "0.6,0.1"}).exit_code, 2);
  EXPECT_EQ(with({"--mode", "pbvs", "--gain", "0.1,0,3"}).exit_code, 2);  // linf 0 (linf > l0 is a rising schedule)
  EXPECT_EQ(with({"--mode", "pbvs", "--gain", "a,b,c"}).exit_code, 2);
  EXPECT_EQ(with({"--mode", "pbvs", "--sweep-linf", "0.02,x"}).exit_code, 2);
  EXPECT_EQ(with({"--mode", "pbvs", "--sweep-linf", "0.1,0"}).exit_code, 2);  // linf 0 (above l0 is allowed)
  EXPECT_EQ(with({"--mode", "pbvs", "--jobs", "0"}).exit_code, 2);
  EXPECT_EQ(with({"--mode", "pbvs", "--plot-trial", "2"}).exit_code, 2);  // 2 trials: 0..1
  EXPECT_EQ(with({"--mode", "pbvs", "--timeout-per-trial", "0"}).exit_code, 2);
  EXPECT_EQ(with({"--mode", "open-loop", "--compare-open-loop"}).exit_code, 2);
  EXPECT_EQ(with({"--mode", "pbvs", "--bogus"}).exit_code, 2);
  EXPECT_EQ(parse_trials_arguments({"--seed", "1", "--mode", "pbvs", "--out", "d"}).exit_code, 2);
  EXPECT_NE(with({"--mode", "pbvs", "--gain", "0.1,0,3"}).output.find("--gain"), std::string::npos);
  EXPECT_EQ(with({"--mode", "pbvs", "--gain", "0.06,0.1,3", "--sweep-linf", "0.02,0.07,0.1"}).exit_code, -1);  // Table 1
}

namespace {

std::vector<TrialRecord> campaign() {
  std::vector<TrialRecord> v;
  TrialRecord a = successful_trial().record();
  v.push_back(a);
  TrialRecord b;
  b.spec = spec(1);
  b.failure_cause = "time-out in ARM_SERVO after 30.0 s";
  b.total_time = 40;
  v.push_back(b);
  TrialRecord c;
  c.spec = spec(2, "open-loop");
  c.reached_grasp = true;
  c.time_to_grasp = 3.0;
  c.total_time = 5.0;
  c.final_error_translation = 0.02;
  c.final_error_rotation = 0.1;
  c.failure_cause = "hand closed on nothing (RHand 0.021)";
  v.push_back(c);
  TrialRecord d;
  d.spec = spec(3, "open-loop");
  d.harness_error = true;
  d.failure_cause = "vsgrasp-sim exited with 1, \"oops\"";
  v.push_back(d);
  return v;
}

}  // namespace

TEST(Summary, PerGroupStatistics) {
  const auto groups = summarise(campaign());
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].group, "pbvs");
  EXPECT_EQ(groups[0].n, 2);
  EXPECT_EQ(groups[0].successes, 1);
  EXPECT_DOUBLE_EQ(groups[0].success_rate, 0.5);
  EXPECT_NEAR(groups[0].time_to_grasp.mean, 12.0, 1e-9);
  EXPECT_NEAR(groups[0].final_error_mm.mean, 2.0, 1e-9);
  EXPECT_EQ(groups[0].failure_causes.at("time-out in ARM_SERVO after # s"), 1);
  EXPECT_EQ(groups[1].n, 1);  // the harness error is not counted
  EXPECT_EQ(groups[1].harness_errors, 1);
  EXPECT_EQ(groups[1].failure_causes.at("hand closed on nothing (RHand #)"), 1);
  const Stats s = stats_of({3, 1, kNaN, 2, 10});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
}

TEST(Writers, TrialsCsvReadsBackRowByRow) {
  std::ostringstream os;
  write_trials_csv(os, campaign());
  std::istringstream is(os.str());
  std::vector<CsvRow> rows;
  ASSERT_NO_THROW(rows = read_csv(is)) << os.str();  // every row as many fields as the header
  ASSERT_EQ(rows.size(), 4u);
  const CsvRow& a = rows[0];  // successful_trial()
  EXPECT_EQ(a.at("trial"), "0");
  EXPECT_EQ(a.at("group"), "pbvs");
  EXPECT_EQ(a.at("mode"), "pbvs");
  EXPECT_EQ(a.at("seed"), "10");
  EXPECT_EQ(a.at("success"), "1");
  EXPECT_EQ(a.at("reached_grasp"), "1");
  EXPECT_DOUBLE_EQ(std::stod(a.at("time_to_grasp_s")), 12.0);
  EXPECT_DOUBLE_EQ(std::stod(a.at("total_time_s")), 16.9);
  EXPECT_DOUBLE_EQ(std::stod(a.at("final_error_mm")), 2.0);
  EXPECT_NEAR(std::stod(a.at("final_error_deg")), 0.01 * 180 / M_PI, 1e-6);
  EXPECT_EQ(a.at("final_state"), "DONE");
  EXPECT_EQ(a.at("sim_outcome"), "SUCCESS");
  EXPECT_EQ(a.at("failure_cause"), "");
  EXPECT_DOUBLE_EQ(std::stod(a.at("time_ARM_SERVO_s")), 4.0);
  EXPECT_DOUBLE_EQ(std::stod(a.at("time_HOLD_s")), 1.0);
  const CsvRow& b = rows[1];  // a time-out: no time to grasp
  EXPECT_EQ(b.at("success"), "0");
  EXPECT_EQ(b.at("time_to_grasp_s"), "");
  EXPECT_EQ(b.at("failure_category"), "time-out in ARM_SERVO after # s");
  EXPECT_EQ(b.at("failure_cause"), "time-out in ARM_SERVO after 30.0 s");
  EXPECT_EQ(rows[2].at("group"), "open-loop");
  EXPECT_EQ(rows[2].at("failure_cause"), "hand closed on nothing (RHand 0.021)");
  // A cause with a comma and quotes survives the quoting.
  EXPECT_EQ(rows[3].at("harness_error"), "1");
  EXPECT_EQ(rows[3].at("failure_cause"), "vsgrasp-sim exited with 1, \"oops\"");
  EXPECT_EQ(csv_number(kNaN), "");

  std::ostringstream cyc;
  write_cycles_csv(cyc, campaign()[0]);
  std::istringstream cis(cyc.str());
  std::vector<CsvRow> cycles;
  ASSERT_NO_THROW(cycles = read_csv(cis)) << cyc.str();
  ASSERT_EQ(cycles.size(), 10u);  // one per servo status after START
  EXPECT_DOUBLE_EQ(std::stod(cycles[0].at("t_s")), 0.0);
  EXPECT_EQ(cycles[0].at("state"), std::to_string(S::STATE_ACQUIRE));
  EXPECT_DOUBLE_EQ(std::stod(cycles[0].at("v_RElbowRoll")), 0.25);
  EXPECT_DOUBLE_EQ(std::stod(cycles[0].at("v_RShoulderPitch")), 0.0);
  EXPECT_DOUBLE_EQ(std::stod(cycles[0].at("gain")), 0.3);
}

TEST(Writers, SummaryJsonParsesWithEveryFieldAndValue) {
  TrialsOptions o;
  o.trials = 2;
  o.sweep_linf = {0.02};
  CampaignInfo info{4, 4, false, 12.5, "2024-01-01T00:00:00+0000"};
  auto records = campaign();
  TrialRecord s = records[0];
  s.spec.group = "pbvs linf=0.02";
  s.spec.sweep = true;
  s.spec.linf = 0.02;
  s.spec.override_gain = true;
  records.push_back(s);
  std::ostringstream os;
  write_summary_json(os, o, summarise(records), info);
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(os.str())) << os.str();

  const auto& c = j.at("configuration");
  EXPECT_EQ(c.at("trials"), 2);
  EXPECT_EQ(c.at("seed"), o.seed);
  EXPECT_EQ(c.at("mode"), o.mode);
  EXPECT_EQ(c.at("jobs"), o.jobs);
  EXPECT_TRUE(c.at("arm_gain").is_null());  // no --gain
  EXPECT_EQ(c.at("base_gain"), nlohmann::json::parse("[0.6, 0.07, 3]"));
  EXPECT_EQ(c.at("sweep_linf"), nlohmann::json::parse("[0.02]"));
  EXPECT_DOUBLE_EQ(c.at("timeout_per_trial_s").get<double>(), o.timeout_per_trial);
  EXPECT_EQ(c.at("keep_logs"), false);
  EXPECT_EQ(c.at("simulator"), "lockstep");
  EXPECT_TRUE(c.at("faults").is_array() && c.at("faults").empty());
  EXPECT_EQ(c.at("profile"), "lab");
  EXPECT_EQ(c.at("start"), "lab");  // no --start: the profile's own
  EXPECT_EQ(c.at("disturb"), "");
  EXPECT_NE(c.at("success_criterion").get<std::string>().find("OUTCOME_SUCCESS"), std::string::npos);

  EXPECT_EQ(j.at("campaign"), nlohmann::json::parse(R"j({"planned": 4, "completed": 4, "interrupted": false,
      "wall_seconds": 12.5, "started": "2024-01-01T00:00:00+0000"})j"));

  const auto& modes = j.at("modes");
  ASSERT_EQ(modes.size(), 2u) << modes.dump(2);
  // pbvs: the successful trial (12 s to grasp, 2 mm / 0.01 rad, 4 s of ARM_SERVO)
  // and a time-out.
  const auto& p = modes.at("pbvs");
  EXPECT_EQ(p.at("group"), "pbvs");
  EXPECT_EQ(p.at("mode"), "pbvs");
  EXPECT_TRUE(p.at("arm_gain").is_null());
  EXPECT_FALSE(p.contains("linf"));  // only sweep groups have one
  EXPECT_EQ(p.at("n"), 2);
  EXPECT_EQ(p.at("successes"), 1);
  EXPECT_DOUBLE_EQ(p.at("success_rate").get<double>(), 0.5);
  EXPECT_EQ(p.at("reached_grasp"), 1);
  EXPECT_EQ(p.at("harness_errors"), 0);
  EXPECT_EQ(p.at("time_to_grasp").at("n"), 1);
  EXPECT_NEAR(p.at("time_to_grasp").at("mean").get<double>(), 12.0, 1e-6);
  EXPECT_NEAR(p.at("time_to_grasp").at("median").get<double>(), 12.0, 1e-6);
  EXPECT_NEAR(p.at("final_error").at("mean_mm").get<double>(), 2.0, 1e-6);
  EXPECT_NEAR(p.at("final_error").at("mean_deg").get<double>(), 0.01 * 180 / M_PI, 1e-6);
  EXPECT_NEAR(p.at("convergence_time").at("mean").get<double>(), 4.0, 1e-6);
  EXPECT_EQ(p.at("total_time").at("n"), 2);
  EXPECT_NEAR(p.at("total_time").at("mean").get<double>(), (16.9 + 40) / 2, 1e-6);
  EXPECT_EQ(p.at("failure_causes"), nlohmann::json::parse(R"j({"time-out in ARM_SERVO after # s": 1})j"));
  // open loop: one trial that closed on nothing; the harness error is not counted.
  const auto& ol = modes.at("open-loop");
  EXPECT_EQ(ol.at("n"), 1);
  EXPECT_EQ(ol.at("successes"), 0);
  EXPECT_DOUBLE_EQ(ol.at("success_rate").get<double>(), 0.0);
  EXPECT_EQ(ol.at("reached_grasp"), 1);
  EXPECT_EQ(ol.at("harness_errors"), 1);
  EXPECT_NEAR(ol.at("time_to_grasp").at("mean").get<double>(), 3.0, 1e-6);
  EXPECT_NEAR(ol.at("final_error").at("median_mm").get<double>(), 20.0, 1e-6);
  EXPECT_NEAR(ol.at("final_error").at("median_deg").get<double>(), 0.1 * 180 / M_PI, 1e-6);
  EXPECT_EQ(ol.at("failure_causes"), nlohmann::json::parse(R"j({"hand closed on nothing (RHand #)": 1})j"));

  const auto& sweep = j.at("sweep");
  ASSERT_EQ(sweep.size(), 1u);
  EXPECT_EQ(sweep[0].at("group"), "pbvs linf=0.02");
  EXPECT_DOUBLE_EQ(sweep[0].at("linf").get<double>(), 0.02);
  EXPECT_EQ(sweep[0].at("arm_gain"), nlohmann::json::parse("[0.6, 0.1, 3]"));  // override_gain: the spec's arm_gain
  EXPECT_EQ(sweep[0].at("n"), 1);
  EXPECT_DOUBLE_EQ(sweep[0].at("success_rate").get<double>(), 1.0);
  EXPECT_TRUE(sweep[0].at("failure_causes").empty());

  // Strings read back as they were, a missing number is null, and bytes that
  // are not UTF-8 do not break the file.
  const std::string odd = "a\"b\\\n\t\x01 \xc3\xa9";
  std::ostringstream os2;
  write_summary_json(os2, o, {}, CampaignInfo{1, 0, true, kNaN, odd});
  nlohmann::json j2;
  ASSERT_NO_THROW(j2 = nlohmann::json::parse(os2.str())) << os2.str();
  EXPECT_EQ(j2.at("campaign").at("started").get<std::string>(), odd);
  EXPECT_TRUE(j2.at("campaign").at("wall_seconds").is_null());
  EXPECT_TRUE(j2.at("modes").is_object() && j2.at("modes").empty());
  EXPECT_TRUE(j2.at("sweep").is_array() && j2.at("sweep").empty());
  std::ostringstream os3;
  write_summary_json(os3, o, {}, CampaignInfo{1, 0, true, 1.0 / 3, "bad \xff byte"});
  nlohmann::json j3;
  ASSERT_NO_THROW(j3 = nlohmann::json::parse(os3.str())) << os3.str();
  EXPECT_EQ(j3.at("campaign").at("started").get<std::string>(), "bad \xef\xbf\xbd byte");
  EXPECT_DOUBLE_EQ(j3.at("campaign").at("wall_seconds").get<double>(), 1.0 / 3);
}

TEST(Writers, MarkdownTables) {
  TrialsOptions o;
  o.trials = 2;
  auto records = campaign();
  TrialRecord s = records[0];
  s.spec.group = "pbvs linf=0.07";
  s.spec.sweep = true;
  s.spec.linf = 0.07;
  records.push_back(s);
  std::ostringstream os;
  write_summary_markdown(os, o, summarise(records), CampaignInfo{5, 5, false, 1, "now"}, {"plots/a.png"});
  const std::string md = os.str();
  EXPECT_NE(md.find("| method | time to grasp (s) | success rate | sensitivity / failure causes |"), std::string::npos);
  EXPECT_NE(md.find("| PBVS (sim) | 12.0 (median 12.0) | 1 of 2 (50%) | time-out in ARM_SERVO after # s (1) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| linf | final error (mm) | final error (deg) | convergence time (s) | success rate |"),
            std::string::npos);
  EXPECT_NE(md.find("| 0.070 | 2.0 (median 2.0) |"), std::string::npos) << md;
  EXPECT_NE(md.find("72% (18 of 25)"), std::string::npos);
  EXPECT_NE(md.find("![plots/a.png](plots/a.png)"), std::string::npos);
  EXPECT_NE(md.find("1 trial(s) could not be run"), std::string::npos);
  EXPECT_EQ(format_rate(0, 0), "-");
  EXPECT_NE(md.find("World: profile lab, start lab's own, disturbances none, servo settings vsgrasp-servo's servo.yaml."),
            std::string::npos)
      << md;
  o.profile = "paper";
  o.start = "lab";
  o.disturb = "push";
  o.servo_config = "follow.yaml";
  std::ostringstream os2;
  write_summary_markdown(os2, o, {}, CampaignInfo{0, 0, false, 0, "now"}, {});
  EXPECT_NE(os2.str().find("World: profile paper, start lab, disturbances push, servo settings follow.yaml."),
            std::string::npos)
      << os2.str();
}

TEST(Gnuplot, TerminalChoiceAndScripts) {
  EXPECT_EQ(choose_png_terminal("   png  PNG images using libgd\n   pngcairo  png terminal based on cairo\n"),
            "pngcairo");
  EXPECT_EQ(choose_png_terminal("   png  PNG images using libgd\n   dumb  ascii art\n"), "png");
  EXPECT_EQ(choose_png_terminal("   dumb  ascii art\n"), "");
  PlotRequest p{"/tmp/it's.dat", "/tmp/out.png", "pngcairo", "trial 0"};
  const std::string e = error_plot_script(p);
  EXPECT_NE(e.find("set terminal pngcairo"), std::string::npos);
  EXPECT_NE(e.find("set output '/tmp/out.png'"), std::string::npos);
  EXPECT_NE(e.find("'/tmp/it''s.dat' using 1:2"), std::string::npos);
  EXPECT_NE(e.find("using 1:9 axes x1y2"), std::string::npos);
  const std::string v = velocity_plot_script(p);
  EXPECT_NE(v.find("using 1:14 with lines lw 2 title 'RWristYaw'"), std::string::npos);

  bool arm_only = false;
  std::ostringstream d;
  EXPECT_EQ(write_plot_data(d, successful_trial().record(), &arm_only), 3);  // 3 ARM_SERVO cycles
  EXPECT_TRUE(arm_only);
  TrialRecord none = successful_trial().record();
  for (auto& c : none.cycles) c.state = S::STATE_ACQUIRE;
  std::ostringstream d2;
  EXPECT_EQ(write_plot_data(d2, none, &arm_only), 10);
  EXPECT_FALSE(arm_only);
}

TEST(Gnuplot, RendersPngsWhenGnuplotIsThere) {
  const std::string term = detect_png_terminal();
  if (term.empty()) GTEST_SKIP() << "no gnuplot with a PNG terminal";
  const fs::path dir = fs::temp_directory_path() / ("vsgrasp_trials_gp_" + std::to_string(getpid()));
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "t.dat");
    write_plot_data(f, successful_trial().record(), nullptr);
  }
  for (int k = 0; k < 2; ++k) {
    PlotRequest p{(dir / "t.dat").string(), (dir / ("p" + std::to_string(k) + ".png")).string(), term, "test"};
    {
      std::ofstream f(dir / "p.gp");
      f << (k == 0 ? error_plot_script(p) : velocity_plot_script(p));
    }
    EXPECT_TRUE(run_gnuplot((dir / "p.gp").string(), (dir / "gp.log").string()));
    std::ifstream png(p.png_file, std::ios::binary);
    char magic[4] = {};
    png.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  }
  fs::remove_all(dir);
}

TEST(Job, UrlsCommandsAndMessages) {
  EXPECT_NE(job_lcm_url(0, 1234), job_lcm_url(1, 1234));
  EXPECT_NE(job_lcm_url(0, 1234), job_lcm_url(0, 1235));
  EXPECT_EQ(job_lcm_url(2, 0), "udpm://239.255.76.67:7702?ttl=0");
  std::vector<std::string> missing;
  const auto cmds = job_process_commands("/nonexistent", "udpm://x", &missing);
  EXPECT_EQ(cmds.size() + missing.size(), 4u);
  const auto built = job_process_commands(vsgrasp::test::binary_path(""), "udpm://u", nullptr);
  for (const auto& c : built) {
    EXPECT_NE(std::find(c.argv.begin(), c.argv.end(), "udpm://u"), c.argv.end());
    if (c.name == "vsgrasp-sim") EXPECT_EQ(c.argv[1], "--lockstep");
    else EXPECT_EQ(c.argv.back(), "--sim-time");
  }
  JobNetwork slow;
  slow.lockstep_timeout = 4;
  for (const auto& c : job_process_commands(vsgrasp::test::binary_path(""), "udpm://u", nullptr, slow)) {
    const auto at = std::find(c.argv.begin(), c.argv.end(), "--lockstep-timeout");
    if (c.name != "vsgrasp-sim") {
      EXPECT_EQ(at, c.argv.end()) << c.name;
      continue;
    }
    ASSERT_NE(at, c.argv.end());
    ASSERT_NE(at + 1, c.argv.end());
    EXPECT_DOUBLE_EQ(std::stod(*(at + 1)), 4.0);
  }
  JobNetwork configured;
  configured.servo_config = "/tmp/sweep_servo.yaml";
  for (const auto& c : job_process_commands(vsgrasp::test::binary_path(""), "udpm://u", nullptr, configured)) {
    const auto at = std::find(c.argv.begin(), c.argv.end(), "--config");
    if (c.name != "vsgrasp-servo") {
      EXPECT_EQ(at, c.argv.end()) << c.name;
      continue;
    }
    ASSERT_NE(at, c.argv.end());
    ASSERT_NE(at + 1, c.argv.end());
    EXPECT_EQ(*(at + 1), "/tmp/sweep_servo.yaml");
  }
  const auto l = logger_command("/usr/bin/lcm-logger", "udpm://u", "/tmp/t.lcmlog");
  EXPECT_EQ(l.argv[1], "--lcm-url=udpm://u");

  const sim_control_t r = make_sim_reset(17, 5);
  EXPECT_EQ(r.command, sim_control_t::COMMAND_RESET);
  EXPECT_EQ(r.seed, 17);
  EXPECT_TRUE(r.scenario.randomise);
  EXPECT_TRUE(std::isnan(r.scenario.box_mass));
  TrialSpec s = spec();
  servo_control_t start = make_servo_control(servo_control_t::COMMAND_START, s, 0);
  EXPECT_EQ(start.mode, "pbvs");
  EXPECT_FALSE(start.override_gain);
  s.override_gain = true;
  s.arm_gain = Gain{0.6, 0.02, 3};
  s.base_gain = kDefaultBaseGain;
  start = make_servo_control(servo_control_t::COMMAND_START, s, 0);
  EXPECT_TRUE(start.override_gain);
  EXPECT_DOUBLE_EQ(start.arm_gain[1], 0.02);
  EXPECT_DOUBLE_EQ(start.base_gain[1], 0.07);
  EXPECT_EQ(make_servo_control(servo_control_t::COMMAND_RESET, s, 0).mode, "");
}

TEST(Misc, BinariesAndProgress) {
  const fs::path dir = fs::temp_directory_path() / ("vsgrasp_trials_bin_" + std::to_string(getpid()));
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  {
    std::ofstream(dir / "b" / "tool") << "#!/bin/sh\n";
  }
  fs::permissions(dir / "b" / "tool", fs::perms::owner_all);
  EXPECT_EQ(find_binary("tool", (dir / "a").string(), "/nowhere:" + (dir / "b").string()),
            (dir / "b" / "tool").string());
  EXPECT_EQ(find_binary("tool", (dir / "b").string(), ""), (dir / "b" / "tool").string());
  EXPECT_EQ(find_binary("nothing", (dir / "a").string(), (dir / "b").string()), "");
  fs::remove_all(dir);
  EXPECT_FALSE(self_dir().empty());

  EXPECT_EQ(progress_bar(5, 10, 3, 80, 10).substr(0, 12), "[#####-----]");
  EXPECT_NE(progress_bar(5, 10, 3, 80, 10).find("about 1m20s left"), std::string::npos);
  const std::string line = trial_line(successful_trial().record(), 1, 2);
  EXPECT_NE(line.find("SUCCESS, 12.0 s to grasp"), std::string::npos) << line;
}

// The whole runner on one trial, seed 3, which grasps (in lockstep, a few tens of seconds of sim
// time and of wall time): it must succeed by the simulator's verdict
// (SIM_STATUS OUTCOME_SUCCESS: the box lifted 5 cm and held), as trials.csv,
// summary.json and summary.md report it. The suite's short end-to-end grasp.
TEST(TrialsProcess, OneTrialEndToEndSucceeds) {
  for (const char* b : {"vsgrasp-trials", "vsgrasp-sim", "vsgrasp-hand-tracker", "vsgrasp-object-tracker",
                        "vsgrasp-servo"})
    ASSERT_EQ(access(vsgrasp::test::binary_path(b).c_str(), X_OK), 0) << b << " not built (a dependency of test_trials)";
  const fs::path out = fs::temp_directory_path() / ("vsgrasp_trials_e2e_" + std::to_string(getpid()));
  fs::remove_all(out);
  const auto t0 = std::chrono::steady_clock::now();
  vsgrasp::test::Subprocess p({vsgrasp::test::binary_path("vsgrasp-trials"), "--trials", "1", "--jobs", "1", "--seed",
                               "3", "--mode", "pbvs", "--out", out.string(), "--timeout-per-trial", "60",
                               "--startup-timeout", std::to_string(60 * vsgrasp::test::kTimeoutFactor),
                               "--lockstep-timeout", std::to_string(1.0 * vsgrasp::test::kTimeoutFactor), "--keep-logs",
                               "--no-plots", "--lcm-url", vsgrasp::test::private_lcm_url()});
  const int wait_s = 150 * vsgrasp::test::kTimeoutFactor;
  const int rc = p.wait(std::chrono::seconds(wait_s));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_NE(rc, -1) << "still running after " << wait_s << " s:\n" << p.output();
  EXPECT_EQ(rc, 0) << p.output();
  std::cout << "end to end: " << wall << " s wall\n";
  for (const char* f : {"trials.csv", "summary.json", "summary.md", "cycles/trial0.csv", "logs/job0/vsgrasp-sim.log",
                        "logs/job0/vsgrasp-servo.log", "logs/trial0.lcmlog"})
    EXPECT_TRUE(fs::exists(out / f)) << f << "\n" << p.output();
  auto servo_log = [&] {
    std::ifstream f(out / "logs/job0/vsgrasp-servo.log");
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string s = ss.str();
    return "servo log (end):\n" + s.substr(s.size() > 3000 ? s.size() - 3000 : 0);
  };

  std::ifstream csv(out / "trials.csv");
  std::vector<CsvRow> rows;
  ASSERT_NO_THROW(rows = read_csv(csv));
  ASSERT_EQ(rows.size(), 1u) << p.output();
  const CsvRow& r = rows[0];
  EXPECT_EQ(r.at("trial"), "0");
  EXPECT_EQ(r.at("mode"), "pbvs");
  EXPECT_EQ(r.at("seed"), "3");
  EXPECT_EQ(r.at("harness_error"), "0") << r.at("failure_cause") << "\n" << p.output();
  EXPECT_EQ(r.at("timed_out"), "0") << r.at("failure_cause") << "\n" << servo_log();
  EXPECT_EQ(r.at("sim_outcome"), "SUCCESS") << r.at("failure_cause") << "\n" << servo_log();
  EXPECT_EQ(r.at("success"), "1") << r.at("failure_cause") << "\n" << servo_log();
  EXPECT_EQ(r.at("reached_grasp"), "1");
  EXPECT_EQ(r.at("failure_cause"), "");
  ASSERT_FALSE(r.at("box_lift_mm").empty());
  EXPECT_GE(std::stod(r.at("box_lift_mm")), 50.0);  // the simulator's criterion: lifted 5 cm
  ASSERT_FALSE(r.at("time_to_grasp_s").empty());
  EXPECT_LT(std::stod(r.at("time_to_grasp_s")), 60.0);
  std::printf("seed 3: %s s to grasp, final error %s mm %s deg, box lifted %s mm\n", r.at("time_to_grasp_s").c_str(),
              r.at("final_error_mm").c_str(), r.at("final_error_deg").c_str(), r.at("box_lift_mm").c_str());

  std::ifstream js(out / "summary.json");
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(js));
  EXPECT_EQ(j.at("configuration").at("seed"), 3);
  EXPECT_EQ(j.at("campaign").at("completed"), 1);
  const auto& pbvs = j.at("modes").at("pbvs");
  EXPECT_EQ(pbvs.at("n"), 1) << pbvs.dump(2);
  EXPECT_EQ(pbvs.at("successes"), 1) << pbvs.dump(2);
  EXPECT_DOUBLE_EQ(pbvs.at("success_rate").get<double>(), 1.0);
  EXPECT_EQ(pbvs.at("harness_errors"), 0);
  EXPECT_TRUE(pbvs.at("failure_causes").empty()) << pbvs.dump(2);

  std::ifstream md(out / "summary.md");
  std::stringstream mds;
  mds << md.rdbuf();
  EXPECT_NE(mds.str().find("| PBVS (sim) |"), std::string::npos) << mds.str();
  EXPECT_NE(mds.str().find("1 of 1 (100%)"), std::string::npos) << mds.str();
  fs::remove_all(out);
}
