// docs/results.md's generator (tools/results) on tiny synthetic campaign
// folders written here with vsgrasp-trials' own writers, and the loop-latency
// bookkeeping of vsgrasp-trials --latency: no campaign is run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/results/figure_plots.hpp"
#include "vsgrasp/results/results_page.hpp"
#include "support/test_support.hpp"
#include "vsgrasp/trials/csv_writer.hpp"
#include "vsgrasp/trials/job.hpp"
#include "vsgrasp/trials/latency_json.hpp"
#include "vsgrasp/trials/loop_latency.hpp"
#include "vsgrasp/trials/loop_latency_probe.hpp"
#include "vsgrasp/trials/options.hpp"
#include "vsgrasp/trials/trial_plan.hpp"

using namespace vsgrasp;
using namespace vsgrasp::results;
using trials::TrialRecord;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("vsgrasp_test_results_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

TrialRecord trial(int index, const std::string& group, int64_t seed, bool success, double ttg, double err_mm,
                  double arm_servo_s) {
  TrialRecord r;
  r.spec.index = index;
  r.spec.group = group;
  r.spec.mode = group == "open-loop" ? "open-loop" : "pbvs";
  r.spec.seed = seed;
  r.success = success;
  r.reached_grasp = std::isfinite(ttg);
  r.time_to_grasp = ttg;
  r.final_error_translation = err_mm * 1e-3;
  r.final_error_rotation = err_mm * 0.5 * M_PI / 180;  // half as many degrees as millimetres
  r.failure_cause = success ? "" : "the servo timed out in ARM_SERVO after 30 s";
  r.stages = {{"ACQUIRE", 0.5}, {"BASE_APPROACH", 2.0}, {"ARM_PREPARE", 1.0}, {"ARM_SERVO", arm_servo_s}};
  r.wall_seconds = 6.0;
  r.reset_wall_seconds = 0.5;
  return r;
}

void write_campaign(const fs::path& dir, const std::vector<TrialRecord>& rs, const std::string& command,
                    double wall_seconds = 0, int jobs = 2) {
  fs::create_directories(dir / "cycles");
  std::ofstream(dir / "trials.csv") << [&] {
    std::ostringstream os;
    trials::write_trials_csv(os, rs);
    return os.str();
  }();
  std::ofstream(dir / "command.txt") << command << "\n";
  if (wall_seconds > 0) {
    report::Json j;
    j["configuration"] = {{"jobs", jobs}};
    j["campaign"] = {{"wall_seconds", wall_seconds}, {"completed", static_cast<int>(rs.size())}};
    std::ofstream f(dir / "summary.json");
    report::write_json(f, j);
  }
}

// A sweep of three linf values: errors (mm) and convergence times (s) per row.
std::vector<TrialRecord> sweep(const std::array<double, 3>& err, const std::array<double, 3>& conv) {
  std::vector<TrialRecord> rs;
  const double linf[3] = {0.02, 0.07, 0.1};
  int k = 0;
  for (int g = 0; g < 3; ++g)
    for (int i = 0; i < 3; ++i) {
      TrialRecord r = trial(k++, "pbvs linf=" + std::to_string(linf[g]), 1000 + i, true, 10 + conv[g],
                            err[g] + 0.1 * (i - 1), conv[g] + 0.2 * (i - 1));
      r.spec.override_gain = true;
      r.spec.sweep = true;
      r.spec.arm_gain = {0.06, linf[g], 3};
      rs.push_back(r);
    }
  return rs;
}

ResultsInputs inputs(const fs::path& runs) {
  ResultsInputs in;
  in.runs = runs.string();
  in.figures_dir = (runs / "figures").string();
  in.figures_link = "results";
  in.plots = false;
  return in;
}

std::string page_of(const ResultsInputs& in) {
  std::string tmpl = "# R\n\nprose stays\n";
  for (const auto& s : section_names()) tmpl += "<!-- results: " + s + " -->\n";
  std::vector<std::string> unknown;
  const std::string page = render_page(tmpl, in, &unknown);
  EXPECT_TRUE(unknown.empty());
  return page;
}

}  // namespace

