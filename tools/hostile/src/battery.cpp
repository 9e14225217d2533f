#include "vsgrasp/hostile/battery.hpp"

#include <functional>
#include <limits>
#include <map>
#include <stdexcept>

#include "bot_procman/discovery_t.hpp"
#include "bot_procman/info2_t.hpp"
#include "bot_procman/orders2_t.hpp"
#include "bot_procman/printf_t.hpp"
#include "vsgrasp/base_command_t.hpp"
#include "vsgrasp/camera_info_t.hpp"
#include "vsgrasp/camera_status_t.hpp"
#include "vsgrasp/hand_command_t.hpp"
#include "vsgrasp/image_t.hpp"
#include "vsgrasp/joint_command_t.hpp"
#include "vsgrasp/joint_state_t.hpp"
#include "vsgrasp/servo_control_t.hpp"
#include "vsgrasp/servo_status_t.hpp"
#include "vsgrasp/sim_control_t.hpp"
#include "vsgrasp/sim_status_t.hpp"
#include "vsgrasp/sim_truth_t.hpp"
#include "vsgrasp/tracked_pose_t.hpp"
#include "vsgrasp/trial_result_t.hpp"

namespace vsgrasp::hostile {
namespace {

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// A valid encoding of a type and where its first count field and its first
// string length are (kNone if it has none).
struct TypeLayout {
  std::vector<uint8_t> valid;
  std::size_t count_at = kNone;
  std::size_t string_at = kNone;
};

template <class Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

// The int32 that grows by one from `m` to `grown`: where their encodings first
// differ (its low byte), less three.
template <class Msg>
std::size_t first_difference(const Msg& m, const std::function<void(Msg&)>& grow) {
  if (!grow) return kNone;
  Msg g = m;
  grow(g);
  const auto a = encode(m), b = encode(g);
  std::size_t p = 0;
  while (p < a.size() && p < b.size() && a[p] == b[p]) ++p;
  return p >= 3 && p < a.size() ? p - 3 : kNone;
}

template <class Msg>
TypeLayout layout(const std::function<void(Msg&)>& init, const std::function<void(Msg&)>& grow_count,
                  const std::function<void(Msg&)>& grow_string) {
  Msg m{};
  if (init) init(m);
  return {encode(m), first_difference(m, grow_count), first_difference(m, grow_string)};
}

void put_be32(std::vector<uint8_t>& b, std::size_t at, int32_t v) {
  const auto u = static_cast<uint32_t>(v);
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<uint8_t>(u >> (24 - 8 * i));
}

using namespace vsgrasp;
using Layouts = std::map<std::string, std::function<TypeLayout()>>;

const Layouts& layouts() {
  static const Layouts l = {
      {"image_t",
       [] {
         return layout<image_t>(
             [](image_t& m) {
               m.width = 4, m.height = 2, m.row_stride = 4, m.pixelformat = image_t::PIXEL_FORMAT_GRAY;
               m.data.assign(8, 128), m.size = 8;
               m.metadata.resize(1), m.metadata[0].key = "k", m.nmetadata = 1;
             },
             [](image_t& m) { m.metadata.push_back(m.metadata[0]), ++m.nmetadata; },
             [](image_t& m) { m.metadata[0].key += "x"; });
       }},
      {"camera_info_t",
       [] {
         return layout<camera_info_t>(
             nullptr, [](camera_info_t& m) { m.distortion.push_back(0), ++m.ndistortion; },
             [](camera_info_t& m) { m.distortion_model += "x"; });
       }},
      {"camera_status_t",
       [] { return layout<camera_status_t>(nullptr, nullptr, [](camera_status_t& m) { m.source += "x"; }); }},
      {"tracked_pose_t",
       [] {
         return layout<tracked_pose_t>(
             nullptr, [](tracked_pose_t& m) { m.markers.resize(1), m.nmarkers = 1; },
             [](tracked_pose_t& m) { m.reason += "x"; });
       }},
      {"joint_state_t",
       [] {
         return layout<joint_state_t>(
             [](joint_state_t& m) {
               m.name = {"HeadYaw"}, m.position = {0}, m.velocity = {0}, m.effort = {0}, m.num_joints = 1;
             },
             [](joint_state_t& m) {
               m.name.push_back("HeadPitch"), m.position.push_back(0), m.velocity.push_back(0);
               m.effort.push_back(0), ++m.num_joints;
             },
             [](joint_state_t& m) { m.name[0] += "x"; });
       }},
      {"joint_command_t",
       [] {
         return layout<joint_command_t>(
             [](joint_command_t& m) { m.name = {"HeadYaw"}, m.velocity = {0}, m.num_joints = 1; },
             [](joint_command_t& m) { m.name.push_back("HeadPitch"), m.velocity.push_back(0), ++m.num_joints; },
             [](joint_command_t& m) { m.name[0] += "x"; });
       }},
      {"base_command_t", [] { return layout<base_command_t>(nullptr, nullptr, nullptr); }},
      {"hand_command_t", [] { return layout<hand_command_t>(nullptr, nullptr, nullptr); }},
      {"servo_status_t",
       [] {
         return layout<servo_status_t>(
             nullptr,
             [](servo_status_t& m) { m.command_name.push_back("base_vx"), m.command_velocity.push_back(0), ++m.ncommand; },
             [](servo_status_t& m) { m.state_name += "x"; });
       }},
      {"servo_control_t",
       [] {
         return layout<servo_control_t>([](servo_control_t& m) { m.command = servo_control_t::COMMAND_STOP; }, nullptr,
                                        [](servo_control_t& m) { m.mode += "x"; });
       }},
      {"sim_control_t",
       [] {
         return layout<sim_control_t>(
             [](sim_control_t& m) { m.command = sim_control_t::COMMAND_PAUSE; },
             [](sim_control_t& m) {
               m.scenario.start_joint_name.push_back("HeadYaw"), m.scenario.start_joint_position.push_back(0);
               ++m.scenario.num_start_joints;
             },
             [](sim_control_t& m) { m.scenario.hand_plate += "x"; });
       }},
      {"sim_truth_t",
       [] {
         return layout<sim_truth_t>(
             [](sim_truth_t& m) {
               m.name = {"HeadYaw"}, m.position = {0}, m.velocity = {0}, m.calibration_offset = {0};
               m.num_joints = 1;
             },
             [](sim_truth_t& m) { m.contacts.resize(1), m.ncontacts = 1; },
             [](sim_truth_t& m) { m.name[0] += "x"; });
       }},
      {"sim_status_t", [] { return layout<sim_status_t>(nullptr, nullptr, [](sim_status_t& m) { m.message += "x"; }); }},
      {"trial_result_t",
       [] {
         return layout<trial_result_t>(
             nullptr, [](trial_result_t& m) { m.stage_name.push_back("LIFT"), m.stage_time.push_back(1), ++m.nstages; },
             [](trial_result_t& m) { m.mode += "x"; });
       }},
      {"orders2_t",
       [] {
         return layout<bot_procman::orders2_t>(
             nullptr, [](bot_procman::orders2_t& m) { m.cmds.resize(1), m.ncmds = 1; },
             [](bot_procman::orders2_t& m) { m.host += "x"; });
       }},
      {"info2_t",
       [] {
         return layout<bot_procman::info2_t>(
             nullptr, [](bot_procman::info2_t& m) { m.cmds.resize(1), m.ncmds = 1; },
             [](bot_procman::info2_t& m) { m.host += "x"; });
       }},
      {"printf_t",
       [] {
         return layout<bot_procman::printf_t>(nullptr, nullptr,
                                              [](bot_procman::printf_t& m) { m.deputy_name += "x"; });
       }},
      {"discovery_t",
       [] {
         return layout<bot_procman::discovery_t>(nullptr, nullptr, [](bot_procman::discovery_t& m) { m.host += "x"; });
       }},
  };
  return l;
}

}  // namespace

const std::vector<ContractChannel>& contract_channels() {
  static const std::vector<ContractChannel> c = {
      {"CAMERA_BOTTOM", "image_t"},          {"CAMERA_BOTTOM_INFO", "camera_info_t"},
      {"CAMERA_BOTTOM_STATUS", "camera_status_t"}, {"HAND_POSE", "tracked_pose_t"},
      {"OBJECT_POSE", "tracked_pose_t"},     {"ROBOT_STATE", "joint_state_t"},
      {"ARM_COMMAND", "joint_command_t"},    {"HEAD_COMMAND", "joint_command_t"},
      {"BASE_COMMAND", "base_command_t"},    {"HAND_COMMAND", "hand_command_t"},
      {"SERVO_STATUS", "servo_status_t"},    {"SERVO_CONTROL", "servo_control_t"},
      {"SIM_CONTROL", "sim_control_t"},      {"SIM_TRUTH", "sim_truth_t"},
      {"SIM_STATUS", "sim_status_t"},        {"TRIAL_RESULT", "trial_result_t"},
      {"PMD_ORDERS2", "orders2_t"},          {"PMD_INFO2", "info2_t"},
      {"PMD_PRINTF", "printf_t"},            {"PMD_DISCOVER", "discovery_t"},
  };
  return c;
}

std::string type_of_channel(const std::string& channel) {
  for (const auto& c : contract_channels())
    if (c.channel == channel) return c.type;
  return "";
}

const std::vector<std::string>& case_names() {
  static const std::vector<std::string> n = {
      "short",          "fingerprint-only", "truncated",         "trailing-garbage", "other-fingerprint",
      "count-negative", "count-2^31-1",     "string-length--1", "string-length-0",  "image-size--5",
      "oversize-17MiB"};
  return n;
}

std::vector<Datagram> battery(const std::string& type, bool oversize) {
  const auto it = layouts().find(type);
  if (it == layouts().end()) throw std::invalid_argument("no hostile battery for type '" + type + "'");
  const TypeLayout t = it->second();
  const std::vector<uint8_t>& v = t.valid;
  std::vector<Datagram> out;
  out.push_back({"short", std::vector<uint8_t>(v.begin(), v.begin() + 3)});
  out.push_back({"fingerprint-only", std::vector<uint8_t>(v.begin(), v.begin() + 8)});
  out.push_back({"truncated", std::vector<uint8_t>(v.begin(), v.end() - 1)});
  auto longer = v;
  longer.insert(longer.end(), 16, 0xEE);
  out.push_back({"trailing-garbage", longer});
  // Another type's fingerprint on this body (image_t's, or tracked_pose_t's for an image).
  auto other = v;
  const auto other_hash = layouts().at(type == "image_t" ? "tracked_pose_t" : "image_t")().valid;
  std::copy(other_hash.begin(), other_hash.begin() + 8, other.begin());
  out.push_back({"other-fingerprint", other});
  auto with = [&](std::size_t at, int32_t value) {
    auto b = v;
    put_be32(b, at, value);
    return b;
  };
  if (t.count_at != kNone) {
    out.push_back({"count-negative", with(t.count_at, -1)});
    out.push_back({"count-2^31-1", with(t.count_at, std::numeric_limits<int32_t>::max())});
  }
  if (t.string_at != kNone) {
    out.push_back({"string-length--1", with(t.string_at, -1)});
    out.push_back({"string-length-0", with(t.string_at, 0)});
  }
  if (type == "image_t") {
    image_t empty{};
    empty.pixelformat = image_t::PIXEL_FORMAT_GRAY;
    auto b = encode(empty);  // 40 bytes
    put_be32(b, 32, -5);     // size
    out.push_back({"image-size--5", b});
  }
  if (oversize) {
    auto big = v;
    big.resize(17u << 20, 0);
    out.push_back({"oversize-17MiB", big});
  }
  return out;
}

}  // namespace vsgrasp::hostile
