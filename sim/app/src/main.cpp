// vsgrasp-sim: Bullet simulation of Pepper and its bottom camera on LCM.
// Stands in for the robot (ARM_/HEAD_/BASE_/HAND_COMMAND in, ROBOT_STATE out)
// and for the camera (CAMERA_BOTTOM, CAMERA_BOTTOM_INFO), plus SIM_CONTROL in
// and SIM_TRUTH / SIM_STATUS out. --realtime paces on the wall clock;
// --lockstep advances one camera period only once a command stamped with the
// last image's utime has come back (or a time-out, counted).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <iostream>
#include <mutex>
#include <numeric>
#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "vsgrasp/base/data_paths.hpp"
#include "vsgrasp/base/log.hpp"
#include "vsgrasp/base/shutdown.hpp"
#include "vsgrasp/files/config.hpp"
#include "vsgrasp/lcm/cli.hpp"
#include "vsgrasp/lcm/lcm_node.hpp"
#include "vsgrasp/report/figures.hpp"
#include "vsgrasp/report/json_report.hpp"
#include "vsgrasp/sim_app/simulator.hpp"
#include "vsgrasp/sim_render/camera_effects.hpp"
#include "vsgrasp/vision/image_convert.hpp"

using namespace vsgrasp;
using namespace vsgrasp::sim;

