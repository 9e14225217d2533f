// vsgrasp-camera on a private LCM URL: a video file's frames in order at the
// requested rate, a clean end; an image folder; calibration files; bad inputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "support/test_support.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/camera/frame_source.hpp"
#include "vsgrasp/camera_status_t.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/vision/calibration_file.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/image_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::test;
using namespace std::chrono_literals;

namespace {
// Frame i is a flat grey of 10 * i + 20 with a white square: JPEG in AVI keeps flat greys.
cv::Mat numbered_frame(int i) {
  cv::Mat m(480, 640, CV_8UC3, cv::Scalar::all(10 * i + 20));
  cv::rectangle(m, cv::Rect(10 + 5 * i, 10, 40, 40), cv::Scalar(255, 255, 255), cv::FILLED);
  return m;
}
int frame_number(const image_t& img) {
  const cv::Mat g = to_gray_mat(img);
  return static_cast<int>(std::lround((cv::mean(g(cv::Rect(300, 300, 100, 100)))[0] - 20) / 10));
}
struct Received {
  std::vector<int> numbers;
  std::vector<int64_t> utimes;
  int infos = 0;
  std::vector<int8_t> states;
};
Received run_camera(const std::vector<std::string>& args) {
  const std::string url = private_lcm_url();
  LcmNode node(url);
  Received r;
  node.subscribe<image_t>("CAMERA_BOTTOM", [&](const image_t& img, const MessageInfo&) {
    r.numbers.push_back(frame_number(img));
    r.utimes.push_back(img.utime);
  });
  node.subscribe<camera_info_t>("CAMERA_BOTTOM_INFO", [&](const camera_info_t&, const MessageInfo&) { ++r.infos; });
  node.subscribe<camera_status_t>("CAMERA_BOTTOM_STATUS", [&](const camera_status_t& s, const MessageInfo&) { r.states.push_back(s.state); });
  std::vector<std::string> a = {binary_path("vsgrasp-camera"), "--lcm-url", url};
  a.insert(a.end(), args.begin(), args.end());
  Subprocess cam(a);
  const int64_t end = wall_utime() + 30000000;
  while (cam.running() && wall_utime() < end) node.handle(0.01);
  EXPECT_EQ(cam.wait(5s), 0) << cam.output();
  while (node.handle(0.05) > 0) {
  }
  return r;
}
}  // namespace

