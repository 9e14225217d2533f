// vsgrasp-hand-robustness-bench: does the hand tracker ever publish a wrong
// pose as TRACKING? (./vsgrasp bench hand-robust)
//
// Renders of the plate by this benchmark's own renderer (plate_renderer.hpp,
// not the simulator's): random poses at 0.2-0.6 m, tilt 0-60 deg from the
// line of sight (uniform in angle), any roll, the plate centre anywhere in
// the image, the real intrinsics and plumb-bob distortion of
// models/camera_bottom.yaml, clutter, occluders, motion blur, defocus,
// exposure and noise. Two sets: single frames (a fresh tracker each frame,
// no history) and smooth sequences whose tilt passes near zero (the tracker
// keeps its history). Each frame goes through two trackers: "before", the
// pose and identification of the tracker as it was (one vpPose solution, the
// best residual; no identification margin), and "after", today's defaults.
// Counted: detection in the working range (0.2-0.6 m, every roundel wholly
// in view and not occluded) and wrong poses published as TRACKING (the hand
// frame cMh more than 1 cm or 5 deg from the truth). JSON on stdout;
// --report-md FILE writes the Markdown fragment of docs/reliability.md.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/plate_renderer/plate_renderer.hpp"
#include "vsgrasp/hand_tracker/hand_tracker.hpp"
#include "vsgrasp/hand_tracker/roundel_detector.hpp"
#include "vsgrasp/hand_tracker/roundel_plate_detector.hpp"
#include "vsgrasp/process/command_as_typed.hpp"
#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/vision/calibration_file.hpp"
#include "vsgrasp/vision/pose_convert.hpp"

using namespace vsgrasp;
using vsgrasp::report::percentile;
using vsgrasp::report::rounded;

