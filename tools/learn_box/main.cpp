// vsgrasp-learn-box: learns the box's keypoints for the object tracker's
// automatic initialisation. Renders reference views of the textured box with
// the simulator's renderer (pinhole, known pose) around it at the distances
// and elevations Pepper sees it from, finds SIFT keypoints on the visible
// faces of models/box.cao, and writes them with their 3D points (binary,
// without the training images). The build runs it (target
// vsgrasp_box_keypoints) into the path object::box_keypoints_path() gives.
// --check FILE: no learning; FILE on random views instead (check.hpp), JSON out.
#include <CLI/CLI.hpp>
#include <malloc.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <visp3/core/vpImageConvert.h>
#include <visp3/mbt/vpMbGenericTracker.h>

#include "check.hpp"
#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/object_tracker/keypoint_file.hpp"
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/sim_render/look_at.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;

int main(int argc, char** argv) {
  // SIFT allocates and frees its scale space at every view. glibc would give
  // those large blocks back to the kernel each time and fault them in again
  // at the next view; kept, the 128 views take 11 s of CPU instead of 39 s.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  CLI::App app("vsgrasp-learn-box: learn the box keypoints for automatic initialisation");
  std::string models = models_dir(), out = object::box_keypoints_path();
  int azimuths = 16;
  std::vector<double> distances = {0.4, 0.7, 1.0, 1.4}, elevations = {25, 50};
  app.add_option("--models", models)->capture_default_str();
  app.add_option("--out", out, "learning data (ViSP binary)")->capture_default_str();
  app.add_option("--azimuths", azimuths)->capture_default_str();
  app.add_option("--distances", distances)->delimiter(',');
  app.add_option("--elevations", elevations, "deg")->delimiter(',');
  std::string check;
  int check_views = 200;
  unsigned check_seed = 1;
  app.add_option("--check", check, "no learning: this learning data on random views (JSON out)");
  app.add_option("--check-views", check_views)->capture_default_str();
  app.add_option("--check-seed", check_seed)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    const sim::SimulatorOptions o = sim::options_for_models(models, false);
    sim::Simulator sim(o, {});
    sim::Scenario s;
    s.robot_x = -1.5;  // out of the way
    sim.reset(s, 0);
    const camera_info_t info = sim::camera_info_of(o.camera_spec);
    const vpCameraParameters cam = to_vp_camera(info);
    if (!check.empty()) {
      object::KeypointInitialiser kp;
      kp.load(check);
      nlohmann::json j = learn_box::to_json(learn_box::check_keypoints(sim, cam, kp, check_views, check_seed));
      j["keypoints"] = check;
      j["reference_keypoints"] = kp.reference_size();
      j["seed"] = check_seed;
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    object::check_cao(models + "/box.cao");
    vpMbGenericTracker tracker(1, vpMbGenericTracker::EDGE_TRACKER);
    tracker.loadConfigFile(models + "/box.xml", false);
    tracker.loadModel(models + "/box.cao", false);
    tracker.setCameraParameters(cam);
    object::KeypointInitialiser kp;
    const Eigen::Isometry3d wMo = sim.world().box_pose();
    std::size_t views = 0, total = 0;
    for (double d : distances)
      for (double el : elevations)
        for (int a = 0; a < azimuths; ++a) {
          const double az = 2 * M_PI * a / azimuths, e = el * M_PI / 180;
          const Eigen::Vector3d target = wMo.translation();
          const Eigen::Vector3d eye = target + d * Eigen::Vector3d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e));
          const Eigen::Isometry3d wMc = sim::look_at(eye, target);
          const cv::Mat bgr = sim.renderer()->render_pinhole(sim.world(), wMc);
          cv::Mat gray;
          cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
          vpImage<unsigned char> I;
          vpImageConvert::convert(gray, I);
          const vpHomogeneousMatrix cMo = to_vp(to_pose(Eigen::Isometry3d(wMc.inverse() * wMo)));
          tracker.initFromPose(I, cMo);
          auto faces = tracker.getPolygonFaces(false);
          const std::size_t n = kp.learn(I, cam, cMo, faces.first, faces.second);
          total += n;
          ++views;
        }
    // Written beside and renamed: an interrupted run leaves no truncated file.
    const std::filesystem::path path(out), tmp(out + ".tmp");
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    kp.save(tmp.string());
    std::filesystem::rename(tmp, path);
    std::printf("learned %zu keypoints on the box from %zu views; wrote %s\n", kp.reference_size(), views, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsgrasp-learn-box: %s\n", e.what());
    return 2;
  }
}