TEST(ResultsPage, Table1ShowsThePapersTrendAndTheOwnScheduleRow) {
  TempDir d;
  write_campaign(d.path / "table1", sweep({1.0, 2.0, 3.0}, {9.0, 6.0, 4.0}), "vsgrasp-trials --sweep-linf 0.02,0.07,0.1");
  write_campaign(d.path / "table2-lab",
                 {trial(0, "pbvs", 1000, true, 12, 0.8, 3), trial(1, "pbvs", 1001, true, 14, 1.2, 4),
                  trial(2, "pbvs", 1002, false, NAN, NAN, 30), trial(3, "open-loop", 1000, false, 8, 9, 0),
                  trial(4, "open-loop", 1001, true, 8, 3, 0), trial(5, "open-loop", 1002, false, 8, 12, 0)},
                 "vsgrasp-trials --compare-open-loop", 120.0);
  const std::string page = page_of(inputs(d.path));
  EXPECT_NE(page.find("prose stays"), std::string::npos);
  EXPECT_EQ(page.find("<!-- results:"), std::string::npos) << page;
  // Medians of each swept row (errors 0.9/1.0/1.1 -> 1.0), the paper's numbers beside them.
  EXPECT_NE(page.find("| 0.06, 0.02, 3 | 1.0 | 0.50 | 3 of 3 (100%) | 9.0 | 19.0 | 3 of 3 (100%) | 1 mm, 1 deg, 30 s |"), std::string::npos)
      << page;
  EXPECT_NE(page.find("| 0.06, 0.10, 3 | 3.0 | 1.50 | 3 of 3 (100%) | 4.0 | 14.0 | 3 of 3 (100%) | 6 mm, 8 deg, 12 s |"), std::string::npos);
  EXPECT_NE(page.find("the servo's own schedule (servo.yaml), seeds 1000..1002 | 1.2 |"), std::string::npos) << page;
  EXPECT_NE(page.find("**shows** here"), std::string::npos);
  EXPECT_NE(page.find("Command: `vsgrasp-trials --sweep-linf 0.02,0.07,0.1`"), std::string::npos);
  // Table 2: both groups on the same seeds, the failure causes counted, the paper's rows.
  EXPECT_NE(page.find("| PBVS (sim) | 2 of 3 (67%) | 14.0 | 1.2, 0.60 | the servo timed out in ARM_SERVO after # s (1) |"),
            std::string::npos)
      << page;
  EXPECT_NE(page.find("| Open loop, nominal model (sim) | 1 of 3 (33%) | 8.0 |"), std::string::npos);
  EXPECT_NE(page.find("| MoveIt only (paper, real Pepper) | 23.2% |"), std::string::npos);
  // The paper profile was not run: said so, not left out silently.
  EXPECT_NE(page.find("Not measured yet: Table 2 for the paper profile"), std::string::npos);
  // Stage medians over the PBVS trials that reached GRASP (the project's percentile: of two values the upper one).
  EXPECT_NE(page.find("| `lab` | 2 PBVS that reached GRASP | 0.50 s | 2.00 s | 1.00 s | 4.00 s |"), std::string::npos)
      << page;
  // Throughput: 6 trials in 120 s wall -> 33.3 min per 100; PBVS: mean 6 s x 100 / 2 jobs = 5 min.
  EXPECT_NE(page.find("per 100 trials | 33.3 min |"), std::string::npos) << page;
  EXPECT_NE(page.find("3 trials) | 5.0 min: **met** | under 15 min |"), std::string::npos) << page;
}

TEST(ResultsPage, Table1SaysWhenTheTrendDoesNotShow) {
  TempDir d;
  // Faster with linf, but the error falls: only half the trend.
  write_campaign(d.path / "table1", sweep({3.0, 2.0, 1.0}, {9.0, 6.0, 4.0}), "x");
  const std::string t1 = table1_section(inputs(d.path));
  EXPECT_NE(t1.find("**half shows**: higher linf converges faster"), std::string::npos) << t1;
  EXPECT_TRUE(sweep_trend({0.1, 0.02, 0.07}, {4, 9, 6}, {3, 1, 2}).faster);  // sorted by linf first
  EXPECT_TRUE(sweep_trend({0.1, 0.02, 0.07}, {4, 9, 6}, {3, 1, 2}).less_precise);
  // No row converged: every trial timed out in ARM_SERVO; the errors at the time-out are reported, the trend is not.
  std::vector<TrialRecord> slow = sweep({9.0, 7.0, 5.0}, {60.0, 60.0, 60.0});
  for (auto& r : slow) {
    r.reached_grasp = false;
    r.success = false;
    r.time_to_grasp = NAN;
    r.failure_cause = "time-out in ARM_SERVO after 60.1 s";
  }
  write_campaign(d.path / "table1", slow, "x");
  const std::string t2 = table1_section(inputs(d.path));
  EXPECT_NE(t2.find("| 0.06, 0.07, 3 | 7.0 | 3.50 | 0 of 3 (0%) | none (60 s in ARM_SERVO) | - | 0 of 3 (0%) |"),
            std::string::npos)
      << t2;
  EXPECT_NE(t2.find("**cannot show**: no swept trial converged"), std::string::npos);
  EXPECT_NE(t2.find("the error does not grow at each step with linf"), std::string::npos);
  const Trend none = sweep_trend({0.02, 0.07, 0.1}, {5, 6, 5}, {2, 1, 2});
  EXPECT_FALSE(none.faster);
  EXPECT_FALSE(none.less_precise);
}

