// The libFuzzer entry of every vsgrasp-fuzz-<surface> executable: the check of
// the surface named by VSGRASP_FUZZ_SURFACE (fuzz/CMakeLists.txt). A contract
// violation aborts, which libFuzzer reports as a crash and saves the input.
#include <cstdio>
#include <cstdlib>

#include "vsgrasp/fuzz_checks/input_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const vsgrasp::fuzz::InputSurface* surface = [] {
    const auto* s = vsgrasp::fuzz::find_input_surface(VSGRASP_FUZZ_SURFACE);
    if (!s) {
      std::fprintf(stderr, "vsgrasp-fuzz: no input surface '%s'\n", VSGRASP_FUZZ_SURFACE);
      std::abort();
    }
    return s;
  }();
  try {
    surface->check(data, size);
  } catch (const vsgrasp::fuzz::ContractViolation& e) {
    std::fprintf(stderr, "vsgrasp-fuzz: contract violated: %s\n", e.what());
    std::abort();
  }
  return 0;
}
