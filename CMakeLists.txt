cmake_minimum_required(VERSION 3.18)
project(vsgrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitized builds (clang): `./vsgrasp test --sanitize` configures build-sanitize/
# with VSGRASP_SANITIZE=ON, `./vsgrasp bench fuzz` build-fuzz/ with VSGRASP_FUZZ=ON
# (libFuzzer targets in fuzz/, the libraries they use instrumented for coverage).
option(VSGRASP_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(VSGRASP_FUZZ "libFuzzer targets in fuzz/ (clang; implies the sanitizers)" OFF)
set(VSGRASP_TEST_TIMEOUT_FACTOR 1 CACHE STRING "Multiplier of every ctest time-out (sanitized code is slower)")
if(VSGRASP_SANITIZE OR VSGRASP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VSGRASP_SANITIZE / VSGRASP_FUZZ need clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  set(_vsgrasp_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  if(VSGRASP_FUZZ)
    list(APPEND _vsgrasp_san -fsanitize=fuzzer-no-link)
  endif()
  # GCC takes narrowing in list-initialisation with a warning, clang refuses it.
  add_compile_options(${_vsgrasp_san} -gline-tables-only -Wno-c++11-narrowing)
  add_link_options(-fsanitize=address,undefined)
  # Preloaded by the sanitized test runs (./vsgrasp): see fuzz/keep_libraries_loaded.c.
  add_library(vsgrasp_keep_libraries_loaded SHARED fuzz/keep_libraries_loaded.c)
  set_target_properties(vsgrasp_keep_libraries_loaded PROPERTIES COMPILE_OPTIONS "-O2" LINK_OPTIONS ""
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
endif()

# Binaries land in build/bin so that the entry script, procman.cfg and the
# tests find every process in one place.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(VSGRASP_SOURCE_DIR ${CMAKE_SOURCE_DIR})

find_package(PkgConfig REQUIRED)
# LCM 1.3.1 (Debian) ships no CMake package: pkg-config only.
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d objdetect features2d highgui)
find_package(VISP 3.5 REQUIRED COMPONENTS visp_core visp_vision visp_blob visp_me visp_klt visp_mbt visp_vs visp_visual_features visp_gui)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
find_package(GTest REQUIRED)

enable_testing()

add_subdirectory(lcmtypes)
add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(processes)
add_subdirectory(tools)
add_subdirectory(tests)
if(VSGRASP_FUZZ)
  add_subdirectory(fuzz)
endif()
