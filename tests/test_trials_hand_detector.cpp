// vsgrasp-trials --hand-detector: which detector the hand tracker of every
// job runs (roundel, mbt, fused), the default kept (roundel with a plate, mbt
// with --hand-plate none), and the campaign's summaries naming it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vsgrasp/trials/job.hpp"
#include "vsgrasp/trials/json_summary.hpp"
#include "vsgrasp/trials/markdown_tables.hpp"
#include "vsgrasp/trials/options.hpp"

using namespace vsgrasp;
using namespace vsgrasp::trials;

namespace {
ParseResult parse(const std::vector<std::string>& extra) {
  std::vector<std::string> a = {"--trials", "2", "--seed", "5", "--mode", "pbvs", "--out", "d"};
  a.insert(a.end(), extra.begin(), extra.end());
  return parse_trials_arguments(a);
}
namespace fs = std::filesystem;
// A folder with an executable file under each job process's name, for as
// long as it lives: the commands are built without the real programs.
struct FakeBinDir {
  fs::path dir = fs::temp_directory_path() / ("vsgrasp-hand-detector-" + std::to_string(::getpid()));
  FakeBinDir() {
    fs::create_directories(dir);
    for (const char* n : {"vsgrasp-sim", "vsgrasp-hand-tracker", "vsgrasp-object-tracker", "vsgrasp-servo"}) {
      std::ofstream(dir / n) << "#!/bin/sh\n";
      fs::permissions(dir / n, fs::perms::owner_all);
    }
  }
  ~FakeBinDir() { fs::remove_all(dir); }
};
// The hand tracker's argv after the program name, for that network.
std::vector<std::string> hand_tracker_argv(const JobNetwork& net) {
  const FakeBinDir bins;
  std::vector<std::string> missing;
  for (const auto& c : job_process_commands(bins.dir.string(), "udpm://u", &missing, net))
    if (c.name == "vsgrasp-hand-tracker") return std::vector<std::string>(c.argv.begin() + 1, c.argv.end());
  ADD_FAILURE() << "no vsgrasp-hand-tracker command (missing: " << missing.size() << ")";
  return {};
}
// The value after `flag`, "" when the flag is absent.
std::string value_of(const std::vector<std::string>& argv, const std::string& flag) {
  const auto at = std::find(argv.begin(), argv.end(), flag);
  if (at == argv.end() || at + 1 == argv.end()) return "";
  return *(at + 1);
}
JobNetwork network(const std::string& plate, const std::string& detector) {
  JobNetwork n;
  n.hand_plate = plate;
  n.hand_detector = detector;
  return n;
}
}  // namespace

TEST(TrialsHandDetector, TheDefaultIsTodays) {
  EXPECT_EQ(hand_detector_for("", ""), "roundel");
  EXPECT_EQ(hand_detector_for("roundel", ""), "roundel");
  EXPECT_EQ(hand_detector_for("none", ""), "mbt");
  // The plate on: the tracker's own default, no --detector at all.
  const auto plain = hand_tracker_argv(network("", ""));
  EXPECT_EQ(std::find(plain.begin(), plain.end(), "--detector"), plain.end());
  EXPECT_EQ(value_of(plain, "--lcm-url"), "udpm://u");
  EXPECT_EQ(value_of(hand_tracker_argv(network("none", "")), "--detector"), "mbt");
}

TEST(TrialsHandDetector, TheOptionReachesTheHandTrackersArgv) {
  EXPECT_EQ(value_of(hand_tracker_argv(network("roundel", "fused")), "--detector"), "fused");
  EXPECT_EQ(value_of(hand_tracker_argv(network("", "fused")), "--detector"), "fused");
  EXPECT_EQ(value_of(hand_tracker_argv(network("none", "mbt")), "--detector"), "mbt");
  const auto roundel = hand_tracker_argv(network("roundel", "roundel"));
  EXPECT_EQ(std::find(roundel.begin(), roundel.end(), "--detector"), roundel.end());
  // Only the hand tracker gets it.
  std::vector<std::string> missing;
  const FakeBinDir bins;
  const auto all = job_process_commands(bins.dir.string(), "udpm://u", &missing, network("", "fused"));
  EXPECT_EQ(all.size(), 4u);
  EXPECT_TRUE(missing.empty());
  for (const auto& c : all) {
    if (c.name == "vsgrasp-hand-tracker") continue;
    EXPECT_EQ(std::find(c.argv.begin(), c.argv.end(), "--detector"), c.argv.end()) << c.name;
  }
  // The hand tracker keeps its usual arguments.
  const auto fused = hand_tracker_argv(network("", "fused"));
  EXPECT_NE(std::find(fused.begin(), fused.end(), "--sim-time"), fused.end());
}

TEST(TrialsHandDetector, TheOptionIsParsedAndChecked) {
  const ParseResult fused = parse({"--hand-detector", "fused"});
  ASSERT_EQ(fused.exit_code, -1) << fused.output;
  EXPECT_EQ(fused.options.hand_detector, "fused");
  const ParseResult none = parse({"--hand-plate", "none"});
  ASSERT_EQ(none.exit_code, -1) << none.output;
  EXPECT_EQ(none.options.hand_detector, "");
  const ParseResult mbt = parse({"--hand-plate", "none", "--hand-detector", "mbt"});
  ASSERT_EQ(mbt.exit_code, -1) << mbt.output;
  EXPECT_EQ(mbt.options.hand_detector, "mbt");
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"--hand-detector", "qr"},
           {"--hand-plate", "none", "--hand-detector", "fused"},
           {"--hand-plate", "none", "--hand-detector", "roundel"},
           {"--hand-plate", "qr", "--hand-detector", "fused"},
           {"--hand-detector", "mbt"},
           {"--hand-plate", "roundel", "--hand-detector", "mbt"}}) {
    const ParseResult r = parse(bad);
    EXPECT_EQ(r.exit_code, 2) << bad.back();
    EXPECT_NE(r.output.find("--hand-detector"), std::string::npos) << r.output;
  }
}

TEST(TrialsHandDetector, TheSummariesNameTheDetector) {
  const ParseResult p = parse({"--hand-detector", "fused"});
  ASSERT_EQ(p.exit_code, -1) << p.output;
  CampaignInfo info;
  std::ostringstream md, js;
  write_summary_markdown(md, p.options, {}, info, {});
  EXPECT_NE(md.str().find("hand tracker --detector fused"), std::string::npos) << md.str();
  write_summary_json(js, p.options, {}, info);
  EXPECT_NE(js.str().find("\"hand_detector\": \"fused\""), std::string::npos) << js.str();
  const ParseResult none = parse({"--hand-plate", "none"});
  ASSERT_EQ(none.exit_code, -1) << none.output;
  std::ostringstream md2;
  write_summary_markdown(md2, none.options, {}, info, {});
  EXPECT_NE(md2.str().find("plate none, hand tracker --detector mbt"), std::string::npos) << md2.str();
}
