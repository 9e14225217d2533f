# The checked decode of every LCM type (vsgrasp's and libbot2's bot_procman):
# the generated headers and nothing else, so that the fuzz targets and any
# process link it without ViSP or OpenCV.
add_library(vsgrasp_checked_decode
  src/checked_decode.cpp
  src/checked_decode_vsgrasp.cpp
  src/checked_decode_procman.cpp)
target_include_directories(vsgrasp_checked_decode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_checked_decode PRIVATE vsgrasp_lcmtypes bot_procman_lcmtypes)

# The common library every vsgrasp process links: LCM plumbing, conversions
# between messages and OpenCV / ViSP / Eigen, clock, command line, config.
add_library(vsgrasp_common
  src/log.cpp
  src/shutdown.cpp
  src/clock.cpp
  src/lcm_node.cpp
  src/image_convert.cpp
  src/pose_convert.cpp
  src/camera_model.cpp
  src/config.cpp
  src/cli.cpp
  src/hand_plate_layout.cpp
  src/calibration_file.cpp
  src/newest_image_loop.cpp
  src/cao_file.cpp)
target_include_directories(vsgrasp_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(vsgrasp_common SYSTEM PUBLIC ${VISP_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vsgrasp_common PUBLIC
  vsgrasp_checked_decode vsgrasp_lcmtypes PkgConfig::LCM ${OpenCV_LIBS} ${VISP_LIBRARIES} Eigen3::Eigen CLI11::CLI11
  Threads::Threads
  PRIVATE yaml-cpp PkgConfig::TINYXML2)
