#pragma once
// The input contracts that the libFuzzer targets (fuzz/) and the regression
// test (tests/test_fuzz_regressions.cpp) check, one function per input surface.
//
// A check feeds one input to a loader exactly as the processes call it and
// returns normally when the loader kept its contract: it gave a value that
// passes the loader's own invariants, or it refused the input with its
// documented error (an exception of its own type). Anything else (another
// exception escaping, a value that breaks the invariants, a file it writes
// that it cannot read back) throws ContractViolation. Crashes, sanitizer
// reports, leaks and hangs are caught by the fuzzer's runtime, not here.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace vsgrasp::fuzz {

class ContractViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

using Check = void (*)(const std::uint8_t* data, std::size_t size);

struct InputSurface {
  const char* name;         // the fuzz target is vsgrasp-fuzz-<name>, its corpus fuzz/corpus/<name>/
  const char* description;  // what it feeds and to which loader
  Check check;
};

// Every input surface, in a fixed order.
const std::vector<InputSurface>& input_surfaces();
// nullptr when there is no surface of that name.
const InputSurface* find_input_surface(const std::string& name);

// The checks (one file each in fuzz/checks/).
void check_procman_config(const std::uint8_t* data, std::size_t size);
void check_urdf(const std::uint8_t* data, std::size_t size);
void check_cao(const std::uint8_t* data, std::size_t size);
void check_init_file(const std::uint8_t* data, std::size_t size);
void check_pos_file(const std::uint8_t* data, std::size_t size);
void check_hand_plate(const std::uint8_t* data, std::size_t size);
void check_servo_config(const std::uint8_t* data, std::size_t size);
void check_grasp_offset(const std::uint8_t* data, std::size_t size);
void check_calibration(const std::uint8_t* data, std::size_t size);
void check_lcm_decode(const std::uint8_t* data, std::size_t size);

}  // namespace vsgrasp::fuzz
