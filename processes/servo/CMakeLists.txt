# The taught grasp file (models/grasp_offset.yaml): its one reader and writer,
# a library of its own so that the viewer reads the file as the servo does.
add_library(vsgrasp_grasp_offset grasp_offset/src/grasp_offset.cpp)
target_include_directories(vsgrasp_grasp_offset PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/grasp_offset/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(vsgrasp_grasp_offset PUBLIC visp_core PRIVATE vsgrasp_files vsgrasp_vision)

# The servo library (processes/README.md, vsgrasp-servo, has the map): the control laws,
# the state, the needs table, the pairing, the machine, and one file per stage.
add_library(vsgrasp_servo
  src/adaptive_gain.cpp
  src/joint_limit_avoidance.cpp
  src/arm_pbvs.cpp
  src/base_pbvs.cpp
  src/servo_config.cpp
  src/servo_mode.cpp
  src/nominal_kinematics.cpp
  src/servo_inputs.cpp
  src/servo_state.cpp
  src/stage_needs.cpp
  src/pose_pairing.cpp
  src/loop_latency.cpp
  src/joint_history.cpp
  src/hand_prediction.cpp
  src/object_follow.cpp
  src/teach.cpp
  src/servo_status.cpp
  src/servo_state_machine.cpp
  src/stages/motion.cpp
  src/stages/hold.cpp
  src/stages/follow.cpp
  src/stages/reach.cpp
  src/stages/acquire.cpp
  src/stages/base_approach.cpp
  src/stages/arm_prepare.cpp
  src/stages/arm_servo.cpp
  src/stages/open_loop_descent.cpp
  src/stages/grasp.cpp
  src/stages/lift.cpp)
target_include_directories(vsgrasp_servo PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vsgrasp_servo PUBLIC vsgrasp_grasp_offset vsgrasp_robot_model vsgrasp_vision vsgrasp_files
  vsgrasp_base ${VISP_LIBRARIES} PRIVATE vsgrasp_report)
add_executable(vsgrasp-servo src/main.cpp)
target_link_libraries(vsgrasp-servo PRIVATE vsgrasp_servo vsgrasp_lcm)
