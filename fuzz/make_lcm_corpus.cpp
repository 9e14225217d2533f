// Writes the lcm_decode seed corpus: for every type of checks/lcm_types.hpp,
// <dir>/<type>.bin = the type's index byte + one encoded message with
// content in every field (tests/lcmtypes_fill.hpp for the vsgrasp types),
// and <dir>/<type>.empty.bin with a default-constructed message.
//   vsgrasp-fuzz-make-lcm-corpus fuzz/corpus/lcm_decode
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "vsgrasp/fuzz_checks/lcm_types.hpp"
#include "lcmtypes_fill.hpp"

namespace {

using namespace vsgrasp;

bot_procman::command2_t command2() {
  bot_procman::command2_t c;
  c.exec_str = "vsgrasp-sim --lockstep";
  c.command_name = "sim";
  c.group = "sim";
  c.auto_respawn = 1;
  c.stop_signal = 15;
  c.stop_time_allowed = 5;
  c.num_options = 1;
  c.option_names = {"cwd"};
  c.option_values = {"/tmp"};
  return c;
}

bot_procman::sheriff_cmd2_t sheriff_cmd2() {
  bot_procman::sheriff_cmd2_t s;
  s.cmd = command2();
  s.desired_runid = 3;
  s.force_quit = 0;
  s.sheriff_id = 7;
  return s;
}

bot_procman::deputy_cmd2_t deputy_cmd2() {
  bot_procman::deputy_cmd2_t d;
  d.cmd = command2();
  d.pid = 4242;
  d.actual_runid = 3;
  d.exit_code = 0;
  d.cpu_usage = 0.25f;
  d.mem_vsize_bytes = 1 << 30;
  d.mem_rss_bytes = 1 << 25;
  d.sheriff_id = 7;
  return d;
}

bot_procman::orders2_t orders2() {
  bot_procman::orders2_t o;
  o.utime = 1700000000000002;
  o.host = "robot";
  o.sheriff_name = "sheriff";
  o.cmds = {sheriff_cmd2(), sheriff_cmd2()};
  o.ncmds = 2;
  o.num_options = 0;
  return o;
}

bot_procman::info2_t info2() {
  bot_procman::info2_t i;
  i.utime = 1700000000000003;
  i.host = "robot";
  i.cpu_load = 0.5f;
  i.phys_mem_total_bytes = 1ll << 34;
  i.phys_mem_free_bytes = 1ll << 33;
  i.swap_total_bytes = 0;
  i.swap_free_bytes = 0;
  i.cmds = {deputy_cmd2()};
  i.ncmds = 1;
  i.num_options = 1;
  i.option_names = {"a"};
  i.option_values = {"b"};
  return i;
}

bot_procman::printf_t printf_msg() {
  bot_procman::printf_t p;
  p.utime = 1700000000000004;
  p.deputy_name = "robot";
  p.sheriff_id = 7;
  p.text = "[sim] ready\n";
  return p;
}

bot_procman::discovery_t discovery() {
  bot_procman::discovery_t d;
  d.utime = 1700000000000005;
  d.host = "robot";
  d.nonce = 99;
  return d;
}

// The seed of each type (the embedded types from their filled parents).
image_t seed(const image_t*) { return fill::image(); }
camera_info_t seed(const camera_info_t*) { return fill::camera_info(); }
camera_status_t seed(const camera_status_t*) { return fill::camera_status(); }
tracked_pose_t seed(const tracked_pose_t*) { return fill::tracked_pose(); }
joint_state_t seed(const joint_state_t*) { return fill::joint_state(); }
joint_command_t seed(const joint_command_t*) { return fill::joint_command(); }
base_command_t seed(const base_command_t*) { return fill::base_command(); }
hand_command_t seed(const hand_command_t*) { return fill::hand_command(); }
servo_status_t seed(const servo_status_t*) { return fill::servo_status(); }
servo_control_t seed(const servo_control_t*) { return fill::servo_control(); }
sim_control_t seed(const sim_control_t*) { return fill::sim_control(); }
sim_truth_t seed(const sim_truth_t*) { return fill::sim_truth(); }
sim_status_t seed(const sim_status_t*) { return fill::sim_status(); }
trial_result_t seed(const trial_result_t*) { return fill::trial_result(); }
pose_t seed(const pose_t*) { return fill::pose(0.1, -0.2, 0.5); }
marker_detection_t seed(const marker_detection_t*) { return fill::tracked_pose().markers.at(1); }
image_metadata_t seed(const image_metadata_t*) { return fill::image().metadata.at(0); }
contact_t seed(const contact_t*) { return fill::sim_truth().contacts.at(0); }
sim_scenario_t seed(const sim_scenario_t*) { return fill::sim_control().scenario; }
bot_procman::orders2_t seed(const bot_procman::orders2_t*) { return orders2(); }
bot_procman::info2_t seed(const bot_procman::info2_t*) { return info2(); }
bot_procman::printf_t seed(const bot_procman::printf_t*) { return printf_msg(); }
bot_procman::discovery_t seed(const bot_procman::discovery_t*) { return discovery(); }
bot_procman::command2_t seed(const bot_procman::command2_t*) { return command2(); }
bot_procman::sheriff_cmd2_t seed(const bot_procman::sheriff_cmd2_t*) { return sheriff_cmd2(); }
bot_procman::deputy_cmd2_t seed(const bot_procman::deputy_cmd2_t*) { return deputy_cmd2(); }

template <class Msg>
bool write(const std::string& path, int index, const Msg& m) {
  const int n = m.getEncodedSize();
  std::vector<char> buf(static_cast<std::size_t>(n) + 1);
  buf[0] = static_cast<char>(index);
  if (m.encode(buf.data() + 1, 0, n) != n) {
    std::fprintf(stderr, "cannot encode %s\n", path.c_str());
    return false;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  bool ok = true;
  int files = 0;
#define VSGRASP_FUZZ_WRITE(i, T, name)                                             \
  ok = write(dir + "/" #name ".bin", i, seed(static_cast<const T*>(nullptr))) && ok; \
  ok = write(dir + "/" #name ".empty.bin", i, T()) && ok;                            \
  files += 2;
  VSGRASP_FUZZ_LCM_TYPES(VSGRASP_FUZZ_WRITE)
#undef VSGRASP_FUZZ_WRITE
  std::printf("%d seeds written to %s\n", files, dir.c_str());
  return ok ? 0 : 1;
}