TEST(ResultsPage, MissingInputsAreNamedNotInvented) {
  TempDir d;
  const std::string page = page_of(inputs(d.path));
  for (const char* what : {"the linf sweep", "Table 2 for the lab profile", "stage times", "Fig. 2", "Fig. 4 and 5",
                           "the loop latency", "throughput"})
    EXPECT_NE(page.find(std::string("Not measured yet: ") + what), std::string::npos) << what << "\n" << page;
  EXPECT_EQ(page.find("| PBVS (sim) |"), std::string::npos);
}

TEST(ResultsPage, MarkerlessBesideTheRoundelsOnTheSameSeeds) {
  TempDir d;
  const ResultsInputs in = inputs(d.path);
  EXPECT_NE(markerless_section(in).find("Not measured yet: the grasps without markers"), std::string::npos);
  write_campaign(d.path / "table2-lab",
                 {trial(0, "pbvs", 1000, true, 8.0, 0.8, 3), trial(1, "pbvs", 1001, true, 9.0, 1.0, 3),
                  trial(2, "open-loop", 1000, false, NAN, NAN, 0)},
                 "build/bin/vsgrasp-trials --trials 2 --compare-open-loop");
  write_campaign(d.path / "markerless", {trial(0, "pbvs", 1000, true, 10.0, 1.5, 4), trial(1, "pbvs", 1001, false, NAN, NAN, 30)},
                 "build/bin/vsgrasp-trials --trials 2 --hand-plate none");
  const std::string s = markerless_section(in);
  EXPECT_NE(s.find("| roundel plate, `--detector roundel` (Table 2's PBVS) | seeds 1000..1001 | 2 of 2 (100%) | 9.0 | 1.0, "),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("| no plate, `--detector mbt` | seeds 1000..1001 | 1 of 2 (50%) | 10.0 | 1.5, "), std::string::npos) << s;
  EXPECT_NE(s.find("the servo timed out in ARM_SERVO after # s (1)"), std::string::npos) << s;
  EXPECT_NE(s.find("`build/bin/vsgrasp-trials --trials 2 --hand-plate none`"), std::string::npos) << s;
  EXPECT_NE(s.find("Not measured yet: the markerless-fused campaign"), std::string::npos) << s;  // the row not run yet
  EXPECT_NE(page_of(in).find("| no plate, `--detector mbt` |"), std::string::npos);
}

