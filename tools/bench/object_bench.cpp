// vsgrasp-object-bench: the object tracker on simulator renders with ground
// truth (./vsgrasp bench object). Approach trajectories of the camera towards
// the box, 1.5 m down to 0.3 m, with a lighting change half way and the hand
// partly covering the box for a stretch; for edges, KLT and edges + KLT: the
// translation and rotation error of cMo (all, and within 0.6 m), time per
// frame (median, p99, one thread), frames LOST, and the time to
// (re)initialise from keypoints. JSON out.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/object_tracker/keypoint_file.hpp"
#include "vsgrasp/object_tracker/keypoint_initialiser.hpp"
#include "vsgrasp/object_tracker/object_tracker.hpp"
#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/sim_render/look_at.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using clk = std::chrono::steady_clock;
using vsgrasp::report::percentile;
using vsgrasp::report::rounded;

namespace {
struct Frame {
  cv::Mat gray;
  vpHomogeneousMatrix cMo;
  double distance;
  bool occluded;
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-object-bench: object tracker on simulator renders with ground truth (JSON)");
  std::string models = models_dir();
  int trajectories = 3, frames = 120;
  app.add_option("--models", models)->capture_default_str();
  std::string keypoints = object::box_keypoints_path();
  app.add_option("--keypoints", keypoints, "keypoint learning data (vsgrasp-learn-box)")->capture_default_str();
  app.add_option("--trajectories", trajectories)->capture_default_str();
  app.add_option("--frames", frames, "frames per trajectory")->capture_default_str();
  bool verbose = false;
  app.add_flag("--verbose", verbose, "print why frames were lost (stderr)");
  std::string dump;
  app.add_option("--dump", dump, "write the near frames where re-initialisation failed to this folder");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);

  const sim::SimulatorOptions o = sim::options_for_models(models, true);
  sim::Simulator sim(o, {});
  const camera_info_t info = sim::camera_info_of(o.camera_spec);
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> U(0, 1);

