#pragma once
// The checked input boundary: every LCM buffer a process receives is decoded
// through decode_checked<Msg>, never through lcm-gen's decode directly.
//
// lcm-gen's C++ decode resizes each variable array from its count before any
// bound check (a negative count throws std::length_error, a huge one allocates
// gigabytes) and takes a string length of 0 as SIZE_MAX. decode_checked does,
// in order, and stops at the first refusal:
//   1. a hard cap on the buffer size for the type (max_encoded_size<Msg>());
//   2. the 8-byte fingerprint;
//   3. a walk of the wire format written by hand from the .lcm file, reading
//      every count and string length: negative counts, counts beyond the
//      bytes left, counts over the field's cap, strings without their NUL (or
//      with one inside) are refused, and so are per-type rules that need
//      values read before the arrays (image_t's geometry, for one);
//   4. lcm-gen's decode into a fresh Msg inside a try;
//   5. a check that decode consumed exactly `size` bytes.
// On Ok the fresh message is moved into *out; otherwise *out is untouched and
// `why` says in one line which type, field, value and bound.
//
// Specialisations exist for every type of lcmtypes/ and of libbot2's
// bot_procman package (tools/procman/lcmtypes/), defined in
// common/checked_decode/src/checked_decode_*.cpp (library vsgrasp_checked_decode, which needs
// only the generated headers): a type without one fails to link.
#include <cstddef>
#include <cstdint>
#include <string>

namespace vsgrasp {
class base_command_t;
class camera_info_t;
class camera_status_t;
class contact_t;
class hand_command_t;
class image_metadata_t;
class image_t;
class joint_command_t;
class joint_state_t;
class marker_detection_t;
class pose_t;
class servo_control_t;
class servo_status_t;
class sim_control_t;
class sim_scenario_t;
class sim_status_t;
class sim_truth_t;
class tracked_pose_t;
class trial_result_t;
}  // namespace vsgrasp

namespace bot_procman {
class command2_t;
class deputy_cmd2_t;
class discovery_t;
class info2_t;
class orders2_t;
class printf_t;
class sheriff_cmd2_t;
}  // namespace bot_procman

namespace vsgrasp {

struct DecodeOutcome {
  enum Kind {
    Ok,
    TooLarge,       // the buffer is over the type's cap
    BadCount,       // a count or string length is negative or over its field's cap
    Truncated,      // the buffer ends before the message does (a count beyond the bytes left included)
    WrongType,      // another type's fingerprint
    TrailingBytes,  // bytes left after the message
    Invalid,        // a per-type rule (image geometry, a string without its NUL, ...) or decode threw
  } kind = Ok;
  std::string why;  // empty when Ok
  bool ok() const { return kind == Ok; }
};

// "ok", "too_large", "bad_count", "truncated", "wrong_type", "trailing_bytes", "invalid".
const char* decode_kind_name(DecodeOutcome::Kind kind);

template <class Msg>
DecodeOutcome decode_checked(const void* data, std::size_t size, Msg* out);

// The buffer cap decode_checked applies to Msg (bytes).
template <class Msg>
std::size_t max_encoded_size();

#define VSGRASP_DECLARE_CHECKED_DECODE(T)                                        \
  template <>                                                                   \
  DecodeOutcome decode_checked<T>(const void* data, std::size_t size, T* out);  \
  template <>                                                                   \
  std::size_t max_encoded_size<T>();

VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::base_command_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::camera_info_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::camera_status_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::contact_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::hand_command_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::image_metadata_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::image_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::joint_command_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::joint_state_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::marker_detection_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::pose_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::servo_control_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::servo_status_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::sim_control_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::sim_scenario_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::sim_status_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::sim_truth_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::tracked_pose_t)
VSGRASP_DECLARE_CHECKED_DECODE(vsgrasp::trial_result_t)
VSGRASP_DECLARE_CHECKED_DECODE(bot_procman::command2_t)
VSGRASP_DECLARE_CHECKED_DECODE(bot_procman::deputy_cmd2_t)
VSGRASP_DECLARE_CHECKED_DECODE(bot_procman::discovery_t)
VSGRASP_DECLARE_CHECKED_DECODE(bot_procman::info2_t)
VSGRASP_DECLARE_CHECKED_DECODE(bot_procman::orders2_t)
VSGRASP_DECLARE_CHECKED_DECODE(bot_procman::printf_t)
VSGRASP_DECLARE_CHECKED_DECODE(bot_procman::sheriff_cmd2_t)

#undef VSGRASP_DECLARE_CHECKED_DECODE

}  // namespace vsgrasp