TEST(ResultsPage, LatencyFig2AndFig45FromTheirFiles) {
  TempDir d;
  fs::create_directories(d.path / "latency");
  {
    trials::LoopLatency l;
    for (int i = 0; i < 10; ++i) {
      const int64_t u = 1'000'000 + i * 66'667, w = 5'000'000'000 + i * 66'667;
      l.on_image(u, w, w + 4000);
      l.on_pose("hand", u, w + 6000, 1500);
      l.on_pose("object", u, w + 12000, 7000);
      l.on_command(u, w + 13000);
    }
    // Written by the trials' writer, read by the generator.
    std::ofstream f(d.path / "latency" / "latency.json");
    trials::write_latency_json(f, l, "realtime");
  }
  fs::create_directories(d.path / "fig2");
  {
    report::Json j;
    j["views_per_condition"] = 20;
    for (const char* det : {"roundel", "qr"}) {
      report::Json x;
      x["working_range_detection_rate"] = std::string(det) == "roundel" ? 0.997 : 0.81;
      x["full_search_ms"] = {{"median", 1.5}, {"p99", 3.0}};
      x["tracking_ms"] = {{"median", 0.4}};
      x["conditions"]["clean"]["detection_rate"] = 1.0;
      x["by_distance"] = report::Json::array({{{"from_m", 0.15}, {"to_m", 0.25}, {"detection_rate", 1.0}}});
      j["detectors"][det] = x;
    }
    std::ofstream f(d.path / "fig2" / "hand_bench.json");
    report::write_json(f, j);
  }
  TrialRecord r = trial(0, "pbvs", 1000, true, 12, 0.8, 3);
  for (int i = 0; i < 20; ++i) {
    trials::CycleSample c;
    c.t = 5 + 0.1 * i;
    c.state = i < 2 ? 3 : 4;  // two ARM_PREPARE cycles, then ARM_SERVO
    c.error_translation = 0.05 * std::exp(-1.0 * (c.t - 5.2));
    c.error_rotation = 0.01;
    c.gain = 0.5;
    c.arm_velocity = {0.1, -0.2, 0.05, 0, 0};
    r.cycles.push_back(c);
  }
  write_campaign(d.path / "table2-lab", {r}, "x", 10);
  {
    std::ofstream f(d.path / "table2-lab" / "cycles" / "trial0.csv");
    trials::write_cycles_csv(f, r);
  }
  const ResultsInputs in = inputs(d.path);
  const std::string lat = latency_section(in);
  EXPECT_NE(lat.find("| camera: capture to image on the bus (render, conversion, publication) | 10 | 4.00 |"), std::string::npos)
      << lat;
  EXPECT_NE(lat.find("| object tracker: image to OBJECT_POSE | 10 | 8.00 |"), std::string::npos);
  EXPECT_NE(lat.find("| servo: the later pose to the command | 10 | 1.00 |"), std::string::npos);
  EXPECT_NE(lat.find("| **total: capture to command** | 10 | 13.00 |"), std::string::npos);
  EXPECT_NE(lat.find("**met** (13.00 ms)"), std::string::npos);
  const std::string f2 = fig2_section(in);
  EXPECT_NE(f2.find("| roundel | 99.7% | 100.0% |"), std::string::npos) << f2;
  EXPECT_NE(f2.find("| qr | 81.0% |"), std::string::npos);
  EXPECT_TRUE(fs::exists(d.path / "figures" / "fig2.json"));
  const std::string f45 = fig45_section(in);
  // ARM_SERVO only: 18 cycles from 50 mm, e^-t decay.
  EXPECT_NE(f45.find("| error at ARM_SERVO start | 50.0 mm"), std::string::npos) << f45;
  EXPECT_NE(f45.find("| decay rate (fit of log error, first 90%) | 1.00 1/s |"), std::string::npos) << f45;
  EXPECT_NE(f45.find("| largest arm joint velocity | 0.200 rad/s |"), std::string::npos);
  const FigureTrial t = read_cycles((d.path / "table2-lab" / "cycles" / "trial0.csv").string());
  ASSERT_EQ(t.t.size(), 18u);
  EXPECT_DOUBLE_EQ(t.t.front(), 0.0);
  EXPECT_TRUE(fs::exists(d.path / "figures" / "fig4.json"));
  EXPECT_TRUE(fs::exists(d.path / "figures" / "fig5.json"));
}

