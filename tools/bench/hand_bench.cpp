// vsgrasp-hand-bench: the hand tracker's detectors on simulator renders with
// ground truth (./vsgrasp bench hand). A fixed set of views of the plate on
// the simulated hand: 0.15 to 0.8 m, tilted up to 60 deg, any roll, anywhere
// in the image; clean, noisy, blurred, dim, and partly occluded. For each
// detector: detection rate, hand position and orientation error, time per
// frame in full search and in tracking (median, p99), one thread. JSON out.
// mbt (the hand without its plate, ViSP's model-based tracker on
// models/hand.cao): started from the true pose put off by a prediction error
// (10 mm and 2 deg, as the calibration error puts the joints' prediction; and
// 30 mm and 4 deg), the same views, 0.25 to 0.5 m.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/hand_tracker/hand_tracker.hpp"
#include "vsgrasp/hand_tracker/mbt_hand_detector.hpp"
#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/sim_render/look_at.hpp"
#include "vsgrasp/vision/camera_model.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using clk = std::chrono::steady_clock;

namespace {
// This thread's CPU time (ms): the markerless tracker's cost, whatever else the machine runs.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
}  // namespace
using vsgrasp::sim::look_at;
using vsgrasp::report::percentile;
using vsgrasp::report::rounded;

namespace {

struct View {
  Eigen::Isometry3d wMc;
  double distance, tilt;
  std::string condition;
};

// A camera looking at the plate centre from distance d, at `tilt` from the
// plate normal, rolled, with the plate off the image centre by (du, dv) rad.
Eigen::Isometry3d camera_for(const Eigen::Isometry3d& wMm, double d, double tilt, double azimuth, double roll, double du,
                             double dv) {
  const Eigen::Vector3d n = wMm.linear().col(2);
  const Eigen::Vector3d x = wMm.linear().col(0), y = wMm.linear().col(1);
  const Eigen::Vector3d dir = (std::cos(tilt) * n + std::sin(tilt) * (std::cos(azimuth) * x + std::sin(azimuth) * y)).normalized();
  const Eigen::Vector3d eye = wMm.translation() + d * dir;
  Eigen::Matrix3d R = look_at(eye, wMm.translation()).linear();
  R = R * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      Eigen::AngleAxisd(du, Eigen::Vector3d::UnitY()).toRotationMatrix() * Eigen::AngleAxisd(-dv, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d T = look_at(eye, wMm.translation());
  T.linear() = R;
  return T;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-hand-bench: hand tracker detectors on simulator renders with ground truth (JSON)");
  std::string models = models_dir();
  int views = 240, repeats = 20;
  unsigned seed = 2024;
  app.add_option("--models", models)->capture_default_str();
  app.add_option("--views", views, "views per condition")->capture_default_str();
  app.add_option("--repeats", repeats, "timed repetitions per frame")->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  bool verbose = false;
  std::string only;
  app.add_flag("--verbose", verbose, "list the views a detector missed (stderr)");
  app.add_option("--only", only, "run these detectors only (comma-separated: roundel,qr,dot2,mbt)");
  std::string hand_model = models + "/hand.cao", hand_config = models + "/hand.xml", mbt_features = "edge";
  app.add_option("--hand-model", hand_model, "mbt: the hand's .cao")->capture_default_str();
  app.add_option("--hand-config", hand_config, "mbt: tracker settings")->capture_default_str();
  app.add_option("--mbt-features", mbt_features, "mbt: edge or edge+klt")->capture_default_str();
  hand::MbtHandParams mp;
  app.add_flag("--mbt-scanline", mp.scanline_visibility, "mbt: ViSP's scan-line visibility test");
  app.add_option("--mbt-init-range", mp.init_range_px, "mbt: edge search range from a prediction (px)")->capture_default_str();
  app.add_option("--mbt-init-iterations", mp.init_iterations, "mbt: track() passes from a prediction")->capture_default_str();
  app.add_option("--mbt-converged", mp.init_converged_m, "mbt: passes stop when the pose moves less (m)")->capture_default_str();
  bool no_coarse = false;
  app.add_flag("--mbt-no-coarse", no_coarse, "mbt: ViSP from the prediction alone, no edge-agreement search first");
  app.add_option("--mbt-keep", mp.search.keep, "mbt: hypotheses of the coarse search tracked finely")->capture_default_str();
  app.add_option("--mbt-min-agreement", mp.min_edge_agreement, "mbt: edge agreement below which the pose is LOST")->capture_default_str();
  app.add_option("--mbt-plain-fraction", mp.min_back_plain_fraction,
                 "mbt: a back that varies is plain if this fraction lies near its median (1: off)")->capture_default_str();
  bool no_refine = false;
  app.add_flag("--mbt-no-refine", no_refine, "mbt: ViSP's pose as it is, no sub-pixel refinement after it");
  std::string dump, json_file, per_view_csv;
  app.add_option("--per-view", per_view_csv,
                 "mbt: one CSV line per view and case (distance, tilt, condition, status, errors in the camera frame, "
                 "health figures) to this file");
  app.add_option("--dump", dump, "write the images a detector missed in the working range to this folder");
  app.add_option("--json", json_file,
                 "write the JSON to this file instead of standard output (ViSP prints its degenerate cases, \"the "
                 "image of the straight line is a point\", on standard output too)");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);

  const sim::SimulatorOptions o = sim::options_for_models(models, true);
  sim::Simulator sim(o, {});
  const HandPlateLayout layout = load_hand_plate_layout(o.plate_layout);
  const camera_info_t info = sim::camera_info_of(o.camera_spec);
  // The arm held out in front, hand level.
  sim::Scenario s;
  s.start_joints = {{"RShoulderPitch", 0.35}, {"RShoulderRoll", -0.5}, {"RElbowYaw", 0.35}, {"RElbowRoll", 0.7}, {"RWristYaw", -0.25}};
  s.image_noise_sigma = 0;
  sim.reset(s, 1);
  const Eigen::Isometry3d wMm = sim.world().link_pose("RHandPlate");
  const Eigen::Isometry3d wMh = sim.world().link_pose("r_gripper");

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  const std::vector<std::string> conditions = {"clean", "noise", "blur", "low_light", "occlusion"};
  std::vector<View> set;
  for (const auto& c : conditions)
    for (int i = 0; i < views; ++i) {
      const double d = 0.15 + 0.65 * U(rng), tilt = (M_PI / 3) * std::sqrt(U(rng));
      // Keep the plate inside the image: the off-centre angle shrinks near the camera.
      const double reach = std::max(0.0, 0.38 - 0.03 / d);
      set.push_back({camera_for(wMm, d, tilt, 2 * M_PI * U(rng), 2 * M_PI * U(rng), reach * (2 * U(rng) - 1),
                                0.75 * reach * (2 * U(rng) - 1)),
                     d, tilt, c});
    }

  // Every roundel wholly in the image, not hidden by the arm, each ring surrounded by the
  // plate's white (for the markerless tracker: the back of the hand in view). Renders with the
  // plate drawn, then draws it again as restore_kind.
  auto plate_in_view = [&](const View& v, const std::string& restore_kind) {
    bool inside = true;
    const Eigen::Isometry3d cMm = v.wMc.inverse() * wMm;
    cv::Mat K, D;
    to_cv(info, K, D);
    std::vector<cv::Point3d> rim;
    for (std::size_t i = 0; i < layout.centres.size(); ++i)
      for (int k = 0; k < 16; ++k) {
        const Eigen::Vector3d p = cMm * (layout.centre3(i) + 0.5 * layout.outer_diameter *
                                                                 Eigen::Vector3d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8), 0));
        rim.emplace_back(p.x(), p.y(), p.z());
      }
    std::vector<cv::Point2d> px;
    cv::projectPoints(rim, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, px);
    for (const auto& q : px) inside = inside && q.x > 2 && q.y > 2 && q.x < 637 && q.y < 477;
    // Not hidden by the arm: the ring pixels must change when the plate is blank.
    if (inside) {
      sim.renderer()->set_plate_kind("blank");
      cv::RNG r0(1);
      cv::Mat blank = sim.renderer()->render(sim.world(), v.wMc, sim::ImageEffects(), r0), g0;
      sim.renderer()->set_plate_kind("roundel");  // same geometry test for every plate
      cv::RNG r1(1);
      cv::Mat marked = sim.renderer()->render(sim.world(), v.wMc, sim::ImageEffects(), r1);
      sim.renderer()->set_plate_kind(restore_kind);
      std::vector<cv::Point3d> mid;
      for (std::size_t i = 0; i < layout.centres.size(); ++i)
        for (int k = 0; k < 16; ++k) {
          const double rr = 0.25 * (layout.outer_diameter + layout.inner_diameter);
          const Eigen::Vector3d p = cMm * (layout.centre3(i) + rr * Eigen::Vector3d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8), 0));
          mid.emplace_back(p.x(), p.y(), p.z());
        }
      // ...and each ring is surrounded by the plate's white (not touching
      // the arm's silhouette): the blank plate is bright just outside it.
      std::vector<cv::Point3d> around;
      for (std::size_t i = 0; i < layout.centres.size(); ++i)
        for (int k = 0; k < 16; ++k) {
          const double rr = 0.6 * layout.outer_diameter;
          const Eigen::Vector3d p = cMm * (layout.centre3(i) + rr * Eigen::Vector3d(std::cos(k * M_PI / 8), std::sin(k * M_PI / 8), 0));
          around.emplace_back(p.x(), p.y(), p.z());
        }
      std::vector<cv::Point2d> mpx, apx;
      cv::projectPoints(mid, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, mpx);
      cv::projectPoints(around, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, apx);
      int changed = 0, white = 0;
      for (const auto& q : mpx) {
        const cv::Vec3b a = blank.at<cv::Vec3b>(static_cast<int>(q.y), static_cast<int>(q.x)),
                        b = marked.at<cv::Vec3b>(static_cast<int>(q.y), static_cast<int>(q.x));
        changed += std::abs(int(a[1]) - int(b[1])) > 40;
      }
      for (const auto& q : apx) white += blank.at<cv::Vec3b>(static_cast<int>(q.y), static_cast<int>(q.x))[1] > 150;
      inside = changed >= static_cast<int>(0.9 * mpx.size()) && white == static_cast<int>(apx.size());
    }
    return inside;
  };

  report::Json out;
  out["benchmark"] = "vsgrasp-hand-tracker";
  out["views_per_condition"] = views;
  out["threads"] = 1;
  out["range"] = {{"distance_m", {0.15, 0.8}}, {"tilt_deg", {0, 60}}};
  out["detectors"] = report::Json::object();
  const std::vector<std::string> detectors = {"roundel", "qr", "dot2"};
  for (std::size_t di = 0; di < detectors.size(); ++di) {
    const std::string& det = detectors[di];
    if (!only.empty() && ("," + only + ",").find("," + det + ",") == std::string::npos) continue;
    sim::Scenario sd = s;
    sd.hand_plate = det == "qr" ? "qr" : "roundel";
    sim.reset(sd, 1);
    cv::RNG img_rng(seed);
    std::map<std::string, std::vector<double>> err_mm, err_deg, full_ms, track_ms;
    std::map<std::string, int> detected, total, working_det, working_total;
    std::vector<double> err_mm_40;
    // Fig. 2: detection rate and full-search time per 0.1 m of distance (every condition).
    constexpr double kBinFrom = 0.15, kBinWidth = 0.1;
    constexpr int kBins = 7;
    std::vector<int> bin_total(kBins, 0), bin_detected(kBins, 0);
    std::vector<std::vector<double>> bin_full_ms(kBins);
    // vpDot2's whole-image search takes 0.1 to 1 s a frame: a quarter of the views.
    const std::size_t stride = det == "dot2" ? 4 : 1;
    std::size_t index = 0;
    for (const View& v : set) {
      if (index++ % stride != 0) continue;
      sim::ImageEffects fx;
      if (v.condition == "noise") fx.noise_sigma = 4.0;
      if (v.condition == "blur") fx.blur_sigma = 1.2;
      if (v.condition == "low_light") fx.exposure_gain = 0.35;
      cv::Mat bgr = sim.renderer()->render(sim.world(), v.wMc, fx, img_rng), gray;
      cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
      if (v.condition == "occlusion") {
        // A dark bar (a finger of the other hand, a cable) across part of the image.
        const int w = 640 / 6, x = static_cast<int>(U(rng) * (640 - w));
        cv::rectangle(gray, cv::Rect(x, 0, w / 3, 480), cv::Scalar(40), cv::FILLED);
      }
      hand::HandTrackerParams p;
      p.detector = det;
      hand::HandTracker tr(layout, p);
      tr.set_camera(info);
      // Full search: a tracker that has never seen the hand.
      std::vector<double> t_full, t_track;
      tracked_pose_t m, first;
      for (int r = 0; r < repeats; ++r) {
        tr.reset();
        const auto t0 = clk::now();
        m = tr.process(gray, 0);
        t_full.push_back(std::chrono::duration<double, std::milli>(clk::now() - t0).count());
        if (r == 0) {
          // The first attempt is the detection that counts (a fresh tracker,
          // as after a loss); slow detectors are timed fewer times.
          first = m;
          if (t_full.back() > 20) break;
        }
      }
      m = first;
      const bool ok = m.status == tracked_pose_t::STATUS_TRACKING;
      ++total[v.condition];
      // The working range: 0.2 to 0.6 m, and every roundel wholly in the image.
      const bool inside = plate_in_view(v, sd.hand_plate);
      const bool working = v.distance >= 0.2 && v.distance <= 0.6 && v.tilt <= M_PI / 3 && inside;
      if (!ok && working && !dump.empty())
        cv::imwrite(dump + "/" + det + "_" + v.condition + "_" + std::to_string(static_cast<int>(v.distance * 100)) + "_" +
                        std::to_string(static_cast<int>(v.tilt * 180 / M_PI)) + ".png",
                    gray);
      if (!ok && verbose)
        std::fprintf(stderr, "%s %s d=%.2f tilt=%.0f%s: %s\n", det.c_str(), v.condition.c_str(), v.distance,
                     v.tilt * 180 / M_PI, inside ? "" : " (partly outside or hidden)", m.reason.c_str());
      if (working && v.condition != "occlusion") ++working_total[det];
      if (ok) {
        ++detected[v.condition];
        if (working && v.condition != "occlusion") ++working_det[det];
        const vpHomogeneousMatrix est = to_vp(m.pose);
        const vpHomogeneousMatrix truth = to_vp(to_pose(Eigen::Isometry3d(v.wMc.inverse() * wMh)));
        err_mm[v.condition].push_back(1000 * translation_distance(est, truth));
        err_deg[v.condition].push_back(180 / M_PI * rotation_distance(est, truth));
        if (std::abs(v.distance - 0.4) < 0.05) err_mm_40.push_back(1000 * translation_distance(est, truth));
        // Tracking: the same frame again, from the last pose and centres.
        tr.reset();
        tr.process(gray, 0);  // tracking starts from this frame's result
        for (int r = 0; r < repeats; ++r) {
          const auto t0 = clk::now();
          tr.process(gray, 0);
          t_track.push_back(std::chrono::duration<double, std::milli>(clk::now() - t0).count());
          if (t_track.back() > 20) break;  // a slow detector fell back to a full search: timed once
        }
      }
      full_ms[v.condition].push_back(percentile(t_full, 0.5));
      {
        const int b = std::clamp(static_cast<int>((v.distance - kBinFrom) / kBinWidth), 0, kBins - 1);
        ++bin_total[static_cast<std::size_t>(b)];
        bin_detected[static_cast<std::size_t>(b)] += ok ? 1 : 0;
        bin_full_ms[static_cast<std::size_t>(b)].push_back(percentile(t_full, 0.5));
      }
      for (double t : t_track) track_ms[v.condition].push_back(t);
      full_ms["all"].push_back(percentile(t_full, 0.5));
      for (double t : t_track) track_ms["all"].push_back(t);
    }
    report::Json d;
    d["views_used"] = "1 in " + std::to_string(stride);
    for (const std::string& c : conditions)
      d["conditions"][c] = {
          {"detection_rate", rounded(total[c] ? double(detected[c]) / total[c] : 0.0, 4)},
          {"position_error_mm", {{"median", rounded(percentile(err_mm[c], 0.5), 3)}, {"p95", rounded(percentile(err_mm[c], 0.95), 3)}}},
          {"orientation_error_deg",
           {{"median", rounded(percentile(err_deg[c], 0.5), 3)}, {"p95", rounded(percentile(err_deg[c], 0.95), 3)}}},
          {"full_search_ms_median", rounded(percentile(full_ms[c], 0.5), 3)},
          {"tracking_ms_median", rounded(percentile(track_ms[c], 0.5), 4)}};
    const double track_med = percentile(track_ms["all"], 0.5);
    d["working_range_detection_rate"] = rounded(working_total[det] ? double(working_det[det]) / working_total[det] : 0.0, 4);
    d["full_search_ms"] = {{"median", rounded(percentile(full_ms["all"], 0.5), 3)}, {"p99", rounded(percentile(full_ms["all"], 0.99), 3)}};
    d["tracking_ms"] = {{"median", rounded(track_med, 4)},
                        {"p99", rounded(percentile(track_ms["all"], 0.99), 4)},
                        {"frames_per_second", rounded(track_med > 0 ? 1000.0 / track_med : 0.0, 0)}};
    d["position_error_mm_at_0.4m"] = {{"median", rounded(percentile(err_mm_40, 0.5), 3)},
                                      {"p95", rounded(percentile(err_mm_40, 0.95), 3)},
                                      {"n", err_mm_40.size()}};
    d["by_distance"] = report::Json::array();
    for (int b = 0; b < kBins; ++b) {
      const auto i = static_cast<std::size_t>(b);
      d["by_distance"].push_back({{"from_m", rounded(kBinFrom + b * kBinWidth, 2)},
                                  {"to_m", rounded(kBinFrom + (b + 1) * kBinWidth, 2)},
                                  {"views", bin_total[i]},
                                  {"detection_rate", rounded(bin_total[i] ? double(bin_detected[i]) / bin_total[i] : 0.0, 4)},
                                  {"full_search_ms_median", rounded(percentile(bin_full_ms[i], 0.5), 3)}});
    }
    out["detectors"][det] = d;
    std::fprintf(stderr, "[hand-bench] %s done\n", det.c_str());
  }
  if (only.empty() || ("," + only + ",").find(",mbt,") != std::string::npos) {
    // The hand without markers: the plate is not drawn.
    sim::Scenario sd = s;
    sd.hand_plate = "none";
    sim.reset(sd, 1);
    mp.model = hand_model;
    mp.config = hand_config;
    mp.features = mbt_features;
    mp.coarse_search = !no_coarse;
    mp.refine = !no_refine;
    hand::MbtHandDetector mbt(mp);
    mbt.set_camera(info);
    std::mt19937 prng(seed + 1);
    std::normal_distribution<double> N(0, 1);
    // A pose off by t_off (m) in a random direction and r_off (rad) about a random axis.
    auto off = [&](const vpHomogeneousMatrix& M, double t_off, double r_off) {
      Eigen::Vector3d a(N(prng), N(prng), N(prng)), b(N(prng), N(prng), N(prng));
      a = a.normalized() * t_off;
      b = b.normalized() * r_off;
      return vpHomogeneousMatrix(vpTranslationVector(a.x(), a.y(), a.z()), vpThetaUVector(b.x(), b.y(), b.z())) * M;
    };
    struct Case {
      const char* name;
      double t_off, r_off;
    };
    // prediction_exact: the tracker's own bias, started from the truth.
    const std::vector<Case> cases = {
        {"prediction_exact", 0, 0}, {"prediction_10mm_2deg", 0.010, 2 * M_PI / 180}, {"prediction_30mm_4deg", 0.030, 4 * M_PI / 180}};
    report::Json d;
    d["model"] = hand_model;
    d["features"] = mbt_features;
    d["range_m"] = {0.25, 0.5};
    cv::RNG img_rng(seed);
    std::size_t index = 0;
    // Each view rendered once; each case starts a fresh track on it.
    struct Sample {
      std::map<std::string, std::vector<double>> err_mm, err_deg;
      std::map<std::string, int> detected, total;
      std::vector<double> init_ms, track_ms, init_cpu_ms, track_cpu_ms, iterations, agreement_right, agreement_wrong, matched_right,
          matched_wrong;
      int within_10mm = 0;
      std::map<std::string, int> reasons;
    };
    std::map<std::string, Sample> by_case;
    std::ofstream csv;
    if (!per_view_csv.empty()) {
      csv.open(per_view_csv);
      csv << "case,view,condition,distance_m,tilt_deg,status,err_mm,err_deg,ex_mm,ey_mm,ez_mm,agreement,edge_sites,"
             "projection_error_deg,from_prediction_cpu_ms,matched,residual_px,refined,reason\n";
    }
    for (const View& v : set) {
      ++index;
      if (v.distance < 0.25 || v.distance > 0.5) continue;
      sim::ImageEffects fx;
      if (v.condition == "noise") fx.noise_sigma = 4.0;
      if (v.condition == "blur") fx.blur_sigma = 1.2;
      if (v.condition == "low_light") fx.exposure_gain = 0.35;
      if (!plate_in_view(v, "none")) continue;  // the back of the hand in view and not hidden
      cv::Mat bgr = sim.renderer()->render(sim.world(), v.wMc, fx, img_rng), gray;
      cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
      if (v.condition == "occlusion") {
        const int w = 640 / 6, x = static_cast<int>(U(rng) * (640 - w));
        cv::rectangle(gray, cv::Rect(x, 0, w / 3, 480), cv::Scalar(40), cv::FILLED);
      }
      if (!dump.empty() && index % 50 == 0) cv::imwrite(dump + "/mbt_" + std::to_string(index) + ".png", gray);
      const vpHomogeneousMatrix truth = to_vp(to_pose(Eigen::Isometry3d(v.wMc.inverse() * wMh)));
      for (const Case& c : cases) {
        Sample& S = by_case[c.name];
        hand::HandPrediction pred;  // tMc = identity: tMh is the predicted cMh
        pred.tMh = off(truth, c.t_off, c.r_off);
        mbt.reset();
        mbt.set_prediction(pred);
        const auto t0 = clk::now();
        const double c0 = thread_cpu_ms();
        const tracked_pose_t m = mbt.process(gray, 0);
        S.init_cpu_ms.push_back(thread_cpu_ms() - c0);
        S.init_ms.push_back(std::chrono::duration<double, std::milli>(clk::now() - t0).count());
        S.iterations.push_back(mbt.iterations());
        ++S.total[v.condition];
        ++S.total["all"];
        const bool ok = m.status == tracked_pose_t::STATUS_TRACKING;
        if (csv.is_open()) {
          const vpHomogeneousMatrix est = to_vp(m.pose);
          const bool t = ok;
          std::string why = m.reason;
          std::replace(why.begin(), why.end(), ',', ';');
          char line[512];
          std::snprintf(line, sizeof line, "%s,%zu,%s,%.3f,%.1f,%s,%.2f,%.2f,%.2f,%.2f,%.2f,%.3f,%d,%.1f,%.1f,%.3f,%.2f,%d,", c.name, index,
                        v.condition.c_str(), v.distance, v.tilt * 180 / M_PI, t ? "TRACKING" : "LOST",
                        t ? 1000 * translation_distance(est, truth) : -1.0, t ? 180 / M_PI * rotation_distance(est, truth) : -1.0,
                        t ? 1000 * (est[0][3] - truth[0][3]) : 0.0, t ? 1000 * (est[1][3] - truth[1][3]) : 0.0,
                        t ? 1000 * (est[2][3] - truth[2][3]) : 0.0, mbt.edge_agreement(), m.nfeatures_edge, m.reprojection_error,
                        S.init_cpu_ms.back(), mbt.refinement().matched, mbt.refinement().residual_px,
                        mbt.refinement().moved ? 1 : 0);
          csv << line << why << "\n";
        }
        if (!ok) {
          ++S.reasons[m.reason.substr(0, m.reason.find_first_of("0123456789"))];
          if (verbose)
            std::fprintf(stderr, "mbt %s %s d=%.2f tilt=%.0f: %s\n", c.name, v.condition.c_str(), v.distance, v.tilt * 180 / M_PI,
                         m.reason.c_str());
          continue;
        }
        ++S.detected[v.condition];
        ++S.detected["all"];
        const vpHomogeneousMatrix est = to_vp(m.pose);
        // The edge agreement of a pose within 10 mm of the truth, and of one farther.
        (translation_distance(est, truth) < 0.010 ? S.agreement_right : S.agreement_wrong).push_back(mbt.edge_agreement());
        (translation_distance(est, truth) < 0.010 ? S.matched_right : S.matched_wrong).push_back(mbt.refinement().matched);
        S.within_10mm += translation_distance(est, truth) < 0.010;
        for (const std::string& k : {v.condition, std::string("all")}) {
          S.err_mm[k].push_back(1000 * translation_distance(est, truth));
          S.err_deg[k].push_back(180 / M_PI * rotation_distance(est, truth));
        }
        // Tracking on: the same frame again from the tracked pose (the joints did not move).
        for (int r = 0; r < std::min(repeats, 5); ++r) {
          mbt.set_prediction(pred);
          const auto t1 = clk::now();
          const double c1 = thread_cpu_ms();
          mbt.process(gray, 0);
          S.track_cpu_ms.push_back(thread_cpu_ms() - c1);
          S.track_ms.push_back(std::chrono::duration<double, std::milli>(clk::now() - t1).count());
        }
      }
    }
    for (const Case& c : cases) {
      Sample& S = by_case[c.name];
      report::Json j;
      j["views"] = S.total["all"];
      j["detection_rate"] = rounded(S.total["all"] ? double(S.detected["all"]) / S.total["all"] : 0.0, 4);
      // Without the occluder's views (the bar across the image may hide the hand), as the roundels' working range.
      const int seen = S.total["all"] - S.total["occlusion"], seen_detected = S.detected["all"] - S.detected["occlusion"];
      j["detection_rate_no_occluder"] = rounded(seen ? double(seen_detected) / seen : 0.0, 4);
      // TRACKING and within 10 mm of the truth: a detection that is right.
      j["within_10mm_rate"] = rounded(S.total["all"] ? double(S.within_10mm) / S.total["all"] : 0.0, 4);
      j["position_error_mm"] = {{"median", rounded(percentile(S.err_mm["all"], 0.5), 3)}, {"p95", rounded(percentile(S.err_mm["all"], 0.95), 3)}};
      j["orientation_error_deg"] = {{"median", rounded(percentile(S.err_deg["all"], 0.5), 3)},
                                    {"p95", rounded(percentile(S.err_deg["all"], 0.95), 3)}};
      j["from_prediction_ms"] = {{"median", rounded(percentile(S.init_ms, 0.5), 3)}, {"p99", rounded(percentile(S.init_ms, 0.99), 3)}};
      j["from_prediction_cpu_ms"] = {{"median", rounded(percentile(S.init_cpu_ms, 0.5), 3)}, {"p99", rounded(percentile(S.init_cpu_ms, 0.99), 3)}};
      j["tracking_cpu_ms"] = {{"median", rounded(percentile(S.track_cpu_ms, 0.5), 3)}, {"p99", rounded(percentile(S.track_cpu_ms, 0.99), 3)}};
      j["iterations_median"] = rounded(percentile(S.iterations, 0.5), 1);
      j["tracking_ms"] = {{"median", rounded(percentile(S.track_ms, 0.5), 3)}, {"p99", rounded(percentile(S.track_ms, 0.99), 3)}};
      for (const std::string& cond : conditions)
        j["conditions"][cond] = {
            {"views", S.total[cond]},
            {"detection_rate", rounded(S.total[cond] ? double(S.detected[cond]) / S.total[cond] : 0.0, 4)},
            {"position_error_mm_median", rounded(percentile(S.err_mm[cond], 0.5), 3)},
            {"orientation_error_deg_median", rounded(percentile(S.err_deg[cond], 0.5), 3)}};
      j["edge_agreement_tracked"] = {
          {"within_10mm", {{"n", S.agreement_right.size()}, {"p05", rounded(percentile(S.agreement_right, 0.05), 3)}, {"median", rounded(percentile(S.agreement_right, 0.5), 3)}}},
          {"farther", {{"n", S.agreement_wrong.size()}, {"median", rounded(percentile(S.agreement_wrong, 0.5), 3)}, {"p95", rounded(percentile(S.agreement_wrong, 0.95), 3)}}}};
      j["edge_sites_matched_tracked"] = {
          {"within_10mm", {{"n", S.matched_right.size()}, {"p05", rounded(percentile(S.matched_right, 0.05), 3)}, {"median", rounded(percentile(S.matched_right, 0.5), 3)}}},
          {"farther", {{"n", S.matched_wrong.size()}, {"median", rounded(percentile(S.matched_wrong, 0.5), 3)}, {"p95", rounded(percentile(S.matched_wrong, 0.95), 3)}}}};
      j["lost_reasons"] = report::Json::object();
      for (const auto& [r, n] : S.reasons) j["lost_reasons"][r] = n;
      d["cases"][c.name] = j;
    }
    out["detectors"]["mbt"] = d;
    out["targets_mbt"] = {{"position_error_mm_median_at_most", 3.0},
                          {"orientation_error_deg_median_at_most", 2.0},
                          {"detection_rate_at_least", 0.95},
                          {"tracking_ms_median_below", 10.0}};
    std::fprintf(stderr, "[hand-bench] mbt done\n");
  }
  out["targets_roundel"] = {{"tracking_fps_at_least", 2000},
                            {"full_search_ms_below", 2.0},
                            {"working_range_detection_rate_at_least", 0.99},
                            {"position_error_mm_at_0.4m_at_most", 2.0}};
  out["working_range"] =
      "0.2 to 0.6 m, tilt up to 60 deg, every roundel in the image and not hidden by the arm; clean, noise, blur, low "
      "light (no occluder)";
  if (json_file.empty()) {
    report::write_json(std::cout, out);
    return 0;
  }
  std::ofstream f(json_file);
  report::write_json(f, out);
  if (!f) {
    std::fprintf(stderr, "vsgrasp-hand-bench: cannot write %s\n", json_file.c_str());
    return 2;
  }
  return 0;
}
