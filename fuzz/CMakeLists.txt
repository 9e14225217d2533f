# libFuzzer targets (VSGRASP_FUZZ=ON, clang): vsgrasp-fuzz-<surface>, one per
# input surface of fuzz/checks/input_surfaces.cpp, seeded from fuzz/corpus/<surface>/.
# `./vsgrasp bench fuzz [SECONDS]` builds them into build-fuzz/ and runs each.
# The check library itself is added by tests/CMakeLists.txt (the regression test uses it).
set(VSGRASP_FUZZ_SURFACES
  lcm_decode procman_config urdf cao init_file pos_file hand_plate servo_config grasp_offset calibration)
add_custom_target(vsgrasp_fuzzers)
foreach(surface ${VSGRASP_FUZZ_SURFACES})
  string(REPLACE "_" "-" exe_name "vsgrasp-fuzz-${surface}")
  add_executable(${exe_name} fuzzer_main.cpp)
  target_compile_definitions(${exe_name} PRIVATE VSGRASP_FUZZ_SURFACE="${surface}")
  target_link_libraries(${exe_name} PRIVATE vsgrasp_fuzz_checks)
  target_link_options(${exe_name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(vsgrasp_fuzzers ${exe_name})
endforeach()

# Writes the lcm_decode seeds (fuzz/corpus/lcm_decode/): one encoded message of
# every type with content in every field. Run once by hand when a type changes:
#   build-fuzz/bin/vsgrasp-fuzz-make-lcm-corpus fuzz/corpus/lcm_decode
add_executable(vsgrasp-fuzz-make-lcm-corpus make_lcm_corpus.cpp)
target_include_directories(vsgrasp-fuzz-make-lcm-corpus PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(vsgrasp-fuzz-make-lcm-corpus PRIVATE vsgrasp_fuzz_checks)
add_dependencies(vsgrasp_fuzzers vsgrasp-fuzz-make-lcm-corpus)