TEST(LoopLatency, StagesPerImageFromTheBusArrivals) {
  trials::LoopLatency l;
  // Image 1: captured at 100, on the bus at 104, hand at 106, object at 115, command at 117 (ms).
  l.on_image(1, 100'000, 104'000);
  l.on_pose("hand", 1, 106'000, 1000);
  l.on_pose("object", 1, 115'000, 9000);
  l.on_command(1, 117'000);
  l.on_command(1, 150'000);  // a second command of the same image does not count
  // Image 2: the servo acted on the object pose before the hand pose came.
  l.on_image(2, 200'000, 203'000);
  l.on_pose("object", 2, 210'000, 6000);
  l.on_command(2, 212'000);
  l.on_pose("hand", 2, 220'000, 1000);
  // A command of an image never heard, and an image never answered.
  l.on_command(99, 300'000);
  l.on_image(3, 400'000, 402'000);
  EXPECT_EQ(l.images(), 3);
  EXPECT_EQ(l.commanded(), 2);
  EXPECT_EQ(l.samples("camera"), (std::vector<double>{4.0, 3.0}));
  EXPECT_EQ(l.samples("hand_tracker"), (std::vector<double>{2.0, 17.0}));
  EXPECT_EQ(l.samples("object_tracker"), (std::vector<double>{11.0, 7.0}));
  EXPECT_EQ(l.samples("servo"), (std::vector<double>{2.0, 2.0}));
  EXPECT_EQ(l.samples("total"), (std::vector<double>{17.0, 12.0}));
  EXPECT_EQ(l.stage("total").n, 2);
  EXPECT_DOUBLE_EQ(l.stage("total").max_ms, 17.0);
  trials::LoopLatency m;
  m.merge(l);
  m.merge(l);
  EXPECT_EQ(m.stage("camera").n, 4);
  EXPECT_EQ(m.commanded(), 4);
}

TEST(LoopLatency, CaptureStampFromImageMetadata) {
  image_t img{};
  EXPECT_EQ(trials::capture_wall_utime(img), 0);
  image_metadata_t m;
  m.key = trials::kCaptureWallKey;
  const std::string v = "1734200000123456";
  m.value.assign(v.begin(), v.end());
  m.n = static_cast<int32_t>(v.size());
  img.metadata.push_back(m);
  img.nmetadata = 1;
  EXPECT_EQ(trials::capture_wall_utime(img), 1734200000123456);
  img.metadata[0].value.push_back('x');  // not a number: no stamp
  EXPECT_EQ(trials::capture_wall_utime(img), 0);
}

TEST(LoopLatency, CameraStageSplitsAtThePublishStamp) {
  trials::LoopLatency l;
  // Captured at 100, handed to LCM at 106, on the bus at 106.5 (ms).
  l.on_image(1, 100'000, 106'500, 106'000);
  l.on_command(1, 120'000);
  // No publish stamp (an older simulator): the camera stage only.
  l.on_image(2, 200'000, 204'000);
  l.on_command(2, 220'000);
  // A publish stamp before the capture is not believed.
  l.on_image(3, 300'000, 305'000, 299'000);
  l.on_command(3, 320'000);
  EXPECT_EQ(l.samples("camera"), (std::vector<double>{6.5, 4.0, 5.0}));
  EXPECT_EQ(l.samples("camera_render"), (std::vector<double>{6.0}));
  EXPECT_EQ(l.samples("camera_transport"), (std::vector<double>{0.5}));
  image_t img{};
  EXPECT_EQ(trials::publish_wall_utime(img), 0);
  image_metadata_t m;
  m.key = trials::kPublishWallKey;
  const std::string v = "1734200000123999";
  m.value.assign(v.begin(), v.end());
  m.n = static_cast<int32_t>(v.size());
  img.metadata.push_back(m);
  img.nmetadata = 1;
  EXPECT_EQ(trials::publish_wall_utime(img), 1734200000123999);
  EXPECT_EQ(trials::capture_wall_utime(img), 0);  // the other key
}

TEST(TrialsOptions, SweepOnlyRunsNoMainGroup) {
  auto p = trials::parse_trials_arguments(
      {"--trials", "2", "--seed", "5", "--mode", "pbvs", "--out", "/tmp/x", "--sweep-linf", "0.02,0.1", "--gain", "0.06,0.1,3",
       "--sweep-only"});
  ASSERT_EQ(p.exit_code, -1) << p.output;
  const auto plan = trials::make_plan(p.options);
  ASSERT_EQ(plan.size(), 4u);
  for (const auto& t : plan) EXPECT_TRUE(t.sweep);
  EXPECT_EQ(plan[0].seed, 5);
  EXPECT_EQ(plan[2].seed, 5);  // the same seeds in every row
  EXPECT_EQ(trials::parse_trials_arguments({"--trials", "2", "--seed", "5", "--mode", "pbvs", "--out", "/tmp/x", "--sweep-only"})
                .exit_code,
            2);
}

TEST(TrialsJob, GrayImagesWithoutARelayBgrBehindOne) {
  auto sim_argv = [](const trials::JobNetwork& net) {
    for (const auto& c : trials::job_process_commands(test::binary_path(""), "udpm://u", nullptr, net))
      if (c.name == "vsgrasp-sim") return c.argv;
    return std::vector<std::string>{};
  };
  trials::JobNetwork lockstep;
  const auto a = sim_argv(lockstep);
  ASSERT_FALSE(a.empty()) << "vsgrasp-sim not built";
  const auto f = std::find(a.begin(), a.end(), "--format");
  ASSERT_NE(f, a.end());
  EXPECT_EQ(*(f + 1), "gray");
  trials::JobNetwork bgr;
  bgr.image_format = "bgr";
  const auto b = sim_argv(bgr);
  EXPECT_EQ(*(std::find(b.begin(), b.end(), "--format") + 1), "bgr");
  trials::JobNetwork relay;
  relay.link.enabled = true;
  relay.robot_url = "udpm://r";
  const auto r = sim_argv(relay);
  EXPECT_EQ(std::find(r.begin(), r.end(), "--format"), r.end());  // the simulator's BGR default
  EXPECT_EQ(trials::parse_trials_arguments({"--trials", "1", "--seed", "1", "--mode", "pbvs", "--out", "/tmp/x",
                                            "--image-format", "jpeg"})
                .exit_code,
            2);
}

TEST(ResultsPage, DisturbancesCountPushesByStageAndPoolTheObjectErrors) {
  TempDir d;
  EXPECT_NE(disturbances_section(inputs(d.path)).find("Not measured yet: the disturbance campaigns"), std::string::npos);
  // Follow: a stage-1 push grasped, a stage-2 push grasped, a stage-2 push
  // missed; latched: the same pushes, only the stage-1 one grasped.
  auto pushed = [](int k, bool ok, bool stage2) {
    TrialRecord r = trial(k, "pbvs", 1000 + k, ok, ok ? 9.0 : NAN, 1.0, 3.0);
    r.disturbances.push_onset = 4.0;
    (stage2 ? r.disturbances.push_hand_distance : r.disturbances.push_time) = stage2 ? 0.1 : 2.0;
    r.disturbances.push_dx = 0.03;
    r.disturbances.push_dy = 0.0;
    return r;
  };
  std::vector<TrialRecord> follow = {pushed(0, true, false), pushed(1, true, true), pushed(2, false, true)};
  follow[2].lost_pose_commands_arm = 2;
  std::vector<TrialRecord> latched = {pushed(0, true, false), pushed(1, false, true), pushed(2, false, true)};
  write_campaign(d.path / "disturb-push-follow", follow, "vsgrasp-trials --disturb push (follow)");
  write_campaign(d.path / "disturb-push-latched", latched, "vsgrasp-trials --disturb push (latched)");
  // The object's errors of every TRACKING image of every follow trial: 1..9 mm and 20 mm.
  fs::create_directories(d.path / "disturb-push-follow" / "objects");
  for (int k = 0; k < 3; ++k) {
    std::ofstream f(d.path / "disturb-push-follow" / "objects" / ("trial" + std::to_string(k) + ".csv"));
    f << "t_s,error_mm\n";
    for (int i = 1; i <= 3; ++i) f << 5 + i << "," << 3 * k + i << "\n";
    if (k == 2) f << "9,20\n";
  }
  const std::string s = disturbances_section(inputs(d.path));
  EXPECT_NE(s.find("Command: `vsgrasp-trials --disturb push (follow)`"), std::string::npos) << s;
  EXPECT_NE(s.find("| PBVS, object follow | seeds 1000..1002 | 2 of 3 (67%) | 1 of 1 (100%) | 1 of 2 (50%) | 9.0 | 0 / 2 | 0 |"),
            std::string::npos)
      << s;
  EXPECT_NE(s.find("| PBVS, object latched | seeds 1000..1002 | 1 of 3 (33%) | 1 of 1 (100%) | 0 of 2 (0%) |"),
            std::string::npos)
      << s;
  // Pooled over 10 images: median 5 mm, 95th percentile 20 mm.
  EXPECT_NE(s.find("| `disturb-push-follow` | every TRACKING image in ARM_SERVO | 10 | 5.0 | 20.0 | 0 | not met |"),
            std::string::npos)
      << s;
  // Trial 1 is the first stage-2 push grasped: the plotted one.
  EXPECT_NE(s.find("Trial 1 of `"), std::string::npos) << s;
  EXPECT_NE(s.find("Not measured yet (`./vsgrasp results` runs them): `disturb-light-occluder-follow`"), std::string::npos)
      << s;
}
