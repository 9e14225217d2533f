add_library(vsgrasp_servo
  src/adaptive_gain.cpp
  src/joint_limit_avoidance.cpp
  src/arm_pbvs.cpp
  src/base_pbvs.cpp
  src/grasp_offset.cpp
  src/servo_config.cpp
  src/nominal_kinematics.cpp
  src/servo_inputs.cpp
  src/servo_state_machine.cpp)
target_include_directories(vsgrasp_servo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vsgrasp_servo PUBLIC vsgrasp_common vsgrasp_robot_model ${VISP_LIBRARIES})
add_executable(vsgrasp-servo src/main.cpp)
target_link_libraries(vsgrasp-servo PRIVATE vsgrasp_servo)
target_compile_definitions(vsgrasp-servo PRIVATE VSGRASP_MODELS_DIR="${CMAKE_SOURCE_DIR}/models"
  VSGRASP_SERVO_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/servo.yaml")
