// The object tracker on real data (ViSP's own cube sequence, Debian package
// visp-images-data) and on broken inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "support/test_support.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"

using namespace vsgrasp;
using namespace vsgrasp::test;
using namespace std::chrono_literals;

namespace {
const std::string kMbt = "/usr/share/visp-images-data/ViSP-images/mbt";

// The rows of the offline CSV, each field by its header's name.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& path) {
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    return f;
  };
  std::ifstream in(path);
  std::vector<std::map<std::string, std::string>> rows;
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = i < f.size() ? f[i] : "";
    rows.push_back(row);
  }
  return rows;
}
}  // namespace

TEST(ObjectTracker, TracksTheWholeVispCubeSequenceWithEdgesAndKlt) {
  const std::string csv = ::testing::TempDir() + "/cube.csv";
  Subprocess p({binary_path("vsgrasp-object-tracker"), "--images", kMbt + "/cube", "--model", kMbt + "/cube.cao", "--config",
                kMbt + "/cube.xml", "--init-pose", kMbt + "/cube.0.pos", "--features", "edge+klt", "--csv", csv});
  ASSERT_EQ(p.wait(120s), 0) << p.output();
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 218u);  // image0000 .. image0217
  double worst_pe = 0, worst_step = 0, worst_rot = 0;
  auto num = [&](std::size_t i, const char* column) { return std::stod(rows[i].at(column)); };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].at("status"), "TRACKING") << "frame " << i << ": " << rows[i].at("reason");
    // ViSP's projection error: the mean angle between the model's projected
    // edges and the image gradient under them. Tracked edges stay near 10
    // deg on this sequence; a tracker that slid off the cube goes past 30.
    const double pe = num(i, "projection_error_deg");
    worst_pe = std::max(worst_pe, pe);
    EXPECT_LT(pe, 20.0) << "frame " << i;
    EXPECT_GT(std::stoi(rows[i].at("edge_features")), 30) << "edge features, frame " << i;
    EXPECT_GT(std::stoi(rows[i].at("klt_features")), 30) << "KLT features, frame " << i;
    double q2 = 0;
    for (const char* q : {"qw", "qx", "qy", "qz"}) q2 += num(i, q) * num(i, q);
    EXPECT_NEAR(q2, 1.0, 1e-6) << "a unit quaternion, frame " << i;
    if (i > 0) {
      // The hand-held camera moves under 7 mm and 4 deg a frame here: a jump is a failure.
      double dt = 0, dot = 0;
      for (const char* t : {"tx", "ty", "tz"}) dt += std::pow(num(i, t) - num(i - 1, t), 2);
      for (const char* q : {"qw", "qx", "qy", "qz"}) dot += num(i, q) * num(i - 1, q);
      const double dr = 2 * std::acos(std::min(1.0, std::abs(dot)));  // the rotation between the two poses
      worst_step = std::max(worst_step, std::sqrt(dt));
      worst_rot = std::max(worst_rot, dr);
      EXPECT_LT(std::sqrt(dt), 0.015) << "frame " << i;
      EXPECT_LT(dr, 6 * M_PI / 180) << "frame " << i;
    }
  }
  std::printf("ViSP cube sequence: 218/218 tracked, worst projection error %.1f deg, largest step %.1f mm, %.1f deg\n",
              worst_pe, worst_step * 1000, worst_rot * 180 / M_PI);
}

TEST(ObjectTracker, BrokenModelConfigAndPoseFilesAreNamedWithTheLine) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/bad.cao") << "V1\n# points\n3\n0 0 0\n1 0 0\n0 1 0\n0\n0\n1\n3 0 1 7\n0\n0\n";
  try {
    object::check_cao(dir + "/bad.cao");
    FAIL();
  } catch (const object::ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/bad.cao:10: a point index 7 out of range"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/bad.xml") << "<?xml version=\"1.0\"?>\n<conf>\n  <ecm>\n    <mask><size>five</size></mask>\n  </ecm>\n</conf>\n";
  try {
    object::check_tracker_xml(dir + "/bad.xml");
    FAIL();
  } catch (const object::ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/bad.xml:4: key 'conf.ecm.mask.size': expected a number"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/bad.pos") << "0.1 0.2 x\n";
  EXPECT_THROW(object::load_pos(dir + "/bad.pos"), object::ModelFileError);
  EXPECT_EQ(object::check_cao(source_path("models/box.cao")).faces_from_points, 6);
  EXPECT_EQ(object::check_init_file(source_path("models/box.init")), 4);
  std::ofstream(dir + "/bad.init") << "4\n0 0 0\n1 0 0\n# a comment\n0 1 zero\n0 0 1\n";
  try {
    object::check_init_file(dir + "/bad.init");
    FAIL();
  } catch (const object::ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/bad.init:5: expected 3 numbers"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(object::check_tracker_xml(source_path("models/box.xml")));

  for (const auto& args : std::vector<std::vector<std::string>>{{"--model", dir + "/bad.cao"},
                                                                 {"--config", dir + "/bad.xml"},
                                                                 {"--init-pose", dir + "/bad.pos"},
                                                                 {"--init-click", dir + "/bad.init"},
                                                                 {"--model", dir + "/missing.cao"},
                                                                 {"--camera", dir + "/missing.yaml"}}) {
    std::vector<std::string> a = {binary_path("vsgrasp-object-tracker"), "--lcm-url", private_lcm_url()};
    a.insert(a.end(), args.begin(), args.end());
    Subprocess p(a);
    EXPECT_EQ(p.wait(20s), 2) << args[1] << ": " << p.output();
    EXPECT_NE(p.output().find(args[1]), std::string::npos) << p.output();
  }
}
