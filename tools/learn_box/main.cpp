// vsgrasp-learn-box: learns the box's keypoints for the object tracker's
// automatic initialisation. Renders reference views of the textured box with
// the simulator's renderer (pinhole, known pose) around it at the distances
// and elevations Pepper sees it from, finds SIFT keypoints on the visible
// faces of models/box.cao, and writes them with their 3D points.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <visp3/mbt/vpMbGenericTracker.h>

#include "vsgrasp/common/camera_model.hpp"
#include "vsgrasp/common/pose_convert.hpp"
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/object_tracker/model_files.hpp"
#include "vsgrasp/sim/look_at.hpp"
#include "vsgrasp/sim/simulator.hpp"

using namespace vsgrasp;

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-learn-box: learn the box keypoints for automatic initialisation");
  std::string models = VSGRASP_MODELS_DIR, out;
  int azimuths = 16;
  std::vector<double> distances = {0.4, 0.7, 1.0, 1.4}, elevations = {25, 50};
  app.add_option("--models", models)->capture_default_str();
  app.add_option("--out", out, "learning data (default MODELS/box_keypoints.bin)");
  app.add_option("--azimuths", azimuths)->capture_default_str();
  app.add_option("--distances", distances)->delimiter(',');
  app.add_option("--elevations", elevations, "deg")->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  if (out.empty()) out = models + "/box_keypoints.bin";

  try {
    const sim::SimulatorOptions o = sim::options_for_models(models, false);
    sim::Simulator sim(o, {});
    sim::Scenario s;
    s.robot_x = -1.5;  // out of the way
    sim.reset(s, 0);
    const camera_info_t info = sim::camera_info_of(o.camera_spec);
    const vpCameraParameters cam = to_vp_camera(info);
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
          vpImage<unsigned char> I(static_cast<unsigned>(gray.rows), static_cast<unsigned>(gray.cols));
          for (int r = 0; r < gray.rows; ++r) std::memcpy(I[static_cast<unsigned>(r)], gray.ptr(r), static_cast<std::size_t>(gray.cols));
          const vpHomogeneousMatrix cMo = to_vp(to_pose(Eigen::Isometry3d(wMc.inverse() * wMo)));
          tracker.initFromPose(I, cMo);
          auto faces = tracker.getPolygonFaces(false);
          const std::size_t n = kp.learn(I, cam, cMo, faces.first, faces.second);
          total += n;
          ++views;
        }
    kp.save(out);
    std::printf("learned %zu keypoints on the box from %zu views; wrote %s\n", kp.reference_size(), views, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vsgrasp-learn-box: %s\n", e.what());
    return 2;
  }
}
