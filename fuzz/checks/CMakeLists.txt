# The input contracts of the fuzz targets, one check per input surface; also
# linked by tests/test_fuzz_regressions, which replays every input that once
# broke one (tests/data/fuzz_regressions/<surface>/).
add_library(vsgrasp_fuzz_checks STATIC
  contract.cpp
  input_surfaces.cpp
  check_procman_config.cpp
  check_urdf.cpp
  check_cao.cpp
  check_init_file.cpp
  check_pos_file.cpp
  check_hand_plate.cpp
  check_servo_config.cpp
  check_grasp_offset.cpp
  check_calibration.cpp
  check_lcm_decode.cpp)
target_include_directories(vsgrasp_fuzz_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vsgrasp_fuzz_checks PUBLIC
  vsgrasp_checked_decode vsgrasp_lcmtypes bot_procman_lcmtypes vsgrasp_procman vsgrasp_robot_model vsgrasp_object_tracker vsgrasp_grasp_offset vsgrasp_servo vsgrasp_files
  vsgrasp_vision)
