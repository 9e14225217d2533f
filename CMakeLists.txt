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