namespace {

constexpr double kDeg = M_PI / 180;

struct Outcome {
  bool tracking = false;
  double err_mm = 0, err_deg = 0, reprojection_px = 0;
  std::string reason, raw;
  long us = 0;
};

struct Frame {
  bool working = false;
  double distance = 0, tilt_deg = 0;
  int sequence = -1, index = 0;
  Outcome before, after;
  int passes = 0;        // the detector's passes over the frame (after)
  std::string found_by;  // what found the plate's roundels (after)
};

std::string reason_class(const std::string& r) {
  // Numbers out: "3 of 4 roundels found (threshold 128)" -> "# of # roundels found (threshold #)".
  std::string out;
  bool in_num = false;
  for (char c : r) {
    const bool num = std::isdigit(static_cast<unsigned char>(c)) || ((c == '.' || c == '-') && in_num);
    if (num) {
      if (!in_num) out += '#';
      in_num = true;
    } else {
      in_num = false;
      out += c;
    }
  }
  return out;
}

Outcome judge(const tracked_pose_t& m, const vpHomogeneousMatrix& true_cMh) {
  Outcome o;
  o.tracking = m.status == tracked_pose_t::STATUS_TRACKING;
  o.reason = o.tracking ? "" : reason_class(m.reason);
  o.raw = m.reason;
  o.us = static_cast<long>(m.processing_us);
  o.reprojection_px = m.reprojection_error;
  if (o.tracking) {
    const vpHomogeneousMatrix est = to_vp(m.pose);
    o.err_mm = 1000 * translation_distance(est, true_cMh);
    o.err_deg = rotation_distance(est, true_cMh) / kDeg;
  }
  return o;
}

bool wrong(const Outcome& o) { return o.tracking && (o.err_mm > 10 || o.err_deg > 5); }

struct Summary {
  long frames = 0, working = 0, working_detected = 0, tracking = 0, wrong = 0;
  std::vector<double> err_mm, err_deg, us;
  std::map<std::string, long> lost;
  std::vector<const Frame*> wrong_frames;
};

Summary summarise(const std::vector<Frame>& frames, bool after) {
  Summary s;
  for (const Frame& f : frames) {
    const Outcome& o = after ? f.after : f.before;
    ++s.frames;
    s.us.push_back(static_cast<double>(o.us));
    if (f.working) ++s.working;
    if (o.tracking) {
      ++s.tracking;
      if (f.working) ++s.working_detected;
      if (wrong(o)) {
        ++s.wrong;
        s.wrong_frames.push_back(&f);
      } else if (f.working) {
        s.err_mm.push_back(o.err_mm);
        s.err_deg.push_back(o.err_deg);
      }
    } else {
      ++s.lost[o.reason];
    }
  }
  return s;
}

report::Json json_summary(const Summary& s, bool after) {
  report::Json j;
  j["frames"] = s.frames;
  j["working_range_frames"] = s.working;
  j["working_range_detected"] = s.working_detected;
  j["working_range_detection_rate"] = rounded(s.working ? double(s.working_detected) / s.working : 0.0, 4);
  j["tracking"] = s.tracking;
  j["wrong_as_tracking"] = s.wrong;
  j["wrong_per_1000_frames"] = rounded(s.frames ? 1000.0 * s.wrong / s.frames : 0.0, 3);
  j["position_error_mm"] = {{"median", rounded(percentile(s.err_mm, 0.5), 3)},
                            {"p95", rounded(percentile(s.err_mm, 0.95), 3)},
                            {"max", rounded(percentile(s.err_mm, 1), 3)}};
  j["orientation_error_deg"] = {{"median", rounded(percentile(s.err_deg, 0.5), 3)},
                                {"p95", rounded(percentile(s.err_deg, 0.95), 3)},
                                {"max", rounded(percentile(s.err_deg, 1), 3)}};
  j["time_us"] = {{"median", report::whole_number(percentile(s.us, 0.5))},
                  {"p99", report::whole_number(percentile(s.us, 0.99))}};
  std::vector<std::pair<long, std::string>> lost;
  for (const auto& [k, n] : s.lost) lost.emplace_back(n, k);
  std::sort(lost.rbegin(), lost.rend());
  j["lost"] = report::Json::object();
  for (std::size_t i = 0; i < lost.size() && i < 8; ++i) j["lost"][lost[i].second] = lost[i].first;
  j["wrong_examples"] = report::Json::array();
  for (std::size_t i = 0; i < s.wrong_frames.size() && i < 6; ++i) {
    const Frame& f = *s.wrong_frames[i];
    const Outcome& w = after ? f.after : f.before;
    j["wrong_examples"].push_back({{"sequence", f.sequence},
                                   {"frame", f.index},
                                   {"distance_m", rounded(f.distance, 3)},
                                   {"tilt_deg", rounded(f.tilt_deg, 1)},
                                   {"error_mm", rounded(w.err_mm, 1)},
                                   {"error_deg", rounded(w.err_deg, 1)}});
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-hand-robustness-bench: wrong hand poses published as TRACKING, on independent renders (JSON)");
  std::string models = models_dir(), report_md, json_out, dump;
  int singles = 10000, sequences = 100, seq_frames = 100, jobs = 1;
  uint64_t seed = 11;
  app.add_option("--models", models)->capture_default_str();
  app.add_option("--single", singles, "single frames (fresh tracker each)")->capture_default_str();
  app.add_option("--sequences", sequences, "smooth sequences (tracker with history)")->capture_default_str();
  app.add_option("--sequence-frames", seq_frames, "frames per sequence (15 fps)")->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  app.add_option("--jobs", jobs, "threads (results do not depend on it)")->capture_default_str();
  app.add_option("--report-md", report_md, "write the Markdown fragment for docs/reliability.md");
  app.add_option("--json", json_out, "also write the JSON to this file");
  app.add_option("--dump-wrong", dump, "write the frames published wrong (after) to this folder");
  std::string dump_missed;
  app.add_option("--dump-missed", dump_missed,
                 "write the working-range single frames the tracker (after) lost to this folder, with missed.csv: "
                 "appearance, reason, and per roundel its true centre and ellipse and whether a candidate was found there");
  bool verbose = false;
  app.add_flag("--verbose", verbose, "list the working-range frames lost and the wrong ones (stderr)");
  hand::HandTrackerParams tune;
  app.add_option("--ambiguity-ratio", tune.ambiguity_ratio, "tracker setting (after)")->capture_default_str();
  app.add_option("--order-margin", tune.min_order_margin, "tracker setting (after)")->capture_default_str();
  app.add_option("--residual-floor", tune.residual_floor_px, "tracker setting (after)")->capture_default_str();
  app.add_option("--harmless-separation", tune.harmless_separation_deg, "tracker setting (after)")->capture_default_str();
  std::string samples;
  app.add_option("--samples", samples, "write the first 12 single frames to this folder (to look at the renders)");
  CLI11_PARSE(app, argc, argv);
  cv::setNumThreads(1);
  std::vector<std::string> words = {"build/bin/vsgrasp-hand-robustness-bench"};
  words.insert(words.end(), argv + 1, argv + argc);
  const std::string cmdline = process::command_as_typed(words);

  const HandPlateLayout layout = load_hand_plate_layout(models + "/hand_plate.yaml");
  const camera_info_t camera = load_calibration(models + "/camera_bottom.yaml");
  const bench::PlateRenderer renderer(layout, camera);
  const vpHomogeneousMatrix mMh = to_vp(to_pose(layout.mMh));
  const int W = camera.width, H = camera.height;

  hand::HandTrackerParams before_p;
  before_p.resolve_ambiguity = false;
  before_p.min_order_margin = 0;
  before_p.max_candidates = 7;
  hand::HandTrackerParams after_p = tune;

  std::vector<Frame> single(static_cast<std::size_t>(std::max(0, singles)));
  std::vector<Frame> seq(static_cast<std::size_t>(std::max(0, sequences * seq_frames)));
  std::mutex dump_mutex;
  std::vector<std::pair<int, std::string>> missed_lines;
  const auto t_start = std::chrono::steady_clock::now();

  auto run_frame = [&](Frame& f, const vpHomogeneousMatrix& cMm, const bench::PlateAppearance& a, hand::HandTracker& tb,
                       hand::HandTracker& ta) {
    bench::PlateTruth truth;
    const cv::Mat img = renderer.render(cMm, a, &truth);
    f.working = truth.all_visible();
    const vpHomogeneousMatrix cMh = cMm * mMh;
    f.before = judge(tb.process(img, f.index), cMh);
    const tracked_pose_t after_msg = ta.process(img, f.index);
    f.after = judge(after_msg, cMh);
    if (const auto* rd = dynamic_cast<const hand::RoundelPlateDetector*>(&ta.detector())) {
      f.passes = rd->passes();
      f.found_by = rd->found_by();
    }
    const std::vector<marker_detection_t>& last_markers = after_msg.markers;
    if (verbose && ((f.working && !f.after.tracking) || wrong(f.after) || wrong(f.before))) {
      std::lock_guard<std::mutex> lock(dump_mutex);
      std::fprintf(stderr, "s%d f%d d=%.3f tilt=%.1f working=%d gain=%.2f noise=%.1f blur=%.1f/%.1f clutter=%d | before %s %.1f mm %.1f deg | after %s %.1f mm %.1f deg\n",
                   f.sequence, f.index, f.distance, f.tilt_deg, f.working, a.gain, a.noise_sigma, a.motion_px, a.defocus_sigma, a.clutter,
                   f.before.tracking ? "T" : f.before.reason.c_str(), f.before.err_mm, f.before.err_deg,
                   f.after.tracking ? "T" : f.after.raw.c_str(), f.after.err_mm, f.after.err_deg);
    }
    if (!samples.empty() && f.sequence < 0 && f.index < 12)
      cv::imwrite(samples + "/single_" + std::to_string(f.index) + ".png", img);
    if (!dump.empty() && wrong(f.after)) {
      std::lock_guard<std::mutex> lock(dump_mutex);
      cv::imwrite(dump + "/wrong_s" + std::to_string(f.sequence) + "_f" + std::to_string(f.index) + ".png", img);
    }
    if (!dump_missed.empty() && f.sequence < 0 && f.working && !f.after.tracking) {
      // One line per missed frame: which roundels had a candidate within a
      // third of their size of the true centre, and what they look like.
      const auto ellipses = renderer.roundel_ellipses(cMm);
      std::ostringstream line;
      char buf[512];
      std::snprintf(buf, sizeof buf, "%d,%.3f,%.1f,%.2f,%.1f,%.2f,%.1f,%.2f,%d,%.0f,%.0f,%.0f,%.0f,%d,\"%s\"", f.index, f.distance,
                    f.tilt_deg, a.gain, a.offset, a.noise_sigma, a.motion_px, a.defocus_sigma, a.clutter, a.background,
                    a.plate_white, a.ring_black, a.hand, static_cast<int>(last_markers.size()), f.after.raw.c_str());
      line << buf;
      for (std::size_t i = 0; i < truth.centres.size(); ++i) {
        bool found = false;
        for (const auto& m : last_markers)
          found = found || std::hypot(m.u - truth.centres[i].x, m.v - truth.centres[i].y) < std::max(1.5, ellipses[i].semi_minor / 3);
        std::snprintf(buf, sizeof buf, ",%.1f,%.1f,%.2f,%.2f,%d", truth.centres[i].x, truth.centres[i].y, ellipses[i].semi_major,
                      ellipses[i].semi_minor, found ? 1 : 0);
        line << buf;
      }
      line << ",\"";
      for (const auto& m : last_markers) {
        std::snprintf(buf, sizeof buf, "%.1f %.1f %.1f %.1f %.2f;", m.u, m.v, m.semi_major, m.semi_minor, m.score);
        line << buf;
      }
      line << "\"";
      // At which global thresholds the detector's tests accept each roundel
      // (a frame missed at every threshold needs more than a threshold
      // search), and what they make of it at the middle of its grey levels.
      std::vector<std::string> at(truth.centres.size());
      hand::RoundelParams rp;
      rp.inner_to_outer = layout.inner_diameter / layout.outer_diameter;
      hand::RoundelDetector det(rp);
      const double white = std::clamp(a.plate_white * a.gain + a.offset, 0.0, 255.0),
                   black = std::clamp(a.ring_black * a.gain + a.offset, 0.0, 255.0);
      for (std::size_t i = 0; i < truth.centres.size(); ++i) {
        for (int t = 8; t <= 248; t += 8)
          if (det.explain(img, t, truth.centres[i], ellipses[i].semi_major).rfind("roundel", 0) == 0) at[i] += std::to_string(t) + " ";
        at[i] += "| mid " + std::to_string(static_cast<int>((white + black) / 2)) + ": " +
                 det.explain(img, static_cast<int>((white + black) / 2), truth.centres[i], ellipses[i].semi_major);
      }
      for (const auto& s : at) line << ",\"" << s << "\"";
      std::lock_guard<std::mutex> lock(dump_mutex);
      cv::imwrite(dump_missed + "/missed_f" + std::to_string(f.index) + ".png", img);
      {
        // The plate's neighbourhood enlarged (nearest neighbour, so pixels stay pixels) to look at.
        double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9, r = 0;
        for (std::size_t i = 0; i < truth.centres.size(); ++i) {
          u0 = std::min(u0, truth.centres[i].x), u1 = std::max(u1, truth.centres[i].x);
          v0 = std::min(v0, truth.centres[i].y), v1 = std::max(v1, truth.centres[i].y);
          r = std::max(r, ellipses[i].semi_major);
        }
        const cv::Rect box = cv::Rect(static_cast<int>(u0 - 2 * r), static_cast<int>(v0 - 2 * r), static_cast<int>(u1 - u0 + 4 * r),
                                      static_cast<int>(v1 - v0 + 4 * r)) & cv::Rect(0, 0, img.cols, img.rows);
        if (box.area() > 0) {
          const int k = std::max(1, 480 / std::max(box.width, box.height));
          cv::Mat crop;
          cv::resize(img(box), crop, cv::Size(), k, k, cv::INTER_NEAREST);
          cv::imwrite(dump_missed + "/crop_f" + std::to_string(f.index) + ".png", crop);
        }
      }
      missed_lines.emplace_back(f.index, line.str());
    }
  };

  auto single_worker = [&](int job) {
    hand::HandTracker tb(layout, before_p), ta(layout, after_p);
    tb.set_camera(camera);
    ta.set_camera(camera);
    for (int i = job; i < singles; i += jobs) {
      Frame& f = single[static_cast<std::size_t>(i)];
      f.index = i;
      const bench::RandomView view = bench::random_single_view(renderer, seed, i);
      f.distance = view.distance;
      f.tilt_deg = view.tilt / kDeg;
      const vpHomogeneousMatrix& cMm = view.cMm;
      const bench::PlateAppearance& a = view.appearance;
      tb.reset();
      ta.reset();
      run_frame(f, cMm, a, tb, ta);
    }
  };

  auto sequence_worker = [&](int job) {
    for (int s = job; s < sequences; s += jobs) {
      hand::HandTracker tb(layout, before_p), ta(layout, after_p);
      tb.set_camera(camera);
      ta.set_camera(camera);
      std::mt19937_64 rng((seed + 7777) * 1000003ull + static_cast<uint64_t>(s));
      std::uniform_real_distribution<double> U(0, 1);
      auto R = [&](double a, double b) { return a + (b - a) * U(rng); };
      // A hand moving in front of the camera: distance, image position and
      // roll vary smoothly; the tilt vector (tilt and its direction) passes
      // within a few degrees of the line of sight at mid-sequence.
      const double d0 = R(0.28, 0.52), dA = R(0, 0.08), dw = R(0.3, 1.2), dp = R(0, 2 * M_PI);
      const double uA = R(0.1, 0.35) * W, uw = R(0.2, 0.8), up = R(0, 2 * M_PI);
      const double vA = R(0.1, 0.35) * H, vw = R(0.2, 0.8), vp = R(0, 2 * M_PI);
      const double closest = R(0, 8) * kDeg, dir = R(0, 2 * M_PI), speed = R(4, 20) * kDeg;
      const double wob = R(0, 4) * kDeg, wobw = R(0.5, 2);
      const double roll0 = R(0, 2 * M_PI), rollw = R(-30, 30) * kDeg;
      const double tc = R(0.3, 0.7) * seq_frames / 15.0;
      bench::PlateAppearance base = bench::random_appearance(rng, 0);
      const int occ_start = U(rng) < 0.3 ? static_cast<int>(R(0, seq_frames)) : -1, occ_len = static_cast<int>(R(3, 15));
      for (int k = 0; k < seq_frames; ++k) {
        const double t = k / 15.0;
        Frame& f = seq[static_cast<std::size_t>(s * seq_frames + k)];
        f.sequence = s;
        f.index = k;
        f.distance = std::clamp(d0 + dA * std::sin(dw * t + dp), 0.2, 0.6);
        const double u = W / 2.0 + uA * std::sin(uw * t + up), v = H / 2.0 + vA * std::sin(vw * t + vp);
        const Eigen::Vector2d tau = closest * Eigen::Vector2d(std::cos(dir), std::sin(dir)) +
                                    (t - tc) * speed * Eigen::Vector2d(-std::sin(dir), std::cos(dir)) +
                                    wob * std::sin(wobw * t) * Eigen::Vector2d(1, 0.5);
        double tilt = tau.norm();
        tilt = std::min(tilt, 60 * kDeg);
        f.tilt_deg = tilt / kDeg;
        const vpHomogeneousMatrix cMm = bench::plate_pose_on_ray(renderer, u, v, f.distance, tilt, std::atan2(tau.y(), tau.x()),
                                                                 roll0 + rollw * t);
        bench::PlateAppearance a = base;
        a.seed = base.seed + static_cast<uint64_t>(k);  // new noise each frame, same scene
        a.occluder = occ_start >= 0 && k >= occ_start && k < occ_start + occ_len;
        run_frame(f, cMm, a, tb, ta);
      }
    }
  };

  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(single_worker, j);
  for (auto& th : pool) th.join();
  pool.clear();
  for (int j = 0; j < jobs; ++j) pool.emplace_back(sequence_worker, j);
  for (auto& th : pool) th.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!dump_missed.empty()) {
    std::sort(missed_lines.begin(), missed_lines.end());
    std::ofstream csv(dump_missed + "/missed.csv");
    csv << "frame,distance_m,tilt_deg,gain,offset,noise,motion_px,defocus_px,clutter,background,plate_white,ring_black,hand,candidates,reason";
    for (int i = 0; i < 4; ++i)
      csv << ",u" << i << ",v" << i << ",a" << i << ",b" << i << ",found" << i;
    csv << ",candidates,thresholds0,thresholds1,thresholds2,thresholds3\n";
    for (const auto& l : missed_lines) csv << l.second << "\n";
  }

  if (verbose) {
    // How the detector found the plate, in the working range and outside it.
    for (const auto* set : {&single, &seq}) {
      std::map<std::string, std::vector<int>> by;
      for (const Frame& f : *set)
        by[std::string(f.working ? "working " : "outside ") + (f.after.tracking ? "tracking " : "lost ") +
           (f.found_by.empty() ? "-" : f.found_by)].push_back(f.passes);
      // The residual of right poses: the centres' own noise.
      std::vector<double> rms;
      for (const Frame& f : *set)
        if (f.working && f.after.tracking && !wrong(f.after)) rms.push_back(f.after.reprojection_px);
      std::fprintf(stderr, "%s: reprojection error of right poses: median %.4f, p90 %.4f, p99 %.4f px\n", set == &single ? "single" : "sequence",
                   percentile(rms, 0.5), percentile(rms, 0.9), percentile(rms, 0.99));
      for (auto& [k, v] : by) {
        std::sort(v.begin(), v.end());
        std::fprintf(stderr, "%s %s: %zu frames, passes median %d, max %d\n", set == &single ? "single" : "sequence", k.c_str(), v.size(),
                     v[v.size() / 2], v.back());
      }
    }
  }
  const Summary sb = summarise(single, false), sa = summarise(single, true), qb = summarise(seq, false), qa = summarise(seq, true);
  report::Json js;
  js["benchmark"] = "vsgrasp-hand-robustness";
  js["command"] = cmdline;
  js["renderer"] = "own (plate_renderer.cpp), models/camera_bottom.yaml intrinsics and plumb-bob distortion, 4x4 supersampling";
  js["range"] = {{"distance_m", {0.2, 0.6}}, {"tilt_deg", {0, 60}}, {"roll", "any"}, {"image_position", "anywhere"}};
  js["wrong"] = "TRACKING with the hand pose more than 10 mm or 5 deg from the truth";
  js["seed"] = seed;
  js["jobs"] = jobs;
  js["run_time_s"] = static_cast<int>(seconds);
  js["single_frames"] = {{"before", json_summary(sb, false)}, {"after", json_summary(sa, true)}};
  js["sequences"] = {{"count", sequences},
                     {"frames_each", seq_frames},
                     {"before", json_summary(qb, false)},
                     {"after", json_summary(qa, true)}};
  report::write_json(std::cout, js);
  if (!json_out.empty()) {
    std::ofstream json_file(json_out);
    report::write_json(json_file, js);
  }

  if (!report_md.empty()) {
    std::ofstream md(report_md);
    md << "| set | tracker | frames | detected in the working range | published TRACKING | wrong as TRACKING (> 1 cm or > 5 deg) | error when right: median, p95 | time per frame: median, p99 |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    auto row = [&](const char* set, const char* who, const Summary& s) {
      using report::figure_text;
      md << fmt::format("| {} | {} | {} | {:.2f}% ({} of {}) | {} | {} ({:.2f} per 1000) | {}, {} mm; {}, {} deg | {}, {} us |\n",
                        set, who, s.frames, s.working ? 100.0 * s.working_detected / s.working : 0.0, s.working_detected,
                        s.working, s.tracking, s.wrong, s.frames ? 1000.0 * s.wrong / s.frames : 0.0,
                        figure_text(percentile(s.err_mm, 0.5), 2), figure_text(percentile(s.err_mm, 0.95), 2),
                        figure_text(percentile(s.err_deg, 0.5), 2), figure_text(percentile(s.err_deg, 0.95), 2),
                        figure_text(percentile(s.us, 0.5), 0), figure_text(percentile(s.us, 0.99), 0));
    };
    row("single frames (no history)", "before", sb);
    row("single frames (no history)", "after", sa);
    row("sequences (history)", "before", qb);
    row("sequences (history)", "after", qa);
    md << "\nWorking range: 0.2-0.6 m, tilt 0-60 deg, every roundel wholly in view and not occluded. "
       << "Renders by the benchmark's own renderer (not the simulator's), Pepper's bottom-camera intrinsics and distortion, "
       << "clutter, occluders, blur, exposure and noise; sequences: " << sequences << " x " << seq_frames
       << " frames at 15 fps whose tilt passes near zero. \"before\": one vpPose solution and no identification margin "
       << "(the tracker's pose and identification as they were, with today's detector); \"after\": both planar solutions, "
       << "margins and continuity.\n\n"
       << "Command (" << static_cast<int>(seconds) << " s):\n\n```sh\n" << cmdline << "\n```\n";
  }
  return 0;
}
