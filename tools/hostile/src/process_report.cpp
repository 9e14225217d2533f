#include "process_report.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "bot_procman/info2_t.hpp"
#include "vsgrasp/base/clock.hpp"
#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/hostile/battery.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/lcm/handle_until.hpp"
#include "vsgrasp/process/child_process.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"

namespace vsgrasp::hostile {
namespace {


std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

long proc_status_kb(pid_t pid, const std::string& key) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind(key + ":", 0) == 0) return std::stol(line.substr(key.size() + 1));
  return -1;
}

// A calibration and a blank image; answered by a pose of that image.
std::function<bool(LcmNode&, double)> tracker_probe(const std::string& out_channel) {
  auto last = std::make_shared<int64_t>(0);
  auto subscribed = std::make_shared<bool>(false);
  auto u = std::make_shared<int64_t>(2000000);
  return [=](LcmNode& node, double timeout_s) {
    if (!*subscribed) {
      node.subscribe<tracked_pose_t>(out_channel, [last](const tracked_pose_t& m, const MessageInfo&) { *last = m.source_utime; });
      *subscribed = true;
    }
    camera_info_t info{};
    info.width = 640, info.height = 480;
    const double K[9] = {617.42, 0, 323.59, 0, 615.75, 248.27, 0, 0, 1};
    std::copy(K, K + 9, info.K);
    info.distortion_model = "none";
    info.frame_id = "CameraBottom_optical_frame";
    image_t img{};
    img.width = 640, img.height = 480, img.row_stride = 640, img.pixelformat = image_t::PIXEL_FORMAT_GRAY;
    img.data.assign(640 * 480, 90), img.size = 640 * 480;
    const int64_t end = wall_utime() + static_cast<int64_t>(timeout_s * 1e6);
    const int64_t since = *u + 1;  // a pose of any image of this probe (the newest is processed)
    while (wall_utime() < end) {
      *u += 66667;
      info.utime = img.utime = *u;
      node.publish("CAMERA_BOTTOM_INFO", info);
      node.publish("CAMERA_BOTTOM", img);
      if (handle_until(node, [&] { return *last >= since; }, 2.0)) return true;
    }
    return false;
  };
}

}  // namespace

std::vector<ProcessSpec> system_processes(const std::string& models_dir) {
  std::vector<ProcessSpec> v;
  v.push_back({"vsgrasp-hand-tracker", {"--sim-time"}, "detector ", {"CAMERA_BOTTOM", "CAMERA_BOTTOM_INFO"},
               "calibration + blank image -> HAND_POSE of that image", tracker_probe("HAND_POSE")});
  v.push_back({"vsgrasp-object-tracker", {"--sim-time"}, "features ", {"CAMERA_BOTTOM", "CAMERA_BOTTOM_INFO"},
               "calibration + blank image -> OBJECT_POSE of that image", tracker_probe("OBJECT_POSE")});
  {
    auto status = std::make_shared<int>(-1);
    auto subscribed = std::make_shared<bool>(false);
    auto calls = std::make_shared<int>(0);
    v.push_back({"vsgrasp-servo",
                 {"--sim-time", "--grasp-offset", models_dir + "/grasp_offset.yaml"},
                 "mode ",
                 {"OBJECT_POSE", "HAND_POSE", "ROBOT_STATE", "SERVO_CONTROL"},
                 "SERVO_CONTROL START -> SERVO_STATUS out of IDLE, then RESET -> IDLE",
                 [=](LcmNode& node, double timeout_s) {
                   if (!*subscribed) {
                     node.subscribe<servo_status_t>(
                         "SERVO_STATUS", [status](const servo_status_t& m, const MessageInfo&) { *status = m.state; });
                     *subscribed = true;
                   }
                   // START on odd calls (the state leaves IDLE), RESET on even ones (back to IDLE).
                   const bool start = (++*calls % 2) == 1;
                   const int64_t end = wall_utime() + static_cast<int64_t>(timeout_s * 1e6);
                   while (wall_utime() < end) {
                     *status = -1;
                     servo_control_t c{};
                     c.command = start ? servo_control_t::COMMAND_START : servo_control_t::COMMAND_RESET;
                     node.publish("SERVO_CONTROL", c);
                     auto done = [&] {
                       return start ? *status > servo_status_t::STATE_IDLE : *status == servo_status_t::STATE_IDLE;
                     };
                     if (handle_until(node, done, 1.0)) return true;
                   }
                   return false;
                 }});
  }
  {
    auto last = std::make_shared<int64_t>(0);
    auto subscribed = std::make_shared<bool>(false);
    v.push_back({"vsgrasp-sim",
                 {"--models", models_dir, "--no-camera", "--paused"},
                 "camera off",
                 {"ARM_COMMAND", "HEAD_COMMAND", "BASE_COMMAND", "HAND_COMMAND", "SIM_CONTROL"},
                 "SIM_CONTROL STEP 1 -> SIM_STATUS at a later sim time",
                 [=](LcmNode& node, double timeout_s) {
                   if (!*subscribed) {
                     node.subscribe<sim_status_t>("SIM_STATUS",
                                                  [last](const sim_status_t& m, const MessageInfo&) { *last = m.utime; });
                     *subscribed = true;
                   }
                   if (!handle_until(node, [&] { return *last > 0; }, timeout_s)) return false;
                   const int64_t end = wall_utime() + static_cast<int64_t>(timeout_s * 1e6);
                   while (wall_utime() < end) {
                     const int64_t before = *last;
                     sim_control_t step{};
                     step.command = sim_control_t::COMMAND_STEP;
                     step.nsteps = 1;
                     node.publish("SIM_CONTROL", step);
                     if (handle_until(node, [&] { return *last > before; }, 1.5)) return true;
                   }
                   return false;
                 }});
  }
  {
    auto infos = std::make_shared<int>(0);
    auto subscribed = std::make_shared<bool>(false);
    v.push_back({"vsgrasp-procman",
                 {"--deputy", "--name", "hostile-report"},
                 "deputy hostile-report",
                 {"PMD_ORDERS2", "PMD_DISCOVER", "PMD_INFO2"},
                 "its 1 Hz PMD_INFO2 report keeps coming",
                 [=](LcmNode& node, double timeout_s) {
                   if (!*subscribed) {
                     node.subscribe<bot_procman::info2_t>("PMD_INFO2", [infos](const bot_procman::info2_t& m, const MessageInfo&) {
                       if (m.host == "hostile-report") ++*infos;
                     });
                     *subscribed = true;
                   }
                   const int before = *infos;
                   return handle_until(node, [&] { return *infos >= before + 2; }, timeout_s);
                 }});
  }
  return v;
}

