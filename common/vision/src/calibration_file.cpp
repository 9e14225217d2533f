#include "vsgrasp/vision/calibration_file.hpp"

#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

#include "vsgrasp/files/config.hpp"
#include "vsgrasp/vision/camera_model.hpp"

namespace vsgrasp {

namespace {

bool is_visp_xml(const std::string& text) {
  return text.find("<camera>") != std::string::npos && text.find("<px>") != std::string::npos;
}

camera_info_t from_visp_xml(const std::string& text, const std::string& path, const std::string& frame) {
  std::shared_ptr<const ConfigNode> root;
  try {
    root = parse_xml(text, path);
  } catch (const ConfigError& e) {
    throw CameraModelError(e.what());
  }
  try {
    const ConfigNode& top = root->child(root->keys().at(0));
    const ConfigNode& cams = top.child("camera");
    const ConfigNode& cam = cams.is_sequence() ? cams.at(0) : cams;
    const int w = cam.get_int("image_width"), h = cam.get_int("image_height");
    const ConfigNode& models = cam.child("model");
    const ConfigNode* chosen = nullptr;
    for (std::size_t i = 0; i < (models.is_sequence() ? models.size() : 1); ++i) {
      const ConfigNode& m = models.is_sequence() ? models.at(i) : models;
      const std::string type = m.get_string("type");
      if (type == "perspectiveProjWithDistortion") chosen = &m;  // preferred
      else if (type == "perspectiveProjWithoutDistortion" && !chosen) chosen = &m;
    }
    if (!chosen) models.fail("no perspectiveProjWithDistortion or perspectiveProjWithoutDistortion model");
    std::vector<double> d;
    if (chosen->has("kud")) d = {chosen->get_double("kud"), 0, 0, 0, 0};
    return make_camera_info(w, h, chosen->get_double("px"), chosen->get_double("py"), chosen->get_double("u0"),
                            chosen->get_double("v0"), d, frame);
  } catch (const ConfigError& e) {
    throw CameraModelError(e.what());
  } catch (const std::out_of_range&) {
    throw CameraModelError(path + ": empty ViSP camera file");
  }
}

camera_info_t from_opencv(const std::string& path, const std::string& frame) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) throw CameraModelError(path + ": cannot open calibration file");
  } catch (const cv::Exception& e) {
    throw CameraModelError(path + ": not an OpenCV calibration file (" + e.msg + ")");
  }
  auto need = [&](const char* key) {
    cv::FileNode n = fs[key];
    if (n.empty()) throw CameraModelError(path + ": key '" + std::string(key) + "' is missing");
    return n;
  };
  // OpenCV allocates a matrix from its declared rows and cols before it reads
  // the data: check them first (a hostile file declared 10^10 elements).
  auto check_shape = [&](const char* key, int max_rows, int max_cols) {
    const cv::FileNode n = fs[key];
    if (n.empty() || !n.isMap()) return;
    const cv::FileNode r = n["rows"], c = n["cols"];
    const int rows = r.isInt() ? static_cast<int>(r) : -1, cols = c.isInt() ? static_cast<int>(c) : -1;
    if (rows < 1 || cols < 1 || rows > max_rows || cols > max_cols)
      throw CameraModelError(path + ": key '" + key + "' declares " + std::to_string(rows) + "x" + std::to_string(cols) +
                             ", at most " + std::to_string(max_rows) + "x" + std::to_string(max_cols));
  };
  cv::Mat K, D;
  int w = 0, h = 0;
  try {
    check_shape("camera_matrix", 3, 3);
    check_shape("distortion_coefficients", 14, 14);  // OpenCV's longest model has 14 coefficients
    need("camera_matrix") >> K;
    if (!fs["distortion_coefficients"].empty()) fs["distortion_coefficients"] >> D;
    need("image_width") >> w;
    need("image_height") >> h;
  } catch (const cv::Exception& e) {
    throw CameraModelError(path + ": malformed calibration (" + e.msg + ")");
  }
  if (K.rows != 3 || K.cols != 3) throw CameraModelError(path + ": key 'camera_matrix' must be 3x3");
  try {
    return camera_info_from_cv(K, D, w, h, frame);
  } catch (const CameraModelError& e) {
    throw CameraModelError(path + ": " + e.what());
  }
}

}  // namespace

camera_info_t load_calibration(const std::string& path, const std::string& frame) {
  std::ifstream in(path);
  if (!in) throw CameraModelError(path + ": cannot open calibration file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (is_visp_xml(text)) return from_visp_xml(text, path, frame);
  return from_opencv(path, frame);
}

}  // namespace vsgrasp