  // Render every trajectory once; the three trackers see the same frames.
  std::vector<std::vector<Frame>> sets;
  for (int t = 0; t < trajectories; ++t) {
    sim::Scenario s;
    s.robot_x = -1.5;
    s.box_yaw = 2 * M_PI * U(rng);
    const double az0 = M_PI + (U(rng) - 0.5), el = 0.45 + 0.2 * U(rng);
    cv::RNG img_rng(t + 1);
    std::vector<Frame> seq;
    for (int f = 0; f < frames; ++f) {
      const double a = static_cast<double>(f) / (frames - 1);
      if (f == 0 || f == frames / 2) {  // lighting change half way
        s.light_intensity = f == 0 ? 1.0 : 0.55;
        s.light_direction[0] = f == 0 ? -0.3 : 0.6;
        sim.reset(s, t);
      }
      const Eigen::Isometry3d wMo = sim.world().box_pose();
      const double d = 1.5 - 1.2 * a, az = az0 + 0.3 * std::sin(3 * a), e = el + 0.1 * std::sin(2 * a);
      const Eigen::Vector3d target = wMo.translation() + Eigen::Vector3d(0, 0, 0.02 * std::sin(5 * a));
      const Eigen::Vector3d eye = target + d * Eigen::Vector3d(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e));
      const Eigen::Isometry3d wMc = sim::look_at(eye, target);
      sim::ImageEffects fx;
      fx.noise_sigma = 1.5;
      cv::Mat g;
      cv::cvtColor(sim.renderer()->render(sim.world(), wMc, fx, img_rng), g, cv::COLOR_BGR2GRAY);
      Frame fr{g, to_vp(to_pose(Eigen::Isometry3d(wMc.inverse() * wMo))), d, false};
      if (a > 0.7 && a < 0.8) {  // the hand covers part of the box
        const vpHomogeneousMatrix& M = fr.cMo;
        const double u = info.K[0] * M[0][3] / M[2][3] + info.K[2], v = info.K[4] * M[1][3] / M[2][3] + info.K[5];
        const int w = static_cast<int>(0.03 * info.K[0] / M[2][3]);
        cv::rectangle(fr.gray, cv::Rect(static_cast<int>(u), static_cast<int>(v) - 2 * w, 2 * w, 4 * w), cv::Scalar(70), cv::FILLED);
        fr.occluded = true;
      }
      seq.push_back(fr);
    }
    sets.push_back(std::move(seq));
  }

  auto kp = std::make_shared<object::KeypointInitialiser>();
  kp->load(keypoints);
  report::Json out;
  out["benchmark"] = "vsgrasp-object-tracker";
  out["trajectories"] = trajectories;
  out["frames_per_trajectory"] = frames;
  out["distance_m"] = {0.3, 1.5};
  out["threads"] = 1;
  out["modes"] = report::Json::object();
  const std::vector<std::string> modes = {"edge", "klt", "edge+klt"};
  for (std::size_t mi = 0; mi < modes.size(); ++mi) {
    std::vector<double> t_ms, e_mm, e_deg, near_mm, near_deg, init_ms;
    int lost = 0, total = 0, lost_visible = 0;
    for (const auto& seq : sets) {
      object::ObjectTrackerParams p;
      p.model = models + "/box.cao";
      p.config = models + "/box.xml";
      p.features = modes[mi];
      object::ObjectTracker tr(p);
      tr.set_camera(info);
      tr.set_initialiser([kp](const vpImage<unsigned char>& I, const vpCameraParameters& cam) { return kp->detect(I, cam); });
      tr.init_from_pose(seq[0].gray, seq[0].cMo);
      for (std::size_t f = 0; f < seq.size(); ++f) {
        const auto t0 = clk::now();
        const tracked_pose_t m = tr.process(seq[f].gray, static_cast<int64_t>(f * 66666));
        const double ms = std::chrono::duration<double, std::milli>(clk::now() - t0).count();
        ++total;
        if (m.status != tracked_pose_t::STATUS_TRACKING) {
          ++lost;
          if (!seq[f].occluded) ++lost_visible;
          if (!dump.empty() && seq[f].distance < 0.6 && m.status == tracked_pose_t::STATUS_INITIALISING && !seq[f].occluded)
            cv::imwrite(dump + "/" + modes[mi] + "_" + std::to_string(f) + ".png", seq[f].gray);
          if (verbose) std::fprintf(stderr, "%s frame %zu d=%.2f: %s\n", modes[mi].c_str(), f, seq[f].distance, m.reason.c_str());
          if (!tr.initialised()) init_ms.push_back(ms);
          continue;
        }
        t_ms.push_back(ms);
        const vpHomogeneousMatrix est = to_vp(m.pose);
        const double et = 1000 * translation_distance(est, seq[f].cMo), er = 180 / M_PI * rotation_distance(est, seq[f].cMo);
        e_mm.push_back(et);
        e_deg.push_back(er);
        if (seq[f].distance <= 0.6) {
          near_mm.push_back(et);
          near_deg.push_back(er);
        }
      }
    }
    out["modes"][modes[mi]] = {
        {"frame_ms", {{"median", rounded(percentile(t_ms, 0.5), 2)}, {"p99", rounded(percentile(t_ms, 0.99), 2)}}},
        {"translation_error_mm", {{"median", rounded(percentile(e_mm, 0.5), 2)}, {"p95", rounded(percentile(e_mm, 0.95), 2)}}},
        {"rotation_error_deg", {{"median", rounded(percentile(e_deg, 0.5), 2)}, {"p95", rounded(percentile(e_deg, 0.95), 2)}}},
        {"within_0.6m",
         {{"translation_error_mm_median", rounded(percentile(near_mm, 0.5), 2)},
          {"rotation_error_deg_median", rounded(percentile(near_deg, 0.5), 2)},
          {"frames", near_mm.size()}}},
        {"frames_lost", lost},
        {"frames_lost_while_visible", lost_visible},
        {"frames", total},
        {"reinit_attempt_ms_median", rounded(percentile(init_ms, 0.5), 1)}};
    std::fprintf(stderr, "[object-bench] %s done\n", modes[mi].c_str());
  }
  out["targets"] = {{"edge+klt_frame_ms_below", 10},
                    {"within_0.6m_mm_at_most", 3},
                    {"within_0.6m_deg_at_most", 1},
                    {"recovery_s_at_most", 1}};
  report::write_json(std::cout, out);
  return 0;
}
