# Tests: GoogleTest binaries registered with ctest, plus helper processes.
include(GoogleTest)

add_library(vsgrasp_test_support STATIC support/test_support.cpp)
target_include_directories(vsgrasp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(vsgrasp_test_support PRIVATE
  VSGRASP_BINARY_DIR="${CMAKE_BINARY_DIR}" VSGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# vsgrasp_add_test(NAME SOURCES... [LIBS ...]): one gtest binary, each TEST a ctest test.
function(vsgrasp_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE vsgrasp_test_support vsgrasp_common GTest::gtest_main ${T_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${T_TIMEOUT})
endfunction()

vsgrasp_add_test(test_lcmtypes SOURCES test_lcmtypes.cpp)
vsgrasp_add_test(test_lcm_node SOURCES test_lcm_node.cpp)
vsgrasp_add_test(test_image_convert SOURCES test_image_convert.cpp)
vsgrasp_add_test(test_pose_camera SOURCES test_pose_camera.cpp)
vsgrasp_add_test(test_config SOURCES test_config.cpp)

add_executable(vsgrasp-test-lcm-peer helpers/lcm_peer.cpp)
target_link_libraries(vsgrasp-test-lcm-peer PRIVATE vsgrasp_common)
vsgrasp_add_test(test_two_process SOURCES test_two_process.cpp)
add_dependencies(test_two_process vsgrasp-test-lcm-peer)

# Java: a small subscriber compiled against lcm.jar and the generated jar.
set(_jdir ${CMAKE_CURRENT_BINARY_DIR}/java)
add_custom_command(
  OUTPUT ${_jdir}/DecodeCheck.class
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_jdir}
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR}:${VSGRASP_JAR} -d ${_jdir}
          ${CMAKE_CURRENT_SOURCE_DIR}/java/DecodeCheck.java
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/java/DecodeCheck.java ${VSGRASP_JAR} vsgrasp_lcmtypes_jar
  VERBATIM)
add_custom_target(vsgrasp_test_java ALL DEPENDS ${_jdir}/DecodeCheck.class)
vsgrasp_add_test(test_java_jar SOURCES test_java_jar.cpp)
add_dependencies(test_java_jar vsgrasp_test_java)
target_compile_definitions(test_java_jar PRIVATE
  VSGRASP_JAVA="${Java_JAVA_EXECUTABLE}" VSGRASP_LCM_JAR="${LCM_JAR}"
  VSGRASP_TYPES_JAR="${VSGRASP_JAR}" VSGRASP_TEST_JAVA_DIR="${_jdir}")

vsgrasp_add_test(test_robot_model SOURCES test_robot_model.cpp LIBS vsgrasp_robot_model)
vsgrasp_add_test(test_sim_physics SOURCES test_sim_physics.cpp LIBS vsgrasp_sim_physics TIMEOUT 300)
vsgrasp_add_test(test_sim_render SOURCES test_sim_render.cpp LIBS vsgrasp_sim_app)
vsgrasp_add_test(test_simulator SOURCES test_simulator.cpp LIBS vsgrasp_sim_app TIMEOUT 300)
vsgrasp_add_test(test_sim_process SOURCES test_sim_process.cpp TIMEOUT 300)
add_dependencies(test_sim_process vsgrasp-sim)
vsgrasp_add_test(test_camera_process SOURCES test_camera_process.cpp LIBS vsgrasp_camera)
add_dependencies(test_camera_process vsgrasp-camera)
vsgrasp_add_test(test_hand_tracker SOURCES test_hand_tracker.cpp LIBS vsgrasp_hand_tracker vsgrasp_sim_render)
vsgrasp_add_test(test_hand_tracker_process SOURCES test_hand_tracker_process.cpp LIBS vsgrasp_sim_physics TIMEOUT 300)
add_dependencies(test_hand_tracker_process vsgrasp-sim vsgrasp-hand-tracker)
vsgrasp_add_test(test_object_tracker SOURCES test_object_tracker.cpp LIBS vsgrasp_object_tracker TIMEOUT 300)
add_dependencies(test_object_tracker vsgrasp-object-tracker)
vsgrasp_add_test(test_object_autoinit SOURCES test_object_autoinit.cpp LIBS vsgrasp_object_tracker vsgrasp_sim_app TIMEOUT 300)
vsgrasp_add_test(test_viewer SOURCES test_viewer.cpp LIBS vsgrasp_viewer vsgrasp_sim_physics TIMEOUT 180)
add_dependencies(test_viewer vsgrasp-viewer vsgrasp-sim vsgrasp-hand-tracker vsgrasp-object-tracker)
vsgrasp_add_test(test_procman_config SOURCES test_procman_config.cpp LIBS vsgrasp_procman)
vsgrasp_add_test(test_procman_process SOURCES test_procman_process.cpp LIBS vsgrasp_procman)
vsgrasp_add_test(test_procman_script SOURCES test_procman_script.cpp LIBS vsgrasp_procman)
vsgrasp_add_test(test_procman_protocol SOURCES test_procman_protocol.cpp LIBS vsgrasp_procman)
add_dependencies(test_procman_protocol vsgrasp-procman)
vsgrasp_add_test(test_servo_control SOURCES test_servo_control.cpp LIBS vsgrasp_servo vsgrasp_sim_physics)
vsgrasp_add_test(test_servo_state_machine SOURCES test_servo_state_machine.cpp LIBS vsgrasp_servo vsgrasp_sim_physics)
vsgrasp_add_test(test_trials SOURCES test_trials.cpp LIBS vsgrasp_trials TIMEOUT 180)
add_dependencies(test_trials vsgrasp-trials)
vsgrasp_add_test(test_replay SOURCES test_replay.cpp LIBS vsgrasp_sim_physics TIMEOUT 240)
add_dependencies(test_replay vsgrasp-sim vsgrasp-hand-tracker vsgrasp-object-tracker)
vsgrasp_add_test(test_servo_process SOURCES test_servo_process.cpp LIBS vsgrasp_servo vsgrasp_sim_physics)
add_dependencies(test_servo_process vsgrasp-servo)