ProcessResult run_under_battery(const ProcessSpec& spec, const std::string& bin_dir, const std::string& url,
                                const std::string& log_dir) {
  ProcessResult r;
  r.binary = spec.binary;
  r.channels = spec.channels;
  r.probe_name = spec.probe_name;
  r.log_path = log_dir + "/" + spec.binary + ".log";
  LcmNode node(url);
  std::vector<std::string> argv = {bin_dir + "/" + spec.binary, "--lcm-url", url};
  argv.insert(argv.end(), spec.args.begin(), spec.args.end());
  process::ChildOptions options;
  options.output = process::ChildOptions::Output::File;
  options.log_file = r.log_path;
  options.append = false;
  options.die_with_parent = true;
  process::ChildProcess child(argv, options);
  if (!child.start()) r.exit_code = 127;
  const pid_t pid = child.pid();
  // Running; if not, its exit code (or 128 + the signal) is kept.
  auto alive = [&] {
    if (child.running()) return true;
    if (pid > 0) r.exit_code = child.exit_code();
    return false;
  };
  const int64_t ready_by = wall_utime() + 60000000;
  while (wall_utime() < ready_by && read_file(r.log_path).find(spec.ready) == std::string::npos && alive())
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  r.started = read_file(r.log_path).find(spec.ready) != std::string::npos;
  if (r.started) {
    r.answered_before = spec.probe(node, 60.0);
    r.hwm_before_kb = proc_status_kb(pid, "VmHWM");
    r.rss_before_kb = proc_status_kb(pid, "VmRSS");
    for (const auto& ch : spec.channels) {
      for (const auto& d : battery(type_of_channel(ch), true)) {
        node.publish_raw(ch, d.bytes.data(), d.bytes.size());
        ++r.sent;
        if (d.name == "oversize-17MiB") ++r.sent_oversize;
      }
    }
    r.answered_after = spec.probe(node, 60.0);
    r.alive_after = alive();
    r.hwm_after_kb = proc_status_kb(pid, "VmHWM");
    r.rss_after_kb = proc_status_kb(pid, "VmRSS");
    // Does memory grow with more huge buffers? Ten more on the first channel.
    const auto big = battery(type_of_channel(spec.channels.front()), true).back();
    for (int i = 0; i < kMoreOversize; ++i) {
      node.publish_raw(spec.channels.front(), big.bytes.data(), big.bytes.size());
      ++r.sent, ++r.sent_oversize;
    }
    r.answered_after = spec.probe(node, 60.0) && r.answered_after;
    r.alive_after = alive() && r.alive_after;
    r.hwm_after_more_kb = proc_status_kb(pid, "VmHWM");
  }
  if (alive()) {
    child.stop(30.0);  // SIGTERM, SIGKILL after 30 s
    r.exit_code = child.exit_code();
  }
  const std::string log = read_file(r.log_path);
  for (const auto& ch : spec.channels) {
    const std::regex re("LCM input " + ch + ": [0-9]+ received, [0-9]+ delivered, ([0-9]+) rejected \\(too_large ([0-9]+)");
    std::smatch m;
    if (!std::regex_search(log, m, re)) continue;
    r.refused_logged = std::max(0L, r.refused_logged) + std::stol(m[1]);
    r.too_large_logged = std::max(0L, r.too_large_logged) + std::stol(m[2]);
  }
  return r;
}

}  // namespace vsgrasp::hostile