namespace {

// The simulator's outputs on their LCM channels; each image also goes to
// on_image (the window) if given.
SimOutputs lcm_outputs(LcmNode& node, std::function<void(const image_t&)> on_image = nullptr) {
  SimOutputs out;
  out.camera = [&node, on_image](const image_t& img, const camera_info_t& info) {
    node.publish("CAMERA_BOTTOM", img);
    node.publish("CAMERA_BOTTOM_INFO", info);
    if (on_image) on_image(img);
  };
  out.robot_state = [&node](const joint_state_t& m) { node.publish("ROBOT_STATE", m); };
  out.truth = [&node](const sim_truth_t& m) { node.publish("SIM_TRUTH", m); };
  out.status = [&node](const sim_status_t& m) { node.publish("SIM_STATUS", m); };
  return out;
}

// CPU time of the whole process (every thread: llvmpipe's too), ms: what a
// frame costs whatever else the machine runs, where wall time does not say.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// CPU time of the calling thread, ms.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

int64_t wall_utime_now() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The simulator's capture stamp (image metadata "capture_wall_utime"), 0 without one.
int64_t capture_stamp(const image_t& img) {
  for (const auto& m : img.metadata)
    if (m.key == "capture_wall_utime") return std::atoll(std::string(m.value.begin(), m.value.end()).c_str());
  return 0;
}

// Runs the benchmark of the issue: physics steps/s, render ms, lockstep RTF.
int run_bench(const SimulatorOptions& base_opts, const std::string& url, int frames) {
  using clk = std::chrono::steady_clock;
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 1) load[0] = -1;
  SimulatorOptions opts = base_opts;
  // Physics alone.
  double steps_per_s = 0, step_cpu_ms = 0;
  {
    SimulatorOptions o = opts;
    o.camera = false;
    Simulator sim(o, {});
    const int n = 2400;
    const auto t0 = clk::now();
    const double c0 = process_cpu_ms();
    for (int i = 0; i < n; ++i) sim.world().step();
    step_cpu_ms = (process_cpu_ms() - c0) / n;
    steps_per_s = n / std::chrono::duration<double>(clk::now() - t0).count();
  }
  // Rendering alone (the camera image of the default scene, lens and sensor included).
  // The image the camera publishes: rendered gray for GRAY (as the simulator does).
  std::vector<double> render_ms, pinhole_ms, render_cpu_ms;
  Simulator sim(opts, {});
  cv::RNG rng(1);
  ImageEffects fx;
  fx.noise_sigma = sim.world().scenario().image_noise_sigma;
  const bool gray = opts.pixelformat == image_t::PIXEL_FORMAT_GRAY;
  auto camera_image = [&] {
    return gray ? sim.renderer()->render_gray(sim.world(), fx, rng) : sim.renderer()->render(sim.world(), fx, rng);
  };
  for (int i = 0; i < 5; ++i) camera_image();  // warm-up
  for (int i = 0; i < 200; ++i) {
    const auto t0 = clk::now();
    sim.renderer()->render_pinhole(sim.world());
    const auto t1 = clk::now();
    const double c1 = process_cpu_ms();
    camera_image();
    render_cpu_ms.push_back(process_cpu_ms() - c1);
    const auto t2 = clk::now();
    pinhole_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    render_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  // The camera stage after the GL read-back, one step at a time (CPU of this
  // thread, ms): luma of the RGBA read-back, lens, sensor, image message, LCM encode.
  std::vector<double> luma_cpu, lens_cpu, sensor_cpu, message_cpu, encode_cpu;
  {
    const cv::Mat pinhole = sim.renderer()->render_pinhole(sim.world());
    cv::Mat rgba, gray_pinhole;
    cv::cvtColor(pinhole, rgba, cv::COLOR_BGR2RGBA);
    const LensDistortion lens(opts.camera_spec.pinhole, opts.camera_spec.distortion);
    SensorNoise noise;
    cv::RNG noise_rng(2);
    std::vector<uint8_t> buffer;
    for (int i = 0; i < 100; ++i) {
      double c = thread_cpu_ms();
      auto lap = [&](std::vector<double>& into) {
        const double now = thread_cpu_ms();
        into.push_back(now - c);
        c = now;
      };
      cv::Mat luma;
      cv::cvtColor(rgba, luma, gray ? cv::COLOR_RGBA2GRAY : cv::COLOR_RGBA2BGR);
      lap(luma_cpu);
      cv::Mat img = lens.apply(luma);
      lap(lens_cpu);
      apply_effects(img, fx, noise, noise_rng);
      lap(sensor_cpu);
      const image_t msg = from_mat(img, opts.pixelformat, 1, opts.jpeg_quality);
      lap(message_cpu);
      buffer.resize(static_cast<std::size_t>(msg.getEncodedSize()));
      msg.encode(buffer.data(), 0, static_cast<int>(buffer.size()));
      lap(encode_cpu);
    }
  }
  // Lockstep over LCM with a trivial consumer that answers each image.
  double rtf = 0, frame_ms = 0, frame_cpu_ms = 0;
  uint64_t timeouts = 0;
  // The camera stage as vsgrasp-trials --latency measures it (capture stamp
  // to the image on the bus, the consumer's LCM receive time), split at the
  // simulator's hand-over to LCM: capture to publish (render, lens, sensor,
  // message), then publish (encode, send) to reception.
  std::vector<double> capture_to_bus_ms, capture_to_publish_ms, publish_to_bus_ms;
  std::mutex stage_mutex;
  int64_t publish_start = 0;
  {
    std::atomic<bool> stop{false};
    std::thread consumer([&] {
      LcmNode node(url);
      node.subscribe<image_t>("CAMERA_BOTTOM", [&](const image_t& img, const MessageInfo& info) {
        if (const int64_t stamp = capture_stamp(img); stamp > 0) {
          std::lock_guard<std::mutex> lock(stage_mutex);
          capture_to_bus_ms.push_back((info.recv_utime - stamp) * 1e-3);
          if (publish_start > 0) publish_to_bus_ms.push_back((info.recv_utime - publish_start) * 1e-3);
        }
        joint_command_t c;
        c.utime = img.utime;
        c.source_utime = img.utime;
        c.num_joints = 0;
        node.publish("ARM_COMMAND", c);
      });
      while (!stop) node.handle(0.05);
    });
    LcmNode node(url);
    SimOutputs outputs = lcm_outputs(node);
    outputs.camera = [&node, &stage_mutex, &publish_start, &capture_to_publish_ms](const image_t& img,
                                                                                   const camera_info_t& info) {
      const int64_t now = wall_utime_now();
      {
        std::lock_guard<std::mutex> lock(stage_mutex);
        publish_start = now;
        if (const int64_t stamp = capture_stamp(img); stamp > 0) capture_to_publish_ms.push_back((now - stamp) * 1e-3);
      }
      node.publish("CAMERA_BOTTOM", img);
      node.publish("CAMERA_BOTTOM_INFO", info);
    };
    auto s = std::make_unique<Simulator>(opts, std::move(outputs));
    node.subscribe<joint_command_t>("ARM_COMMAND", [&](const joint_command_t& c, const MessageInfo&) { s->on_arm_command(c); });
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // consumer subscribed
    const auto t0 = clk::now();
    const double c0 = process_cpu_ms();
    for (int f = 0; f < frames; ++f) {
      const int64_t t = s->advance_frame();
      const auto deadline = clk::now() + std::chrono::seconds(1);
      while (!s->lockstep_answered(t)) {
        if (clk::now() > deadline) {
          ++timeouts;
          break;
        }
        node.handle(0.01);
      }
    }
    const double wall = std::chrono::duration<double>(clk::now() - t0).count();
    frame_cpu_ms = (process_cpu_ms() - c0) / frames;
    rtf = (frames / s->fps()) / wall;
    frame_ms = 1000.0 * wall / frames;
    stop = true;
    consumer.join();
  }
  using report::percentile;
  using report::rounded;
  const double render_median = percentile(render_ms, 0.5);
  report::Json j;
  j["benchmark"] = "vsgrasp-sim";
  j["gl_renderer"] = sim.renderer()->gl_name();
  j["physics_dt_s"] = rounded(opts.world.dt, 6);
  j["solver_iterations"] = opts.world.solver_iterations;
  j["solver_residual"] = opts.world.solver_residual;
  j["physics_steps_per_second"] = rounded(steps_per_s, 1);
  j["physics_cpu_ms_per_step"] = rounded(step_cpu_ms, 4);
  j["load_average_1min"] = rounded(load[0], 2);
  const char* lp = std::getenv("LP_NUM_THREADS");
  j["lp_num_threads"] = lp ? lp : "";
  j["render_ms"] = {{"median", rounded(render_median, 3)},
                    {"p99", rounded(percentile(render_ms, 0.99), 3)},
                    {"frames", render_ms.size()},
                    {"width", opts.camera_spec.pinhole.width},
                    {"height", opts.camera_spec.pinhole.height},
                    {"cpu_median", rounded(percentile(render_cpu_ms, 0.5), 3)},
                    {"channels", gray ? 1 : 3},
                    {"includes", "GL render, readback, lens distortion, sensor noise"}};
  j["render_pinhole_ms"] = {{"median", rounded(percentile(pinhole_ms, 0.5), 3)},
                            {"p99", rounded(percentile(pinhole_ms, 0.99), 3)}};
  auto median = [](const std::vector<double>& v) { return v.empty() ? 0.0 : rounded(percentile(v, 0.5), 3); };
  j["camera_after_readback_cpu_ms"] = {{"luma", median(luma_cpu)},
                                       {"lens", median(lens_cpu)},
                                       {"sensor", median(sensor_cpu)},
                                       {"message", median(message_cpu)},
                                       {"encode", median(encode_cpu)}};
  {
    std::lock_guard<std::mutex> lock(stage_mutex);
    j["camera_stage_ms"] = {{"capture_to_bus_median", median(capture_to_bus_ms)},
                            {"capture_to_bus_p99", capture_to_bus_ms.empty() ? 0.0 : rounded(percentile(capture_to_bus_ms, 0.99), 3)},
                            {"capture_to_publish_median", median(capture_to_publish_ms)},
                            {"publish_to_bus_median", median(publish_to_bus_ms)},
                            {"images", capture_to_bus_ms.size()},
                            {"definition", "vsgrasp-trials --latency's camera stage in the lockstep run: capture stamp to "
                                           "the consumer's LCM receive time, split at the simulator's publish"}};
  }
  j["lockstep"] = {{"fps", rounded(sim.fps(), 1)},
                   {"frames", frames},
                   {"pixelformat", pixelformat_name(opts.pixelformat)},
                   {"wall_ms_per_frame", rounded(frame_ms, 3)},
                   {"cpu_ms_per_frame", rounded(frame_cpu_ms, 3)},
                   {"real_time_factor", rounded(rtf, 2)},
                   {"timeouts", timeouts}};
  j["targets"] = {{"render_ms_median_below", 5.0}, {"lockstep_rtf_at_least", 10.0}};
  j["met"] = {{"render", render_median < 5.0}, {"lockstep", rtf >= 10.0}};
  report::write_json(std::cout, j);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vsgrasp-sim: Bullet simulation of Pepper and its bottom camera");
  CommonOptions common;
  add_common_options(app, common);
  SimulatorOptions opts;
  std::string models = models_dir(), format = "bgr";
  bool lockstep = false, realtime = false, no_camera = false, no_distortion = false, window = false, headless = false,
       bench = false, randomise = false, start_paused = false;
  double lockstep_timeout = 1.0, duration = 0;
  int64_t seed = 0;
  int bench_frames = 300;
  app.add_option("--models", models, "folder with pepper.urdf, box_texture.png, hand_plate.yaml")->capture_default_str();
  app.add_option("--urdf", opts.urdf, "robot URDF (default MODELS/pepper.urdf)");
  app.add_option("--box-texture", opts.box_texture, "box texture (default MODELS/box_texture.png)");
  app.add_option("--plate", opts.plate_layout, "hand plate layout (default MODELS/hand_plate.yaml)");
  app.add_flag("--realtime", realtime, "pace on the wall clock (default)");
  app.add_flag("--lockstep", lockstep, "advance a frame only once the servo answered the last image");
  app.add_option("--lockstep-timeout", lockstep_timeout, "wall seconds to wait for that answer")->capture_default_str();
  app.add_option("--profile", opts.default_profile,
                 "scenario profile of the initial scenario and of every reset that leaves it empty: lab | paper")
      ->check(CLI::IsMember(scenario_profiles()))
      ->capture_default_str();
  app.add_option("--fps", opts.fps, "camera frame rate (default: the scenario profile's, 15 lab, 10 paper; given, it wins)");
  app.add_option("--stale-bound", opts.stale_bound,
                 "s: a moving command computed from an image older than this is counted in SIM_STATUS.stale_commands "
                 "(the servo's stale_bound)")
      ->capture_default_str();
  app.add_option("--latency", opts.latency,
                 "camera latency, capture to publication (s, sim time; default: the scenario's, 0 lab, 0.12-0.2 paper; "
                 "given, it wins)");
  app.add_option("--state-rate", opts.state_rate, "ROBOT_STATE rate (Hz)")->capture_default_str();
  app.add_option("--format", format, "image format: gray, rgb, bgr, mjpeg")->capture_default_str();
  app.add_option("--jpeg-quality", opts.jpeg_quality, "MJPEG quality")->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--samples", opts.render_samples, "MSAA samples of the renderer")->capture_default_str();
  app.add_flag("--no-camera", no_camera, "no rendering: run beside a real vsgrasp-camera");
  app.add_flag("--no-distortion", no_distortion, "ideal pinhole camera (publishes no distortion)");
  app.add_option("--dt", opts.world.dt, "physics step (s)")->capture_default_str();
  app.add_option("--solver-iterations", opts.world.solver_iterations)->capture_default_str();
  app.add_option("--solver-residual", opts.world.solver_residual,
                 "stop a step's solver early once an iteration's squared impulse change is at most this (0: never)")
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the initial scenario");
  app.add_flag("--randomise", randomise, "randomise the initial scenario with --seed");
  app.add_flag("--paused", start_paused, "start paused (SIM_CONTROL resume or step)");
  app.add_option("--duration", duration, "stop after this many sim seconds (0: run until stopped)");
  app.add_flag("--headless", headless, "no window (default)");
  app.add_flag("--window", window, "show the camera in a window if a display exists");
  app.add_flag("--bench", bench, "print the benchmark JSON and exit");
  app.add_option("--bench-frames", bench_frames, "frames of the lockstep benchmark")->capture_default_str();
  if (const int rc = parse_command_line(app, argc, argv, common, "vsgrasp-sim"); rc >= 0) return rc;
  if (lockstep && realtime) {
    log_error("--lockstep and --realtime exclude each other");
    return 2;
  }
  if (lockstep && no_camera) {
    log_error("--lockstep needs the camera: the servo's commands are stamped with image utimes");
    return 2;
  }
  if (opts.urdf == SimulatorOptions().urdf) opts.urdf = models + "/pepper.urdf";
  if (opts.box_texture == SimulatorOptions().box_texture) opts.box_texture = models + "/box_texture.png";
  if (opts.plate_layout == SimulatorOptions().plate_layout) opts.plate_layout = models + "/hand_plate.yaml";
  opts.camera = !no_camera;
  opts.camera_spec = pepper_camera(!no_distortion);
  try {
    opts.pixelformat = pixelformat_from_name(format);
  } catch (const std::exception& e) {
    log_error(e.what());
    return 2;
  }
  if (window && !std::getenv("DISPLAY")) {
    log_warn("--window: no DISPLAY, running headless");
    window = false;
  }

  try {
    if (bench) return run_bench(opts, common.lcm_url, bench_frames);

    LcmNode node(common.lcm_url);
    cv::Mat last_view;
    auto sim = std::make_unique<Simulator>(
        opts, lcm_outputs(node, window ? std::function<void(const image_t&)>([&](const image_t& img) { last_view = to_bgr_mat(img); })
                                       : nullptr));
    if (seed != 0 || randomise || opts.default_profile != "lab") {
      sim_control_t c;
      c.command = sim_control_t::COMMAND_RESET;
      c.seed = seed;
      c.scenario = unset_scenario_message(randomise);
      std::string why;
      if (!sim->on_control(c, &why)) {
        log_error(why);
        return 2;
      }
    }
    sim->set_run_mode(lockstep ? sim_status_t::MODE_LOCKSTEP : sim_status_t::MODE_REALTIME);
    if (start_paused) {
      sim_control_t c;
      c.command = sim_control_t::COMMAND_PAUSE;
      sim->on_control(c);
    }
    bool reset_seen = false;
    // Commands acted on stale data and late commands are logged (the first 20,
    // then every 100th): they should not happen.
    uint64_t stale_logged = 0, late_logged = 0;
    auto gated = [&](const char* channel, int64_t utime, int64_t source, const std::function<void()>& apply) {
      const uint64_t stale = sim->stale_commands(), late = sim->late_commands();
      apply();
      if (sim->stale_commands() > stale && (++stale_logged <= 20 || stale_logged % 100 == 0))
        log_warn(channel, " moved the robot on stale data: computed ", (utime - source) / 1000,
                 " ms after its image (utime ", utime, ", source_utime ", source, "); ", sim->stale_commands(),
                 " such commands so far");
      if (sim->late_commands() > late && (++late_logged <= 20 || late_logged % 100 == 0))
        log_warn(channel, " refused: ", (sim->utime() - utime) / 1000, " ms old on arrival, older than the watchdog; ",
                 sim->late_commands(), " late commands so far");
    };
    node.subscribe<joint_command_t>("ARM_COMMAND", [&](const joint_command_t& c, const MessageInfo&) {
      gated("ARM_COMMAND", c.utime, c.source_utime, [&] { sim->on_arm_command(c); });
    });
    node.subscribe<joint_command_t>("HEAD_COMMAND", [&](const joint_command_t& c, const MessageInfo&) {
      gated("HEAD_COMMAND", c.utime, c.source_utime, [&] { sim->on_head_command(c); });
    });
    node.subscribe<base_command_t>("BASE_COMMAND", [&](const base_command_t& c, const MessageInfo&) {
      gated("BASE_COMMAND", c.utime, c.source_utime, [&] { sim->on_base_command(c); });
    });
    node.subscribe<hand_command_t>("HAND_COMMAND", [&](const hand_command_t& c, const MessageInfo&) { sim->on_hand_command(c); });
    node.subscribe<sim_control_t>("SIM_CONTROL", [&](const sim_control_t& c, const MessageInfo&) {
      std::string why;
      if (!sim->on_control(c, &why)) log_warn("SIM_CONTROL refused: ", why);
      if (c.command == sim_control_t::COMMAND_RESET) {
        reset_seen = true;
        log_info("reset: seed ", c.seed, c.scenario.randomise ? " (randomised)" : "", ", profile ",
                 sim->world().scenario().profile, ", ", sim->fps(), " fps, ", sim->latency() * 1000, " ms latency");
      }
    });
    log_info(lockstep ? "lockstep" : "realtime", ", profile ", opts.default_profile, ", camera ", opts.camera ? "on" : "off", ", ",
             sim->fps(), " fps, ", sim->latency() * 1000, " ms latency, LCM ",
             node.url(), sim->renderer() ? ", GL " + sim->renderer()->gl_name() : "");

    using clk = std::chrono::steady_clock;
    auto rtf_wall = clk::now();
    int64_t rtf_sim = sim->utime();
    auto last_status = clk::now();
    const int64_t end_utime = duration > 0 ? sim->utime() + static_cast<int64_t>(duration * 1e6) : -1;
    auto update_rtf = [&] {
      const double wall = std::chrono::duration<double>(clk::now() - rtf_wall).count();
      if (wall >= 1.0) {
        sim->set_real_time_factor((sim->utime() - rtf_sim) * 1e-6 / wall);
        rtf_wall = clk::now();
        rtf_sim = sim->utime();
      }
    };
    auto show = [&] {
      if (window && !last_view.empty()) {
        cv::imshow("vsgrasp-sim camera", last_view);
        cv::waitKey(1);
      }
    };
    auto paced_start = clk::now();
    int64_t paced_sim = sim->utime();
    while (!shutdown_requested() && (end_utime < 0 || sim->utime() < end_utime)) {
      if (sim->paused()) {
        node.handle(0.05);
        if (clk::now() - last_status > std::chrono::milliseconds(500)) {
          node.publish("SIM_STATUS", sim->status());
          last_status = clk::now();
        }
        paced_start = clk::now();
        paced_sim = sim->utime();
        continue;
      }
      if (lockstep) {
        const int64_t t = sim->advance_frame();
        sim->consume_step_frame();
        show();
        update_rtf();
        reset_seen = false;
        const auto deadline = clk::now() + std::chrono::duration<double>(lockstep_timeout);
        while (!sim->lockstep_answered(t) && !shutdown_requested() && !reset_seen) {
          if (clk::now() > deadline) {
            sim->count_lockstep_timeout();
            break;
          }
          node.handle(std::min(0.05, std::chrono::duration<double>(deadline - clk::now()).count()));
        }
        while (node.handle(0) > 0) {
        }
        continue;
      }
      // Real time: one physics step per dt of wall time.
      if (sim->step()) {
        sim->consume_step_frame();
        show();
      }
      update_rtf();
      const auto due = paced_start + std::chrono::microseconds(sim->utime() - paced_sim);
      // The image the next step captures is of the world as it is now: it is
      // rendered in the wait for that step's instant, and stamped with it.
      sim->render_ahead(wall_utime_now() +
                        std::chrono::duration_cast<std::chrono::microseconds>(due - clk::now()).count());
      do {
        const double wait = std::chrono::duration<double>(due - clk::now()).count();
        if (node.handle(std::max(0.0, wait)) <= 0 && wait <= 0) break;
      } while (clk::now() < due);
      if (clk::now() - due > std::chrono::milliseconds(500)) {  // far behind (slow machine): do not try to catch up
        paced_start = clk::now();
        paced_sim = sim->utime();
      }
    }
    const sim_status_t s = sim->status();
    log_info("stopped at sim time ", (sim->utime() - opts.start_utime) * 1e-6, " s: ", s.frame, " frames, ", s.rejected_commands,
             " rejected commands, ", s.watchdog_stops, " watchdog stops, ", s.lockstep_timeouts, " lockstep time-outs, ",
             s.stale_commands, " stale commands, ", s.late_commands, " late commands");
    return 0;
  } catch (const RobotModelError& e) {
    log_error(e.what());
    return 2;
  } catch (const ConfigError& e) {
    log_error(e.what());
    return 2;
  } catch (const RenderError& e) {
    log_error(e.what());
    return 2;
  } catch (const LcmError& e) {
    log_error(e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    log_error(e.what());
    return 2;
  }
}
