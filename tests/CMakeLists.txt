# Tests: GoogleTest binaries registered with ctest, plus helper processes.
include(GoogleTest)
# nlohmann-json: the tests parse the JSON the tools write (test_trials).
find_package(nlohmann_json 3 REQUIRED)

add_library(vsgrasp_test_support STATIC support/test_support.cpp)
target_include_directories(vsgrasp_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vsgrasp_test_support PUBLIC vsgrasp_process)
target_compile_definitions(vsgrasp_test_support PRIVATE
  VSGRASP_BINARY_DIR="${CMAKE_BINARY_DIR}" VSGRASP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# test::kTimeoutFactor: the waits inside a test stretch like ctest's time-outs.
target_compile_definitions(vsgrasp_test_support PUBLIC VSGRASP_TEST_TIMEOUT_FACTOR=${VSGRASP_TEST_TIMEOUT_FACTOR})

# vsgrasp_add_test(NAME SOURCES... [LIBS ...] [LABEL label]): one gtest binary, each
# TEST a ctest test (LABEL: ctest -L / -LE filter them).
function(vsgrasp_add_test name)
  # SERIAL: the test needs the host's loopback to itself (ctest RUN_SERIAL): UDP
  # on loopback drops datagrams when other tests flood it, whatever the buffers.
  cmake_parse_arguments(T "SERIAL" "TIMEOUT;LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  # Every test may talk LCM (vsgrasp_lcm: no ViSP, OpenCV or Bullet); the rest comes from LIBS.
  target_link_libraries(${name} PRIVATE vsgrasp_test_support vsgrasp_lcm vsgrasp_lcmtypes GTest::gtest_main ${T_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  # VSGRASP_TEST_TIMEOUT_FACTOR (top CMakeLists.txt) stretches it for sanitized builds.
  math(EXPR T_TIMEOUT "${T_TIMEOUT} * ${VSGRASP_TEST_TIMEOUT_FACTOR}")
  set(_props TIMEOUT ${T_TIMEOUT})
  if(T_SERIAL)
    list(APPEND _props RUN_SERIAL TRUE)
  endif()
  if(T_LABEL)
    list(APPEND _props LABELS ${T_LABEL})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${_props})
endfunction()

vsgrasp_add_test(test_lcmtypes SOURCES test_lcmtypes.cpp)
vsgrasp_add_test(test_lcm_node SOURCES test_lcm_node.cpp)
vsgrasp_add_test(test_private_lcm_url SOURCES test_private_lcm_url.cpp)
vsgrasp_add_test(test_child_process SOURCES test_child_process.cpp LIBS vsgrasp_process)
vsgrasp_add_test(test_report_figures SOURCES test_report_figures.cpp LIBS vsgrasp_report)
vsgrasp_add_test(test_checked_decode SOURCES test_checked_decode.cpp LIBS bot_procman_lcmtypes)
vsgrasp_add_test(test_hostile_messages SERIAL SOURCES test_hostile_messages.cpp
  LIBS vsgrasp_hostile vsgrasp_servo vsgrasp_sim_scenario TIMEOUT 300)
add_dependencies(test_hostile_messages vsgrasp-hand-tracker vsgrasp-object-tracker vsgrasp-servo vsgrasp-sim
  vsgrasp-procman)
vsgrasp_add_test(test_image_convert SOURCES test_image_convert.cpp LIBS vsgrasp_vision)
vsgrasp_add_test(test_pose_camera SOURCES test_pose_camera.cpp LIBS vsgrasp_vision)
vsgrasp_add_test(test_config SOURCES test_config.cpp LIBS vsgrasp_files)

add_executable(vsgrasp-test-lcm-peer helpers/lcm_peer.cpp)
target_link_libraries(vsgrasp-test-lcm-peer PRIVATE vsgrasp_lcm vsgrasp_lcmtypes)
vsgrasp_add_test(test_two_process SERIAL SOURCES test_two_process.cpp)
add_dependencies(test_two_process vsgrasp-test-lcm-peer)

# Java (only when the jars are built, VSGRASP_BUILD_JAVA): a small subscriber
# compiled against lcm.jar and the generated jar.
if(VSGRASP_BUILD_JAVA)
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
  # lcm-spy's receive buffer (tools/spy): SpyProbe on the spy jar; under xvfb-run for Spy itself.
  find_file(VSGRASP_JCHART2D_JAR jchart2d.jar PATHS /usr/share/java NO_DEFAULT_PATH)
  vsgrasp_add_test(test_spy SERIAL SOURCES test_spy.cpp LIBS nlohmann_json::nlohmann_json TIMEOUT 240)
  add_dependencies(test_spy vsgrasp_spy_jar vsgrasp_lcmtypes_jar)
  target_compile_definitions(test_spy PRIVATE
    VSGRASP_JAVA="${Java_JAVA_EXECUTABLE}" VSGRASP_LCM_JAR="${LCM_JAR}" VSGRASP_TYPES_JAR="${VSGRASP_JAR}"
    VSGRASP_SPY_JAR="${VSGRASP_SPY_JAR}" VSGRASP_JCHART2D_JAR="${VSGRASP_JCHART2D_JAR}")
endif()

vsgrasp_add_test(test_robot_model SOURCES test_robot_model.cpp LIBS vsgrasp_robot_model)
vsgrasp_add_test(test_sim_physics SOURCES test_sim_physics.cpp LIBS vsgrasp_sim_physics TIMEOUT 300)
vsgrasp_add_test(test_sim_render SOURCES test_sim_render.cpp LIBS vsgrasp_sim_app)
vsgrasp_add_test(test_simulator SOURCES test_simulator.cpp LIBS vsgrasp_sim_app TIMEOUT 300)
vsgrasp_add_test(test_lockstep_answer SOURCES test_lockstep_answer.cpp LIBS vsgrasp_sim_app)
vsgrasp_add_test(test_sim_profiles SOURCES test_sim_profiles.cpp LIBS vsgrasp_sim_app TIMEOUT 300)
vsgrasp_add_test(test_sim_disturbances SOURCES test_sim_disturbances.cpp LIBS vsgrasp_sim_app TIMEOUT 300)
vsgrasp_add_test(test_sim_process SOURCES test_sim_process.cpp TIMEOUT 300)
add_dependencies(test_sim_process vsgrasp-sim)
vsgrasp_add_test(test_camera_process SOURCES test_camera_process.cpp LIBS vsgrasp_camera vsgrasp_vision)
add_dependencies(test_camera_process vsgrasp-camera)
vsgrasp_add_test(test_hand_tracker SOURCES test_hand_tracker.cpp LIBS vsgrasp_hand_tracker vsgrasp_sim_render vsgrasp_robot_model
  vsgrasp_vision)
vsgrasp_add_test(test_hand_mbt SOURCES test_hand_mbt.cpp LIBS vsgrasp_hand_tracker vsgrasp_sim_app vsgrasp_robot_model vsgrasp_vision
  TIMEOUT 300)
add_dependencies(test_hand_mbt vsgrasp-make-hand-model)
vsgrasp_add_test(test_plate_ambiguity SOURCES test_plate_ambiguity.cpp LIBS vsgrasp_hand_tracker vsgrasp_plate_renderer vsgrasp_vision
  TIMEOUT 300)
vsgrasp_add_test(test_hand_tracker_process SOURCES test_hand_tracker_process.cpp LIBS vsgrasp_sim_scenario vsgrasp_robot_model vsgrasp_vision
  TIMEOUT 300)
add_dependencies(test_hand_tracker_process vsgrasp-sim vsgrasp-hand-tracker)
vsgrasp_add_test(test_object_tracker SOURCES test_object_tracker.cpp LIBS vsgrasp_object_tracker TIMEOUT 300)
add_dependencies(test_object_tracker vsgrasp-object-tracker)
# ViSP .cao models in every form, read by ours (the tracker's check, the viewer) and by ViSP 3.5's vpMbGenericTracker.
vsgrasp_add_test(test_cao_composite SOURCES test_cao_composite.cpp LIBS vsgrasp_object_tracker vsgrasp_files vsgrasp_viewer)
vsgrasp_add_test(test_object_autoinit SOURCES test_object_autoinit.cpp LIBS vsgrasp_object_tracker vsgrasp_sim_app vsgrasp_vision
  TIMEOUT 300)
add_dependencies(test_object_autoinit vsgrasp_box_keypoints)
# The object tracker's drift correction by its keypoints (keypoint_anchor.hpp).
vsgrasp_add_test(test_keypoint_anchor SOURCES test_keypoint_anchor.cpp LIBS vsgrasp_object_tracker vsgrasp_sim_app vsgrasp_vision
  TIMEOUT 300)
add_dependencies(test_keypoint_anchor vsgrasp_box_keypoints)
vsgrasp_add_test(test_far_fix SOURCES test_far_fix.cpp LIBS vsgrasp_object_tracker vsgrasp_sim_app vsgrasp_vision
  TIMEOUT 300)
add_dependencies(test_far_fix vsgrasp_box_keypoints)
# The hand mask of the object tracker (issue 17) on simulator renders.
vsgrasp_add_test(test_object_hand_mask SOURCES test_object_hand_mask.cpp LIBS vsgrasp_object_tracker vsgrasp_sim_app vsgrasp_vision
  vsgrasp_robot_model TIMEOUT 300)
# The object tracker's head motion prediction (issue 13) on the joints and on simulator renders.
vsgrasp_add_test(test_object_tracker_head_motion SOURCES test_object_tracker_head_motion.cpp LIBS vsgrasp_object_tracker
  vsgrasp_sim_app vsgrasp_vision vsgrasp_robot_model TIMEOUT 300)
vsgrasp_add_test(test_viewer SOURCES test_viewer.cpp LIBS vsgrasp_viewer vsgrasp_grasp_offset vsgrasp_sim_scenario
  vsgrasp_robot_model vsgrasp_vision TIMEOUT 180)
add_dependencies(test_viewer vsgrasp-viewer vsgrasp-sim vsgrasp-hand-tracker vsgrasp-object-tracker)
vsgrasp_add_test(test_procman_config SOURCES test_procman_config.cpp LIBS vsgrasp_procman)
vsgrasp_add_test(test_procman_process SOURCES test_procman_process.cpp LIBS vsgrasp_procman)
vsgrasp_add_test(test_procman_script SOURCES test_procman_script.cpp LIBS vsgrasp_procman)
vsgrasp_add_test(test_procman_protocol SOURCES test_procman_protocol.cpp LIBS vsgrasp_procman)
add_dependencies(test_procman_protocol vsgrasp-procman)
vsgrasp_add_test(test_procman_sheriff SOURCES test_procman_sheriff.cpp LIBS vsgrasp_procman)
add_dependencies(test_procman_sheriff vsgrasp-procman)
# README.md's bring-up by hand, as printed, against the simulator (the whole system: serial).
vsgrasp_add_test(test_procman_readme SERIAL SOURCES test_procman_readme.cpp TIMEOUT 300)
add_dependencies(test_procman_readme vsgrasp-procman vsgrasp-sim vsgrasp-hand-tracker vsgrasp-object-tracker
  vsgrasp-servo vsgrasp-viewer vsgrasp-grasp)
vsgrasp_add_test(test_servo_control SOURCES test_servo_control.cpp LIBS vsgrasp_servo vsgrasp_sim_scenario)
vsgrasp_add_test(test_servo_state_machine SOURCES test_servo_state_machine.cpp LIBS vsgrasp_servo vsgrasp_sim_scenario)
vsgrasp_add_test(test_servo_follow SOURCES test_servo_follow.cpp LIBS vsgrasp_servo vsgrasp_sim_scenario)
vsgrasp_add_test(test_servo_search SOURCES test_servo_search.cpp LIBS vsgrasp_servo vsgrasp_sim_scenario)
vsgrasp_add_test(test_far_approach SOURCES test_far_approach.cpp LIBS vsgrasp_servo vsgrasp_sim_scenario)
vsgrasp_add_test(test_servo_needs SOURCES test_servo_needs.cpp LIBS vsgrasp_servo)
vsgrasp_add_test(test_servo_pairing SOURCES test_servo_pairing.cpp LIBS vsgrasp_servo)
vsgrasp_add_test(test_servo_visp SOURCES test_servo_visp.cpp LIBS vsgrasp_servo vsgrasp_sim_scenario)
vsgrasp_add_test(test_trials SOURCES test_trials.cpp LIBS vsgrasp_trials nlohmann_json::nlohmann_json TIMEOUT 180)
vsgrasp_add_test(test_trials_pose_safety SOURCES test_trials_pose_safety.cpp LIBS vsgrasp_trials)
vsgrasp_add_test(test_trials_object_error SOURCES test_trials_object_error.cpp LIBS vsgrasp_trials)
vsgrasp_add_test(test_trials_disturb SOURCES test_trials_disturb.cpp LIBS vsgrasp_trials vsgrasp_sim_app)
vsgrasp_add_test(test_trials_start SOURCES test_trials_start.cpp LIBS vsgrasp_trials vsgrasp_sim_app)
vsgrasp_add_test(test_trials_hand_detector SOURCES test_trials_hand_detector.cpp LIBS vsgrasp_trials)
add_dependencies(test_trials vsgrasp-trials vsgrasp-sim vsgrasp-hand-tracker vsgrasp-object-tracker vsgrasp-servo)
vsgrasp_add_test(test_results SOURCES test_results.cpp LIBS vsgrasp_results vsgrasp_trials)
vsgrasp_add_test(test_lcm_relay SOURCES test_lcm_relay.cpp LIBS vsgrasp_lcm_relay nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(test_lcm_relay vsgrasp-lcm-relay)
vsgrasp_add_test(test_fault_measures SOURCES test_fault_measures.cpp LIBS vsgrasp_trials vsgrasp_sim_app
  nlohmann_json::nlohmann_json TIMEOUT 240)
add_dependencies(test_fault_measures vsgrasp-trials vsgrasp-network-faults vsgrasp-lcm-relay vsgrasp-sim vsgrasp-servo vsgrasp-hand-tracker
                 vsgrasp-object-tracker)
vsgrasp_add_test(test_replay SOURCES test_replay.cpp LIBS vsgrasp_replay_check vsgrasp_sim_scenario vsgrasp_robot_model vsgrasp_vision
  TIMEOUT 240)
add_dependencies(test_replay vsgrasp-sim vsgrasp-hand-tracker vsgrasp-object-tracker)
# vsgrasp-replay-check on a recorded run with the simulator's gray images, zstd-compressed as the demo keeps it.
vsgrasp_add_test(test_replay_check SOURCES test_replay_check.cpp LIBS vsgrasp_replay_check vsgrasp_sim_scenario
  vsgrasp_robot_model vsgrasp_vision nlohmann_json::nlohmann_json TIMEOUT 240)
add_dependencies(test_replay_check vsgrasp-sim vsgrasp-hand-tracker vsgrasp-object-tracker vsgrasp-replay-check)
# ./vsgrasp clean on a scratch build folder: what it removes and what it keeps.
add_test(NAME VsgraspClean.RemovesOldRunsKeepsTheRest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_vsgrasp_clean.sh ${CMAKE_SOURCE_DIR}/vsgrasp)
set_tests_properties(VsgraspClean.RemovesOldRunsKeepsTheRest PROPERTIES TIMEOUT 60)
vsgrasp_add_test(test_servo_process SOURCES test_servo_process.cpp LIBS vsgrasp_servo vsgrasp_sim_scenario)
add_dependencies(test_servo_process vsgrasp-servo)

# The fuzz targets' input contracts (fuzz/checks), replayed on the seed corpus
# and on every input that once broke one (data/fuzz_regressions/<surface>/).
add_subdirectory(${CMAKE_SOURCE_DIR}/fuzz/checks ${CMAKE_BINARY_DIR}/fuzz_checks)
vsgrasp_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS vsgrasp_fuzz_checks)
target_compile_definitions(test_fuzz_regressions PRIVATE
  VSGRASP_FUZZ_CORPUS_DIR="${CMAKE_SOURCE_DIR}/fuzz/corpus"
  VSGRASP_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/fuzz_regressions")
vsgrasp_add_test(test_input_time SOURCES test_input_time.cpp LIBS vsgrasp_servo vsgrasp_sim_scenario)
add_dependencies(test_input_time vsgrasp-servo vsgrasp-hand-tracker)
# Two hosts: two network namespaces joined by a veth (skips where they cannot be made).
vsgrasp_add_test(test_two_hosts SOURCES test_two_hosts.cpp LIBS vsgrasp_netns_pair TIMEOUT 600)
add_dependencies(test_two_hosts vsgrasp-test-lcm-peer vsgrasp-procman vsgrasp-sim vsgrasp-hand-tracker
  vsgrasp-object-tracker vsgrasp-servo vsgrasp-grasp)
# Process faults: the watchdog in robot time, kill -9 of the servo mid-grasp under procman.
vsgrasp_add_test(test_process_faults SOURCES test_process_faults.cpp LIBS vsgrasp_fault_campaign vsgrasp_trials
  nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(test_process_faults vsgrasp-fault-campaign)
# Where programs find their data (vsgrasp/base/data_paths.hpp), in the build tree.
vsgrasp_add_test(test_data_paths SOURCES test_data_paths.cpp LIBS vsgrasp_base)
# cmake --install into a temporary prefix, a project outside the tree built against
# the installed package, and installed programs run from outside the tree (about a
# minute; label "install": ctest -L install, or -LE install to leave it out).
vsgrasp_add_test(test_installed_package SOURCES test_installed_package.cpp LABEL install TIMEOUT 600)
target_compile_definitions(test_installed_package PRIVATE
  VSGRASP_CMAKE="${CMAKE_COMMAND}" VSGRASP_CPACK="${CMAKE_CPACK_COMMAND}" VSGRASP_GENERATOR="${CMAKE_GENERATOR}"
  VSGRASP_CXX_COMPILER="${CMAKE_CXX_COMPILER}" VSGRASP_C_COMPILER="${CMAKE_C_COMPILER}"
  VSGRASP_CONSUMER_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/data/consumer"
  VSGRASP_CONSUMER_FLAGS="$<$<OR:$<BOOL:${VSGRASP_SANITIZE}>,$<BOOL:${VSGRASP_FUZZ}>>:-fsanitize=address,undefined>"
  VSGRASP_JARS_BUILT=$<BOOL:${VSGRASP_BUILD_JAVA}>)

# vsgrasp-naoqi-bridge: the plain logic without ROS; then, with VSGRASP_BUILD_ROS,
# the message's MD5 and the contract tests against a ROS master of their own
# (label "ros"). tests/fixtures/almotion_fixture/ is a TEST FIXTURE (ALMotion
# and naoqi_driver's topics emulated over the simulator), never installed.
add_library(vsgrasp_test_almotion_model STATIC fixtures/almotion_fixture/almotion_model.cpp)
target_include_directories(vsgrasp_test_almotion_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vsgrasp_add_test(test_naoqi_bridge SOURCES test_naoqi_bridge.cpp
  LIBS vsgrasp_naoqi_bridge vsgrasp_test_almotion_model vsgrasp_files)
if(VSGRASP_BUILD_ROS)
  vsgrasp_add_test(test_naoqi_message SOURCES test_naoqi_message.cpp LIBS PkgConfig::ROS LABEL ros)
  add_dependencies(test_naoqi_message vsgrasp_naoqi_msgs_gen)
  target_include_directories(test_naoqi_message PRIVATE ${VSGRASP_NAOQI_MSGS_INCLUDE})

  add_executable(test-almotion-fixture fixtures/almotion_fixture/main.cpp)
  add_dependencies(test-almotion-fixture vsgrasp_naoqi_msgs_gen)
  target_include_directories(test-almotion-fixture PRIVATE ${VSGRASP_NAOQI_MSGS_INCLUDE})
  target_link_libraries(test-almotion-fixture PRIVATE vsgrasp_test_almotion_model vsgrasp_lcm vsgrasp_lcmtypes vsgrasp_base
    PkgConfig::ROS)

  vsgrasp_add_test(test_naoqi_contract SERIAL SOURCES test_naoqi_contract.cpp
    LIBS PkgConfig::ROS vsgrasp_sim_scenario LABEL ros TIMEOUT 300)
  add_dependencies(test_naoqi_contract vsgrasp_naoqi_msgs_gen vsgrasp-naoqi-bridge test-almotion-fixture vsgrasp-sim
    vsgrasp-hand-tracker vsgrasp-object-tracker vsgrasp-servo)
  target_include_directories(test_naoqi_contract PRIVATE ${VSGRASP_NAOQI_MSGS_INCLUDE})
  target_compile_definitions(test_naoqi_contract PRIVATE VSGRASP_TEST_SANITIZED=$<BOOL:${VSGRASP_SANITIZE}>)

  # A bag of naoqi_driver's topics (Debian's rosbag record, from the fixture)
  # played back through the bridge into the trackers.
  vsgrasp_add_test(test_naoqi_rosbag SERIAL SOURCES test_naoqi_rosbag.cpp
    LIBS vsgrasp_replay_check vsgrasp_sim_scenario vsgrasp_robot_model vsgrasp_vision vsgrasp_process LABEL ros TIMEOUT 300)
  add_dependencies(test_naoqi_rosbag vsgrasp-naoqi-bridge test-almotion-fixture vsgrasp-sim
    vsgrasp-hand-tracker vsgrasp-object-tracker)
endif()