TEST(CameraProcess, VideoFileFramesInOrderAtTheRequestedRateThenEnds) {
  const std::string file = ::testing::TempDir() + "/numbered.avi";
  {
    cv::VideoWriter w(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30, cv::Size(640, 480));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 20; ++i) w.write(numbered_frame(i));
  }
  const Received r = run_camera({"--video", file, "--fps", "20", "--camera", source_path("models/camera_bottom.yaml")});
  ASSERT_EQ(r.numbers.size(), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(r.numbers[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(r.infos, 20);
  const double span = (r.utimes.back() - r.utimes.front()) * 1e-6;
  EXPECT_NEAR(19 / span, 20.0, 1.5);  // requested 20 fps
  ASSERT_FALSE(r.states.empty());
  EXPECT_EQ(r.states.back(), camera_status_t::STATE_ENDED);
}

TEST(CameraProcess, ImageFolderInNameOrder) {
  const std::string dir = ::testing::TempDir() + "/camseq";
  std::filesystem::create_directories(dir);
  for (int i = 0; i < 5; ++i) cv::imwrite(dir + "/frame" + std::to_string(100 + i) + ".png", numbered_frame(i));
  std::ofstream(dir + "/notes.txt") << "not an image";
  const Received r = run_camera({"--images", dir, "--camera", source_path("models/camera_bottom.yaml")});
  EXPECT_EQ(r.numbers, (std::vector<int>{0, 1, 2, 3, 4}));
  const Received g = run_camera({"--images", dir + "/frame10?.png", "--format", "gray"});
  EXPECT_EQ(g.numbers, (std::vector<int>{0, 1, 2, 3, 4}));
  Subprocess none({binary_path("vsgrasp-camera"), "--lcm-url", private_lcm_url(), "--images", dir + "/nothing*.png"});
  EXPECT_EQ(none.wait(10s), 2) << none.output();  // a glob that matches nothing is an error
  EXPECT_NE(none.output().find("no images match"), std::string::npos) << none.output();
}

TEST(CameraProcess, BadSourcesAndCalibrationsExitWithCode2) {
  // Each with the message that names what is wrong.
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--video", "/nonexistent/v.avi"}, "cannot open video file '/nonexistent/v.avi'"},
      {{"--images", "/nonexistent/dir"}, "no such folder: /nonexistent"},
      {{"--video", "x.avi", "--camera", "/nonexistent/calib.yaml"}, "/nonexistent/calib.yaml: cannot open calibration file"},
      {{"--video", "x.avi", "--format", "yuv"}, "unknown pixel format 'yuv'"}};
  for (const auto& [args, message] : cases) {
    std::vector<std::string> a = {binary_path("vsgrasp-camera"), "--lcm-url", private_lcm_url()};
    a.insert(a.end(), args.begin(), args.end());
    Subprocess cam(a);
    EXPECT_EQ(cam.wait(10s), 2) << args[1] << ": " << cam.output();
    EXPECT_NE(cam.output().find(message), std::string::npos) << args[1] << ": " << cam.output();
  }
}

TEST(CalibrationFile, OpenCvYamlAndVispXml) {
  const camera_info_t a = load_calibration(source_path("models/camera_bottom.yaml"));
  EXPECT_EQ(a.width, 640);
  EXPECT_DOUBLE_EQ(a.K[0], 617.42);
  EXPECT_DOUBLE_EQ(a.K[5], 248.27);
  EXPECT_EQ(a.distortion_model, "plumb_bob");
  EXPECT_DOUBLE_EQ(a.distortion[1], -0.274);
  // ViSP's own camera file from its dataset (perspective without distortion).
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/cam.xml") << "<?xml version=\"1.0\"?>\n<root>\n <camera>\n  <name>Camera</name>\n"
                                     "  <image_width>640</image_width>\n  <image_height>480</image_height>\n"
                                     "  <model>\n   <type>perspectiveProjWithoutDistortion</type>\n"
                                     "   <px>600</px>\n   <py>601</py>\n   <u0>320</u0>\n   <v0>240</v0>\n  </model>\n"
                                     "  <model>\n   <type>perspectiveProjWithDistortion</type>\n"
                                     "   <px>610</px>\n   <py>611</py>\n   <u0>321</u0>\n   <v0>241</v0>\n"
                                     "   <kud>0.05</kud>\n   <kdu>-0.05</kdu>\n  </model>\n </camera>\n</root>\n";
  const camera_info_t b = load_calibration(dir + "/cam.xml");
  EXPECT_DOUBLE_EQ(b.K[0], 610);  // the model with distortion is preferred
  EXPECT_DOUBLE_EQ(b.distortion[0], 0.05);
  std::ofstream(dir + "/bad.yaml") << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n";
  try {
    load_calibration(dir + "/bad.yaml");
    FAIL();
  } catch (const CameraModelError& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix"), std::string::npos) << e.what();
  }
}

TEST(FrameSource, ClassifiesSources) {
  using K = camera::SourceSpec::Kind;
  EXPECT_EQ(camera::classify_source("/dev/video0"), K::Device);
  EXPECT_EQ(camera::classify_source("2"), K::Device);
  EXPECT_EQ(camera::classify_source("v4l2src ! videoconvert ! appsink"), K::Pipeline);
  EXPECT_EQ(camera::classify_source("rtsp://pepper.local/cam"), K::Stream);
  EXPECT_EQ(camera::classify_source("seq/*.png"), K::Images);
  EXPECT_EQ(camera::classify_source("run.avi"), K::Video);
}
